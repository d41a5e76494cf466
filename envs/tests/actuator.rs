//! The actuator of `[action]` (latency, first-order lag, rate limit), its observation group and
//! the domain randomisation of training episodes (`[randomize]`): each does what its
//! documentation states, exactly, and changes nothing when it is off.
use hisrl_envs::env::{
    make, mirror_of, Env, EpisodeSpec, SuspensionEnv, GYRO_DENSITY, TRAINING_SEED_BIT,
    TRAVEL_RESOLUTION,
};
use hisrl_envs::roads::Iso8608Class;

const ID: &str = "HisClassic-Active-v0";

fn env(set: &[&str]) -> SuspensionEnv {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    make(ID, &set).unwrap()
}

/// Acting force per step of the left strut under a unit step command from rest.
fn step_response(set: &[&str], steps: usize) -> Vec<f64> {
    let mut e = env(set);
    e.reset(Some(1));
    (0..steps)
        .map(|_| e.step(&[0.5, 0.0]).unwrap().info.force[0])
        .collect()
}

#[test]
fn without_an_actuator_model_the_force_is_the_command() {
    for f in step_response(&[], 5) {
        assert_eq!(f, 1000.0);
    }
}

#[test]
fn one_step_of_latency_delays_the_command_by_exactly_one_step() {
    let f = step_response(&["action.latency_steps=1"], 4);
    assert_eq!(f, [0.0, 1000.0, 1000.0, 1000.0]);
}

#[test]
fn the_lag_follows_its_first_order_step_response() {
    let (tau, dt) = (0.01f64, 0.005f64);
    let f = step_response(&["action.lag=0.01"], 20);
    let keep = (-dt / tau).exp();
    for (k, v) in f.iter().enumerate() {
        let expected = 1000.0 * (1.0 - keep.powi(k as i32 + 1));
        // the recursion F ← F + (c − F)(1 − e^{−Δt/τ}) against its closed form: rounding only
        assert!((v - expected).abs() < 1e-9, "step {k}: {v} vs {expected}");
    }
}

#[test]
fn the_rate_limit_caps_the_force_change_per_step() {
    // 40 kN/s at 5 ms: 200 N per step, so 1 kN is reached on the fifth step
    let f = step_response(&["action.rate_limit=40000"], 6);
    let expected = [200.0, 400.0, 600.0, 800.0, 1000.0, 1000.0];
    for (v, e) in f.iter().zip(expected) {
        assert!((v - e).abs() < 1e-9, "{f:?}");
    }
}

#[test]
fn the_actuator_group_observes_the_acting_force_and_the_last_command() {
    let set = [
        "action.latency_steps=1",
        "action.lag=0.01",
        "observation.actuator=true",
    ];
    let mut e = env(&set);
    let names = e.observation_names().to_vec();
    let at = names
        .iter()
        .position(|n| n.starts_with("actuator:"))
        .unwrap();
    assert_eq!(names.len(), at + 4);
    let (obs, _) = e.reset(Some(2));
    assert_eq!(&obs[at..], [0.0; 4]);
    for a in [[0.5f32, -0.25], [0.1, 0.2], [-1.0, 1.0]] {
        let s = e.step(&a).unwrap();
        let fmax = 2000.0;
        let f: Vec<f32> = s.info.force.iter().map(|f| (f / fmax) as f32).collect();
        assert_eq!(&s.obs[at..at + 2], f);
        assert_eq!(&s.obs[at + 2..], a);
    }
    // the group mirrors by its layout: left and right swap, no sign changes
    let cfg = e.config();
    let m = mirror_of(ID, e.observation_layout(), cfg.action.mode, [0.75, 0.75]).unwrap();
    assert_eq!(m.observation.source[at..], [at + 1, at, at + 3, at + 2]);
    assert!(m.observation.sign[at..].iter().all(|s| *s == 1.0));
}

