//! Environment options: per-episode randomisation of road class and speed, driver manoeuvres
//! and their observations, actuator lag, serialisable observation statistics.
use hisrl_envs::env::{check_env, make, Env, RunningMeanVar};
use hisrl_envs::manoeuvre::G;

#[test]
fn classes_and_speeds_are_drawn_per_episode_from_the_env_stream() {
    let overrides = [
        "road.classes=['A','C','E']".to_string(),
        "road.speed=[5.0, 30.0]".to_string(),
    ];
    let mut env = make("Passive-Active-v0", &overrides).unwrap();
    env.reset(Some(1));
    let mut seen = Vec::new();
    for _ in 0..12 {
        env.reset(None);
        let e = env.episode();
        assert!((5.0..=30.0).contains(&e.speed));
        seen.push((e.class, e.speed));
    }
    let classes: std::collections::BTreeSet<_> = seen.iter().map(|s| s.0).collect();
    assert_eq!(
        classes.len(),
        3,
        "all three classes appear in 12 draws: {seen:?}"
    );
    // and the same seed replays the same sequence
    env.reset(Some(1));
    let again: Vec<_> = (0..12)
        .map(|_| {
            env.reset(None);
            let e = env.episode();
            (e.class, e.speed)
        })
        .collect();
    assert_eq!(seen, again);
}

#[test]
fn a_first_order_actuator_lag_delays_the_force() {
    let mut env = make("Passive-Active-v0", &["action.lag=0.02".to_string()]).unwrap();
    env.reset(Some(0));
    let s = env.step(&[1.0, 1.0]).unwrap();
    // one 5 ms step of a 20 ms lag: 1 − e^(−0.25) of the 2 kN command
    let expected = 2000.0 * (1.0 - (-0.25f64).exp());
    assert!(
        (s.info.force[0] - expected).abs() < 1e-9,
        "{}",
        s.info.force[0]
    );
    for _ in 0..200 {
        env.step(&[1.0, 1.0]).unwrap();
    }
    let s = env.step(&[1.0, 1.0]).unwrap();
    assert!((s.info.force[0] - 2000.0).abs() < 1e-6);
}

#[test]
fn normalisation_statistics_serialise_exactly() {
    let mut env = make("Passive-Active-v0", &[]).unwrap();
    let (obs, _) = env.reset(Some(3));
    let mut stats = RunningMeanVar::new(obs.len());
    for _ in 0..100 {
        stats.update(&env.step(&[0.2, -0.2]).unwrap().obs);
    }
    assert!(stats.var.iter().any(|v| *v != 1.0), "the statistics moved");
    let json = serde_json::to_string(&stats).unwrap();
    let back: RunningMeanVar = serde_json::from_str(&json).unwrap();
    assert_eq!(back, stats);
}

#[test]
fn random_manoeuvres_follow_the_road_seed_and_reach_the_lateral_observations() {
    let overrides = [
        "road.manoeuvre_probability=1.0".to_string(),
        "observation.lateral=true".to_string(),
    ];
    let mut env = make("HisClassic-Active-v0", &overrides).unwrap();
    assert_eq!(hisrl_envs::env::Env::observation_space(&env).dim(), 16);
    check_env(&mut env).unwrap();
    let (mut kinds, mut ways) = (std::collections::BTreeSet::new(), [0; 2]);
    for seed in 0..8 {
        env.reset(Some(seed));
        let m = env
            .manoeuvre()
            .expect("probability 1: every episode has one");
        kinds.insert(m.kind.name());
        ways[usize::from(m.mirrored)] += 1;
        assert!((0.2 * G..=0.5 * G).contains(&m.peak), "{m:?}");
        // a second env on the same road gets the same manoeuvre
        let mut other = make("HisClassic-Active-v0", &overrides).unwrap();
        other.reset_to(env.episode(), &mut [0.0; 16]).unwrap();
        assert_eq!(other.manoeuvre(), Some(m));
        // once it has begun, the observation carries a_y (index 12, /10) and the body rolls
        let start = (m.start_time / 0.005).ceil() as usize + 60;
        let mut last = Vec::new();
        for _ in 0..start {
            last = env.step(&[0.0, 0.0]).unwrap().obs;
        }
        let t = 0.005 * start as f64;
        assert!((f64::from(last[12]) - m.lateral_acc(t) / 10.0).abs() < 1e-6);
        assert!(last[12] != 0.0 && last[14] != 0.0, "{last:?}");
    }
    assert_eq!(kinds.len(), 2, "both kinds appear in 8 episodes: {kinds:?}");
    // and both ways round: turns all one way would teach a policy to lean into the next one
    assert!(ways[0] > 0 && ways[1] > 0, "{ways:?}");
}

