//! Integrator convergence (`physics.md` › Numerics): at the default step settings the bump
//! scenario peak metrics stay within 1 % of a conventional fixed-step RK4 reference at 1e-5 s,
//! at least 10× finer than any default sub-step (those are capped at 2.5/ρ₀ ≈ 0.46 ms for
//! his-paper, and at 1 ms everywhere).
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

fn run(name: &str, scenario: BumpScenario, settings: StepSettings) -> Metrics {
    let m = HalfCarModel::new(&presets::suspension(name).unwrap()).unwrap();
    let mut s = Simulator::new(m, PhysicsMode::Nonlinear, settings).unwrap();
    run_bump(&mut s, scenario, &BumpRun::default())
        .unwrap()
        .metrics
}

#[test]
fn bump_peaks_are_within_one_percent_of_a_fine_fixed_step_rk4_reference() {
    let default = StepSettings::default();
    // a loose tolerance accepts every step, so h sits at its cap: fixed-step RK4 at 1e-5 s
    let fine = StepSettings {
        max_substep: 1e-5,
        tolerance: 1e3,
        ..default.clone()
    };
    for name in presets::suspension_names() {
        for scenario in [BumpScenario::BumpBoth, BumpScenario::BumpRight] {
            let coarse = run(name, scenario, default.clone());
            let reference = run(name, scenario, fine.clone());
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

#[test]
fn a_loose_tolerance_would_fail_the_convergence_check() {
    // guards the test above: the check can fail (error control off, steps at the stability cap)
    let loose = StepSettings {
        tolerance: 1e3,
        ..StepSettings::default()
    };
    let fine = StepSettings {
        max_substep: 1e-5,
        tolerance: 1e3,
        ..StepSettings::default()
    };
    let a = run("his-paper", BumpScenario::BumpBoth, loose).peak_acc;
    let b = run("his-paper", BumpScenario::BumpBoth, fine).peak_acc;
    assert!((a - b).abs() / b > 0.01, "{a} vs {b}");
}
