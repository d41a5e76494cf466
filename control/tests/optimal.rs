//! The optimal references: the H2 design model predicts what the linear plant does under the
//! controllers built on it, and only with the right weighting filter; its chatter filter
//! predicts the force above 20 Hz a chatter penalty holds down.
use hisrl_control::{
    DesignError, DesignModel, Lqg, Penalties, Predicted, SensorNoise, Uncontrolled, H2,
};
use hisrl_envs::controller::Controller;
use hisrl_envs::env::{make, EpisodeSpec, SuspensionEnv};
use hisrl_envs::iso2631::{Weighting, WeightingFilter};
use hisrl_envs::metrics::Metrics;
use hisrl_envs::roads::Iso8608Class;
use hisrl_envs::runner::run_episode;

/// The reward's penalties: one point of the front.
const PENALTIES: Penalties = Penalties {
    travel: 1000.0,
    tyre: 1.0,
    force: 0.1,
    chatter: 0.0,
};

/// RMS over 8 class-C roads at 15 m/s of the two mean squares `squares` picks from each
/// episode's metrics.
fn rms_over_roads(
    env: &mut SuspensionEnv,
    c: &mut dyn Controller,
    squares: impl Fn(&Metrics) -> [f64; 2],
) -> (f64, f64) {
    let mut sum = [0.0; 2];
    for seed in 0..8 {
        let spec = EpisodeSpec {
            class: Iso8608Class::C,
            speed: 15.0,
            road_seed: 9000 + seed,
        };
        let m = run_episode(env, c, spec, false).unwrap().summary.metrics;
        let [a, b] = squares(&m);
        sum[0] += a;
        sum[1] += b;
    }
    ((sum[0] / 8.0).sqrt(), (sum[1] / 8.0).sqrt())
}

/// RMS over 8 class-C roads at 15 m/s of `rms_acc_w` and of the strut travel.
fn simulated(env: &mut SuspensionEnv, c: &mut dyn Controller) -> (f64, f64) {
    rms_over_roads(env, c, |m| {
        [
            m.rms_acc_w.powi(2),
            0.5 * (m.rms_travel_l.powi(2) + m.rms_travel_r.powi(2)),
        ]
    })
}

fn linear_passive_car() -> SuspensionEnv {
    make("Passive-Active-v0", &["physics=linear".into()]).unwrap()
}

fn within(predicted: f64, simulated: f64, tolerance: f64) -> bool {
    (predicted / simulated - 1.0).abs() <= tolerance
}

#[test]
fn the_design_model_predicts_the_linear_plant_uncontrolled_under_h2_and_under_lqg() {
    let mut env = linear_passive_car();
    let design = DesignModel::new(&env).unwrap();
    let open = design.predict(&design.zero_gain()).unwrap();
    let mut uncontrolled = Uncontrolled::new(&env);
    let (acc, travel) = simulated(&mut env, &mut uncontrolled);
    // 3 %: 8 roads of 10 s are a finite sample of the stationary process (measured 0.6 %)
    assert!(within(open.rms_acc_w, acc, 0.03), "{open:?} vs {acc}");
    assert!(
        within(open.rms_travel, travel, 0.03),
        "{open:?} vs {travel}"
    );
    let gain = design.gain(&PENALTIES).unwrap();
    let mut h2 = H2::from_design(&env, &design, gain.clone(), PENALTIES).unwrap();
    let mut lqg = Lqg::from_design(&env, &design, gain, SensorNoise::default()).unwrap();
    let checks: [(&str, Predicted, &mut dyn Controller); 2] = [
        ("h2", h2.predict(&design).unwrap(), &mut h2),
        ("lqg", lqg.predict(&design).unwrap(), &mut lqg),
    ];
    for (name, predicted, controller) in checks {
        let (acc, travel) = simulated(&mut env, controller);
        // comfort within 10 % of the prediction (measured 1.4 % and 1.2 %); travel 10 % (measured 4.5 %)
        assert!(
            within(predicted.rms_acc_w, acc, 0.10),
            "{name}: {predicted:?} vs {acc}"
        );
        assert!(
            within(predicted.rms_travel, travel, 0.10),
            "{name}: {predicted:?} vs {travel}"
        );
        assert!(
            acc < 0.6 * open.rms_acc_w,
            "{name} barely improves comfort: {acc}"
        );
    }
}