#[test]
fn without_manoeuvres_the_lateral_group_stays_zero_and_no_episode_has_one() {
    let mut env = make(
        "HisClassic-Active-v0",
        &["observation.lateral=true".to_string()],
    )
    .unwrap();
    env.reset(Some(0));
    assert!(env.manoeuvre().is_none());
    let obs = env.step(&[0.0, 0.0]).unwrap().obs;
    assert_eq!(obs[12], 0.0);
    assert_eq!(obs[13], 0.0);
}

/// Runs zero actions from `seed` to the episode's end: (return, steps, last reward, terminated).
fn to_the_end(overrides: &[String], seed: u64) -> (f64, usize, f64, bool) {
    let mut env = make("Passive-Active-v0", overrides).unwrap();
    let mut obs = vec![0.0; env.observation_space().dim()];
    env.reset_into(Some(seed), &mut obs);
    let (mut ret, mut steps) = (0.0, 0);
    loop {
        let t = env.step_into(&[0.0, 0.0], &mut obs).unwrap();
        ret += t.reward;
        steps += 1;
        if t.terminated || t.truncated {
            assert_eq!(t.info.episode.unwrap().episode_return, ret);
            return (ret, steps, t.reward, t.terminated);
        }
    }
}

#[test]
fn ending_early_never_pays() {
    // a 4 mm travel limit on a class-E road ends the episode within its first second
    let mut set: Vec<String> = [
        "episode.travel_limit=0.004",
        "road.classes=['E']",
        "road.speed=[20.0, 20.0]",
    ]
    .map(String::from)
    .to_vec();
    let (ret, steps, last, terminated) = to_the_end(&set, 3);
    assert!(terminated && steps < 200, "{steps} steps");
    // the 10 s episode had 2000 steps: every one left is charged at least w_travel · limit²
    let floor = 1000.0 * 0.004f64.powi(2);
    assert!(last <= -floor * (2000 - steps) as f64, "{last}");
    assert!(ret < -floor * 2000.0 * 0.99, "{ret}");
    // without the charge, the same termination costs only its own step
    set.push("reward.charge_remaining=false".into());
    let (free, steps_free, last_free, _) = to_the_end(&set, 3);
    assert_eq!(steps_free, steps);
    assert!(
        last_free > -floor * 10.0 && free > ret,
        "{last_free} {free}"
    );
}

#[test]
fn flat_episodes_are_drawn_from_the_road_seed_are_quiet_and_only_on_training_roads() {
    use hisrl_envs::env::{env_config, EpisodeSpec, SuspensionEnv, TRAINING_SEED_BIT};
    use hisrl_envs::roads::Iso8608Class;
    let cfg = env_config("Passive-Active-v0", &["road.flat_probability=0.5".into()]).unwrap();
    let mut env = SuspensionEnv::new(cfg).unwrap();
    let mut obs = vec![0.0; env.observation_space().dim()];
    let mut quiet_among = |seeds: &mut dyn Iterator<Item = u64>| {
        let mut quiet = 0;
        for road_seed in seeds {
            let spec = EpisodeSpec {
                class: Iso8608Class::E,
                speed: 20.0,
                road_seed,
            };
            env.reset_to(spec, &mut obs).unwrap();
            let mut peak: f64 = 0.0;
            for _ in 0..200 {
                env.step_into(&[0.0, 0.0], &mut obs).unwrap();
                peak = peak.max(env.simulator().unwrap().signals().acc_heave.abs());
            }
            // a flat road leaves the car at rest (up to the 2 mm initial displacement's
            // ringing); a class-E road at 20 m/s shakes it by m/s²
            if peak < 0.3 {
                quiet += 1;
            }
        }
        quiet
    };
    // 20 training draws at p = 0.5: between 4 and 16 quiet ones (outside with probability
    // < 0.2 %); the test and validation roads are never flat
    let quiet = quiet_among(&mut (0..20u64).map(|s| s | TRAINING_SEED_BIT));
    assert!((4..=16).contains(&quiet), "{quiet} quiet episodes");
    assert_eq!(quiet_among(&mut (1_000_000_000..1_000_000_020u64)), 0);
    assert_eq!(quiet_among(&mut (2_000_000_000..2_000_000_010u64)), 0);
}

