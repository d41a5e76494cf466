//! The paper's bump scenarios on the HIS layouts: what the physics gives, as tests.
use hisrl_envs::physics::{HalfCarModel, PhysicsMode, Simulator, StepSettings};
use hisrl_envs::presets;
use hisrl_envs::scenario::{run_bump, BumpRun, BumpScenario, Trajectory};

fn run(name: &str, scenario: BumpScenario) -> Trajectory {
    let m = HalfCarModel::new(&presets::suspension(name).unwrap()).unwrap();
    let mut s = Simulator::new(m, PhysicsMode::Nonlinear, StepSettings::default()).unwrap();
    run_bump(&mut s, scenario, &BumpRun::default()).unwrap()
}

#[test]
fn his_paper_bump_both_gives_zero_roll() {
    let t = run("his-paper", BumpScenario::BumpBoth);
    assert_eq!(t.metrics.peak_roll, 0.0);
    assert!(t.metrics.peak_body > 0.02);
}

#[test]
fn his_paper_bump_right_cavitates_at_one_atmosphere_and_precharge_cures_it() {
    let atm = run("his-paper", BumpScenario::BumpRight);
    let pre = run("his-paper-precharged", BumpScenario::BumpRight);
    assert!(
        atm.metrics.cavitation_frac > 0.0,
        "1 atm must cavitate under a 10 cm bump"
    );
    assert!(pre.metrics.cavitation_frac < atm.metrics.cavitation_frac);
    let floor = presets::suspension("his-paper")
        .unwrap()
        .hydraulics
        .unwrap()
        .fluid
        .air_release_pressure;
    assert_eq!(
        atm.metrics.min_pressure,
        Some(floor),
        "held at the floor, never below"
    );
    for t in [&atm, &pre] {
        for (a, b) in t.circuit_contents.0.iter().zip(&t.circuit_contents.1) {
            assert!(
                ((a - b) / a).abs() < 1e-13,
                "fluid mass conserved: {a} -> {b}"
            );
        }
    }
}

#[test]
fn his_paper_roll_is_locked_so_one_wheel_bump_compresses_both_struts() {
    // the circuits make s_l = s_r up to fluid compressibility: the right bump lifts the body
    let t = run("his-paper", BumpScenario::BumpRight);
    let passive = run("passive", BumpScenario::BumpRight);
    let max_diff = t
        .rows
        .iter()
        .map(|r| (r.signals.travel[0] - r.signals.travel[1]).abs())
        .fold(0.0, f64::max);
    assert!(
        max_diff < 0.25 * t.metrics.max_travel,
        "travel difference {max_diff}"
    );
    assert!(t.metrics.peak_body > passive.metrics.peak_body);
}

#[test]
fn a_car_standing_on_a_random_road_stays_at_equilibrium_and_can_drive_off() {
    use hisrl_envs::physics::Inputs;
    use hisrl_envs::roads::{Iso8608Config, Iso8608Road, Road};
    let m = HalfCarModel::new(&presets::suspension("his-paper").unwrap()).unwrap();
    let mut s = Simulator::new(m, PhysicsMode::Nonlinear, StepSettings::default()).unwrap();
    let mut road = Iso8608Road::new(Iso8608Config::default()).unwrap();
    assert_eq!(
        road.sample(0.0).height,
        [0.0, 0.0],
        "the profile starts level"
    );
    let eq = s.state().to_vec();
    for _ in 0..200 {
        s.step(&Inputs::default(), &mut road, 0.0).unwrap();
    }
    assert_eq!(s.state(), &eq[..], "speed 0: nothing moves");
    // then accelerate from 0 to 30 m/s over 4 s (speed held per step): finite responses, and
    // the car covers Σ v_k dt = 59.925 m
    for k in 0..800 {
        let v = 30.0 * k as f64 / 800.0;
        let sig = s.step(&Inputs::default(), &mut road, v).unwrap();
        assert!(sig.acc_heave.is_finite());
    }
    assert!((s.position() - 59.925).abs() < 1e-9, "{}", s.position());
}