#[test]
fn a_wrong_heave_weighting_in_the_design_model_misses_the_simulated_comfort() {
    let mut env = linear_passive_car();
    let fs = 1.0 / env.config().episode.control_dt;
    let we = WeightingFilter::new(Weighting::We, fs).state_space();
    // We (the roll weighting) in place of Wk: it stresses 1 Hz, Wk 4–8 Hz
    let wrong = DesignModel::with_weightings(&env, [we.clone(), we]).unwrap();
    let gain = wrong.gain(&PENALTIES).unwrap();
    let mut h2 = H2::from_design(&env, &wrong, gain, PENALTIES).unwrap();
    let predicted = h2.predict(&wrong).unwrap();
    let (acc, _) = simulated(&mut env, &mut h2);
    assert!(
        !within(predicted.rms_acc_w, acc, 0.10),
        "a wrong filter went unnoticed: {predicted:?} vs {acc}"
    );
}

#[test]
fn optimal_controllers_need_active_forces_and_positive_penalties() {
    let env = make("HisPaper-SemiActive-v0", &[]).unwrap();
    assert!(matches!(
        H2::new(&env, PENALTIES),
        Err(DesignError::NotActive(_))
    ));
    let env = linear_passive_car();
    let bad = Penalties {
        travel: f64::NAN,
        ..PENALTIES
    };
    let err = H2::new(&env, bad).unwrap_err();
    assert!(err.to_string().contains("travel"), "{err}");
}

/// The linear passive car with active forces through a 20 Hz lag acting one step late, under a
/// force-rate weight of 0.2.
fn lagged_late_env() -> SuspensionEnv {
    make(
        "Passive-Active-v0",
        &[
            "physics=linear".into(),
            "action.lag=0.0079577".into(),
            "action.latency_steps=1".into(),
            "reward.w_rate=0.2".into(),
        ],
    )
    .unwrap()
}

#[test]
fn with_a_lagged_late_actuator_the_design_predicts_the_plant_and_costs_comfort() {
    // a 20 Hz lag, one step of latency and a force-rate weight: the design models the
    // actuator's states (no rate limit: a saturation the linear design leaves out)
    let mut env = lagged_late_env();
    let design = DesignModel::new(&env).unwrap();
    let gain = design.gain(&PENALTIES).unwrap();
    let mut h2 = H2::from_design(&env, &design, gain.clone(), PENALTIES).unwrap();
    let mut lqg = Lqg::from_design(&env, &design, gain, SensorNoise::default()).unwrap();
    let ideal = {
        // the ideal actuator under the same force-rate weight: only the lag and latency differ
        let e = make(
            "Passive-Active-v0",
            &["physics=linear".into(), "reward.w_rate=0.2".into()],
        )
        .unwrap();
        let d = DesignModel::new(&e).unwrap();
        d.predict(&d.gain(&PENALTIES).unwrap()).unwrap().rms_acc_w
    };
    let checks: [(&str, Predicted, &mut dyn Controller); 2] = [
        ("h2", h2.predict(&design).unwrap(), &mut h2),
        ("lqg", lqg.predict(&design).unwrap(), &mut lqg),
    ];
    for (name, predicted, controller) in checks {
        let (acc, _) = simulated(&mut env, controller);
        // the same 10 % as on the ideal actuator
        assert!(
            within(predicted.rms_acc_w, acc, 0.10),
            "{name}: {predicted:?} vs {acc}"
        );
        // a slower actuator cannot do better than the ideal one
        assert!(
            predicted.rms_acc_w > ideal,
            "{name}: {predicted:?} vs {ideal}"
        );
    }
}

/// RMS over 8 class-C roads at 15 m/s of `rms_acc_w` and of `rms_force_hf`.
fn comfort_and_chatter(env: &mut SuspensionEnv, c: &mut dyn Controller) -> (f64, f64) {
    rms_over_roads(env, c, |m| [m.rms_acc_w.powi(2), m.rms_force_hf.powi(2)])
}

