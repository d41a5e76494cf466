//! Integrator convergence (`physics.md` › Numerics): at the default step settings the bump
//! scenario peak metrics stay within 1 % of a reference with 10× finer RK4 sub-steps.
use hisrl_envs::metrics::Metrics;
use hisrl_envs::physics::{HalfCarModel, PhysicsMode, Simulator, StepSettings};
use hisrl_envs::presets;
use hisrl_envs::scenario::{run_bump, BumpRun, BumpScenario};

fn peaks(m: &Metrics) -> [(&'static str, f64); 8] {
    [
        ("peak_body", m.peak_body),
        ("peak_wheel_l", m.peak_wheel_l),
        ("peak_wheel_r", m.peak_wheel_r),
        ("peak_acc", m.peak_acc),
        ("peak_roll", m.peak_roll),
        ("max_travel", m.max_travel),
        ("peak_pressure", m.peak_pressure.unwrap_or(0.0)),
        ("min_pressure", m.min_pressure.unwrap_or(0.0)),
    ]
}

fn run(name: &str, scenario: BumpScenario, settings: StepSettings) -> (Metrics, usize) {
    let m = HalfCarModel::new(&presets::suspension(name).unwrap()).unwrap();
    let mut s = Simulator::new(m, PhysicsMode::Nonlinear, settings).unwrap();
    let traj = run_bump(&mut s, scenario, &BumpRun::default()).unwrap();
    (traj.metrics, s.substeps())
}

#[test]
fn bump_peaks_are_within_one_percent_of_a_ten_times_finer_reference() {
    let default = StepSettings::default();
    let fine = StepSettings {
        max_substep: default.max_substep / 10.0,
        stability_budget: default.stability_budget / 10.0,
        accuracy_budget: default.accuracy_budget / 10.0,
        ..default.clone()
    };
    for name in presets::suspension_names() {
        for scenario in [BumpScenario::BumpBoth, BumpScenario::BumpRight] {
            let (coarse, n_coarse) = run(name, scenario, default.clone());
            let (reference, n_fine) = run(name, scenario, fine.clone());
            assert!(
                n_fine >= 10 * n_coarse - 10,
                "{name}: the reference is really finer"
            );
            for ((key, a), (_, b)) in peaks(&coarse).iter().zip(peaks(&reference).iter()) {
                if *b == 0.0 {
                    assert_eq!(*a, 0.0, "{name} {scenario:?} {key}");
                    continue;
                }
                let err = (a - b).abs() / b.abs();
                assert!(
                    err < 0.01,
                    "{name} {scenario:?} {key}: {a} vs {b} ({:.3} %)",
                    100.0 * err
                );
            }
        }
    }
}