#[test]
fn random_bumps_are_drawn_from_the_road_seed_within_their_ranges_and_only_on_training_roads() {
    use hisrl_envs::env::{env_config, EpisodeSpec, SuspensionEnv, TRAINING_SEED_BIT};
    use hisrl_envs::roads::Iso8608Class;
    use hisrl_envs::scenario::BumpScenario;
    let overrides = [
        "road.random_bumps.probability=0.7".to_string(),
        "road.random_bumps.height=[0.05, 0.15]".to_string(),
        "road.random_bumps.length=[0.5, 3.0]".to_string(),
        "episode.seconds=5.0".to_string(),
    ];
    let cfg = env_config("Passive-Active-v0", &overrides).unwrap();
    let mut env = SuspensionEnv::new(cfg).unwrap();
    let mut obs = vec![0.0; env.observation_space().dim()];
    let (mut bumps, mut sides) = (0, Vec::new());
    for s in 0..40u64 {
        let spec = EpisodeSpec {
            class: Iso8608Class::C,
            speed: 12.0,
            road_seed: s | TRAINING_SEED_BIT,
        };
        let Some((side, run)) = env.random_bump(&spec) else {
            continue;
        };
        bumps += 1;
        sides.push(side);
        assert!((0.05..=0.15).contains(&run.height), "{run:?}");
        assert!((0.5..=3.0).contains(&run.length), "{run:?}");
        assert!((0.2..=2.0).contains(&run.start_time), "{run:?}");
        assert_eq!(run.speed, 12.0);
        // the same seed draws the same bump
        assert_eq!(env.random_bump(&spec), Some((side, run.clone())));
        // the episode's road is that bump, on the side(s) drawn, and nothing else
        env.reset_to(spec, &mut obs).unwrap();
        let mut peak = [0.0f64; 2];
        for _ in 0..(5.0 / 0.005) as usize {
            let (h, _) = env.road_now();
            peak = [peak[0].max(h[0].abs()), peak[1].max(h[1].abs())];
            env.step_into(&[0.0, 0.0], &mut obs).unwrap();
        }
        let on = |left| match side {
            BumpScenario::BumpBoth => true,
            BumpScenario::BumpLeft => left,
            BumpScenario::BumpRight => !left,
        };
        for (i, left) in [(0, true), (1, false)] {
            // the half-sine's crest lies within a 5 ms step of a sample at 12 m/s on a ≥ 0.5 m
            // bump: the sampled peak is within 1 − cos(π · 0.06 / 0.5) ≈ 7 % of the height
            let want = if on(left) { run.height } else { 0.0 };
            assert!(
                (peak[i] - want).abs() <= 0.07 * run.height + 1e-12,
                "{side:?} {run:?} {peak:?}"
            );
        }
    }
    // 40 draws at p = 0.7: between 18 and 38 bumps (outside with probability < 0.1 %); all
    // three sides among them
    assert!((18..=38).contains(&bumps), "{bumps} bumps");
    for side in [
        BumpScenario::BumpLeft,
        BumpScenario::BumpRight,
        BumpScenario::BumpBoth,
    ] {
        assert!(sides.contains(&side), "{side:?} never drawn: {sides:?}");
    }
    // held-out roads (test, validation) never carry one
    for road_seed in (1_000_000_000..1_000_000_020u64).chain(2_000_000_000..2_000_000_020) {
        let spec = EpisodeSpec {
            class: Iso8608Class::C,
            speed: 12.0,
            road_seed,
        };
        assert_eq!(env.random_bump(&spec), None);
    }
    // inert on a road of another kind: its road is the fixed one
    let mut bump = overrides.to_vec();
    bump.push("road.kind=\"bump-right\"".into());
    let fixed = SuspensionEnv::new(env_config("Passive-Active-v0", &bump).unwrap()).unwrap();
    let spec = EpisodeSpec {
        class: Iso8608Class::C,
        speed: 12.0,
        road_seed: 3 | TRAINING_SEED_BIT,
    };
    assert_eq!(fixed.random_bump(&spec), None);
    // ranges ordered and in bounds
    for (bad, field) in [
        (
            "road.random_bumps.length=[0.5, 60.0]",
            "road.random_bumps.length[1]",
        ),
        (
            "road.random_bumps.height=[0.1, 0.05]",
            "road.random_bumps.height[1]",
        ),
        (
            "road.random_bumps.probability=1.5",
            "road.random_bumps.probability",
        ),
    ] {
        let mut o = overrides.to_vec();
        o.push(bad.into());
        let e = env_config("Passive-Active-v0", &o).unwrap_err().to_string();
        assert!(e.contains(field), "{bad}: {e}");
    }
}