#[test]
fn a_chatter_penalty_lowers_the_force_above_20_hz_the_design_predicts_and_the_plant_shows() {
    let mut env = lagged_late_env();
    // without the filter a chatter penalty is refused, not ignored
    let plain = DesignModel::new(&env).unwrap();
    let smooth = Penalties {
        chatter: 100.0,
        ..PENALTIES
    };
    assert_eq!(plain.gain(&smooth), Err(DesignError::NoChatterFilter));
    let design = DesignModel::with_chatter(&env).unwrap();
    // the filter's states enter no cost at zero penalty: the same design (1e-6: the balancing
    // and the Riccati iteration see a larger matrix)
    let free = design.predict(&design.gain(&PENALTIES).unwrap()).unwrap();
    let before = plain.predict(&plain.gain(&PENALTIES).unwrap()).unwrap();
    assert!(
        within(free.rms_acc_w, before.rms_acc_w, 1e-6),
        "{free:?} vs {before:?}"
    );
    assert_eq!(before.rms_force_hf, None);
    let gain = design.gain(&smooth).unwrap();
    let mut h2 = H2::from_design(&env, &design, gain, smooth).unwrap();
    let predicted = h2.predict(&design).unwrap();
    let (free_hf, smooth_hf) = (free.rms_force_hf.unwrap(), predicted.rms_force_hf.unwrap());
    assert!(smooth_hf < 0.5 * free_hf, "{predicted:?} vs {free:?}");
    // and comfort pays for it
    assert!(
        predicted.rms_acc_w > free.rms_acc_w,
        "{predicted:?} vs {free:?}"
    );
    let (acc, hf) = comfort_and_chatter(&mut env, &mut h2);
    // 10 %: as for comfort above (8 roads; the high band is sampled as well as the rest)
    assert!(within(smooth_hf, hf, 0.10), "{predicted:?} vs {hf} N");
    assert!(
        within(predicted.rms_acc_w, acc, 0.10),
        "{predicted:?} vs {acc}"
    );
}

/// The linear passive car with noisy sensors whose band limits are `bands` (a TOML list of
/// `*_bandwidth = hz`).
fn sensed_passive_car(bands: &str) -> SuspensionEnv {
    let noise = format!(
        "observation.noise={{accel_density=1.47e-3, accel_bias=0.0, gyro_density=8.7e-4, \
         travel_resolution=2.4e-4, {bands}}}"
    );
    make("Passive-Active-v0", &["physics=linear".into(), noise]).unwrap()
}

#[test]
fn lqg_reads_band_limited_sensors_through_their_filters_states() {
    // slow sensors, so that their lag matters: a 10 Hz gyro and ride-height sensor
    let slow = "accel_bandwidth=100.0, gyro_bandwidth=10.0, travel_bandwidth=10.0";
    let mut env = sensed_passive_car(slow);
    let design = DesignModel::new(&env).unwrap();
    let gain = design.gain(&PENALTIES).unwrap();
    let noise = SensorNoise::for_env(&env);
    let mut aware = Lqg::from_design(&env, &design, gain, noise).unwrap();
    let predicted = aware.predict(&design).unwrap();
    let (acc, _) = simulated(&mut env, &mut aware);
    // the design model, filters included, predicts the linear plant under it: 10 % as above
    // (measured 2.4 %)
    assert!(
        within(predicted.rms_acc_w, acc, 0.10),
        "{predicted:?} vs {acc}"
    );
    // the same law designed as if the sensors were unfiltered reads the lagged signals as
    // the present ones, and rides worse (measured +12 %)
    let blind_env = sensed_passive_car(
        "accel_bandwidth=0.0, gyro_bandwidth=0.0, travel_bandwidth=0.0, pressure_bandwidth=0.0",
    );
    let mut blind = Lqg::new(&blind_env, PENALTIES, SensorNoise::for_env(&blind_env)).unwrap();
    let (blind_acc, _) = simulated(&mut env, &mut blind);
    assert!(blind_acc > 1.03 * acc, "{blind_acc} vs {acc}");
}

#[test]
fn lqg_reads_the_current_frame_of_a_stacked_observation() {
    // the realistic plant (noise, band limits, lagged actuator, a turn), alone and with two
    // past frames: the filter reads the current frame and rides bit for bit the same
    let set = |extra: &[&str]| {
        let mut s = vec!["observation.lateral=true".to_string()];
        s.extend(extra.iter().map(|e| e.to_string()));
        s
    };
    let spec = EpisodeSpec {
        class: Iso8608Class::C,
        speed: 15.0,
        road_seed: 9000,
    };
    let mut cost = Vec::new();
    for extra in [
        &[][..],
        &["observation.history=2", "observation.history_stride=5"],
    ] {
        let mut env = make("HisClassic-Realistic-v0", &set(extra)).unwrap();
        let mut lqg = Lqg::new(&env, PENALTIES, SensorNoise::for_env(&env)).unwrap();
        let run = run_episode(&mut env, &mut lqg, spec, false).unwrap();
        cost.push(run.summary.metrics.rms_acc_w.to_bits());
    }
    assert_eq!(cost[0], cost[1]);
}
