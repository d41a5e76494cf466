//! The full car's environments: the mirror maps the car over a left bump onto the car over a
//! right bump, the reward carries the ISO-weighted pitch, the metrics summarise it, runs are
//! bit-identical per seed, and what the full car does not have yet is refused by name.
use hisrl_envs::env::{make, Env, EpisodeSpec, K_RY};
use hisrl_envs::roads::Iso8608Class;

const HIS: &str = "FullCar-HisClassic-Active-v0";

fn set(overrides: &[&str]) -> Vec<String> {
    overrides.iter().map(|s| s.to_string()).collect()
}

#[test]
fn the_mirror_maps_the_car_over_a_left_bump_onto_the_car_over_a_right_bump() {
    // no initial noise: the two runs differ only by the side of the bump
    let base = ["episode.initial_noise=0.0", "episode.seconds=1.5"];
    let mut runs = Vec::new();
    for kind in ["bump-left", "bump-right"] {
        let road = format!("road.kind=\"{kind}\"");
        let mut overrides = set(&base);
        overrides.extend(set(&[
            &road,
            "observation.lateral=true",
            "observation.actuator=true",
        ]));
        let mut env = make(HIS, &overrides).unwrap();
        let mirror = env.mirror().unwrap();
        let (mut obs, _) = env.reset(Some(3));
        let mut trace = vec![obs.clone()];
        // an action pattern and its mirror image
        let pattern = [0.3f32, -0.2, 0.1, 0.4];
        let mut action = pattern;
        if kind == "bump-right" {
            mirror.action.apply(&pattern, &mut action);
        }
        loop {
            let s = env.step(&action).unwrap();
            obs = s.obs;
            trace.push(obs.clone());
            if s.terminated || s.truncated {
                break;
            }
        }
        runs.push((trace, mirror));
    }
    let (left, mirror) = &runs[0];
    let (right, _) = &runs[1];
    assert_eq!(mirror.action.source, [1, 0, 3, 2]);
    assert_eq!(mirror.observation.defect(left[0].len()), None);
    let mut worst = 0.0f32;
    for (l, r) in left.iter().zip(right) {
        let mut m = vec![0.0; l.len()];
        mirror.observation.apply(l, &mut m);
        for (a, b) in m.iter().zip(r) {
            worst = worst.max((a - b).abs());
        }
    }
    // the two runs are mirror images in exact arithmetic; the sums of the left and right
    // corners round differently, ~1e-12 of O(1) entries after f32 rounding
    assert!(worst < 1e-5, "largest mirror mismatch {worst}");
    // and the bump did move the car
    let moved = left.iter().flatten().fold(0.0f32, |a, v| a.max(v.abs()));
    assert!(moved > 0.1, "{moved}");
}

#[test]
fn the_reward_weighs_the_pitch_as_iso_2631_does() {
    // every term but the rotational ones off: r = −w_roll ((k_rx θ̈_w)² + (k_ry φ̈_w)²)
    let overrides = set(&[
        "reward.w_acc=0.0",
        "reward.w_travel=0.0",
        "reward.w_tyre=0.0",
        "reward.w_force=0.0",
        "reward.w_roll=2.0",
    ]);
    let mut env = make(HIS, &overrides).unwrap();
    env.reset(Some(1));
    let mut pitched = 0;
    for _ in 0..400 {
        let s = env.step(&[0.0; 4]).unwrap();
        let (r, p) = (s.info.roll_acc_w, s.info.pitch_acc_w);
        let want = -2.0 * ((0.63 * r).powi(2) + (K_RY * p).powi(2));
        // the same expression in another order: a few ulps
        assert!(
            (s.reward - want).abs() <= 1e-12 * want.abs().max(1e-300),
            "{s:?}"
        );
        pitched += usize::from(p.abs() > 1e-3);
    }
    assert!(pitched > 100, "the road pitches the car: {pitched} steps");
}

#[test]
fn the_metrics_summarise_the_pitch_on_the_full_car_alone() {
    let spec = EpisodeSpec {
        class: Iso8608Class::C,
        speed: 15.0,
        road_seed: 7,
    };
    let mut full = make(HIS, &set(&["episode.seconds=2.0"])).unwrap();
    let mut half = make("HisClassic-Active-v0", &set(&["episode.seconds=2.0"])).unwrap();
    let mut obs = vec![0.0; 64];
    for env in [&mut full, &mut half] {
        let n = env.observation_space().dim();
        let a = vec![0.0; env.action_space().dim()];
        env.reset_to(spec, &mut obs[..n]).unwrap();
        while !env.step(&a).map(|s| s.truncated || s.terminated).unwrap() {}
    }
    let (f, h) = (full.episode_metrics(), half.episode_metrics());
    assert!(f.rms_pitch_acc_w.is_some_and(|p| p > 0.05), "{f:?}");
    assert!(f.peak_pitch.is_some_and(|p| p > 1e-4), "{f:?}");
    assert_eq!((h.rms_pitch_acc_w, h.peak_pitch), (None, None));
    let json = serde_json::to_value(&h).unwrap();
    assert!(json.get("rms_pitch_acc_w").is_none(), "{json}");
    assert_eq!(full.corners(), 4);
    assert_eq!(full.action_space().dim(), 4);
}

#[test]
fn a_seed_gives_the_same_bits_twice() {
    let run = || {
        let mut env = make(HIS, &set(&["road.manoeuvre_probability=0.5"])).unwrap();
        let (mut obs, _) = env.reset(Some(11));
        let mut bits = Vec::new();
        for t in 0..600 {
            let a = [(t as f32 * 0.01).sin(), 0.2, -0.1, 0.05];
            let s = env.step(&a).unwrap();
            bits.push(s.reward.to_bits());
            obs = s.obs;
            if s.terminated || s.truncated {
                obs = env.reset(None).0;
            }
        }
        bits.extend(obs.iter().map(|v| u64::from(v.to_bits())));
        bits
    };
    assert_eq!(run(), run());
}

#[test]
fn what_the_full_car_does_not_have_yet_is_refused_by_name() {
    for (overrides, field) in [
        (&["observation.mode=\"full_state\""][..], "observation.mode"),
        (&["observation.noise={}"][..], "observation.noise"),
        (&["randomize.payload=[0.0, 75.0]"][..], "randomize"),
        (&["physics=\"linear\""][..], "physics"),
    ] {
        let e = make(HIS, &set(overrides)).unwrap_err().to_string();
        assert!(e.contains(field), "{overrides:?}: {e}");
    }
    // speed randomisation is accepted
    make(HIS, &set(&["randomize.speed=[10.0, 20.0]"])).unwrap();
}