#[test]
fn the_realistic_env_has_every_model_on() {
    let e = make("HisClassic-Realistic-v0", &[]).unwrap();
    let c = e.config();
    assert!(c.action.lag.is_some() && c.action.rate_limit.is_some());
    assert_eq!(c.action.latency_steps, 1);
    assert!(c.observation.actuator);
    let n = c.observation.noise.as_ref().unwrap();
    assert_eq!(
        (n.gyro_density, n.travel_resolution),
        (GYRO_DENSITY, TRAVEL_RESOLUTION)
    );
    assert!(e.mirror().is_ok());
}

#[test]
fn bad_actuator_fields_are_refused_by_name() {
    for (set, field) in [
        (&["action.latency_steps=2"][..], "action.latency_steps"),
        (&["action.rate_limit=-5.0"], "action.rate_limit"),
        (&["action.lag=0.0"], "action.lag"),
        (&["randomize.lag=[0.0, 0.01]"], "randomize.lag[0]"),
        (&["randomize.payload=[50.0, 10.0]"], "randomize.payload[1]"),
        (&["randomize.speed=[-1.0, 10.0]"], "randomize.speed[0]"),
        (
            &["randomize.noise_scale=[0.0, 20.0]"],
            "randomize.noise_scale[1]",
        ),
    ] {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let e = make(ID, &set).unwrap_err().to_string();
        assert!(e.contains(field), "{set:?}: {e}");
    }
    for (set, field) in [
        ("action.rate_limit=1e5", "action.rate_limit"),
        ("observation.actuator=true", "observation.actuator"),
        ("action.latency_steps=1", "action.latency_steps"),
    ] {
        let e = make("HisPaper-SemiActive-v0", &[set.to_string()])
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{set}: {e}");
    }
}

const RANDOMIZED: [&str; 6] = [
    "action.lag=0.008",
    "randomize.classes=['A','D']",
    "randomize.speed=[5.0, 30.0]",
    "randomize.payload=[0.0, 75.0]",
    "randomize.fluid_temperature=[-20.0, 80.0]",
    "randomize.lag=[0.004, 0.02]",
];

#[test]
fn training_episodes_draw_their_plant_and_held_out_ones_run_the_nominal_one() {
    let mut e = env(&RANDOMIZED);
    let nominal_mass = e.suspension().unwrap().vehicle.body_mass;
    let mut masses = Vec::new();
    for seed in 0..6 {
        e.reset(Some(seed));
        let ep = e.episode();
        assert!(ep.road_seed & TRAINING_SEED_BIT != 0);
        assert!(matches!(ep.class, Iso8608Class::A | Iso8608Class::D));
        assert!((5.0..=30.0).contains(&ep.speed));
        let d = e.episode_draw();
        assert!(d.lag.is_some_and(|l| (0.004..=0.02).contains(&l)));
        let mass = e.simulator().unwrap().model().config().vehicle.body_mass;
        assert!((mass - nominal_mass - d.payload).abs() < 1e-9);
        masses.push(mass);
    }
    assert!(
        masses.iter().any(|m| (m - masses[0]).abs() > 1.0),
        "{masses:?}"
    );
    // a held-out road: the nominal plant, lag and operating point, whatever came before
    let spec = EpisodeSpec {
        class: Iso8608Class::C,
        speed: 15.0,
        road_seed: 1_000_000_000,
    };
    let mut obs = vec![0.0; e.observation_space().dim()];
    e.reset_to(spec, &mut obs).unwrap();
    assert_eq!(
        e.simulator().unwrap().model().config().vehicle.body_mass,
        nominal_mass
    );
    assert_eq!(e.episode_draw().lag, None);
    let mut fresh = env(&RANDOMIZED);
    let mut obs2 = obs.clone();
    fresh.reset_to(spec, &mut obs2).unwrap();
    for _ in 0..200 {
        let a = e.step(&[0.3, -0.2]).unwrap();
        let b = fresh.step(&[0.3, -0.2]).unwrap();
        assert_eq!(
            a.obs, b.obs,
            "a held-out episode does not depend on the ones before"
        );
    }
}

#[test]
fn randomized_training_is_seeded() {
    let run = |seed| {
        let mut e = env(&RANDOMIZED);
        e.reset(Some(seed));
        (0..100)
            .map(|_| e.step(&[0.2, 0.1]).unwrap().reward.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(11), run(11));
    assert_ne!(run(11), run(12));
}
