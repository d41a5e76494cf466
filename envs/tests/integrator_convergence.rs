//! Integrator convergence (`docs/physics.md` › Numerics): at the default step settings the bump
//! scenario peak metrics, and the rms figures of random roads for every preset that does not
//! cavitate, stay within 1 % of a conventional fixed-step RK4 reference at 1e-5 s (roads: 2e-5 s),
//! at least 10× finer than any default sub-step (those are capped at 2.5/ρ₀ ≈ 0.46 ms for
//! his-paper, and at 1 ms everywhere).
use hisrl_envs::metrics::Metrics;
use hisrl_envs::physics::{HalfCarModel, Integrator, PhysicsMode, Simulator, StepSettings};
use hisrl_envs::presets;
use hisrl_envs::roads::{Iso8608Class, Iso8608Config, Iso8608Road};
use hisrl_envs::scenario::{record, run_bump, BumpRun, BumpScenario};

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

/// Conventional fixed-step RK4 at `h` [s]: a loose tolerance accepts every step at the cap.
fn fixed_step_rk4(h: f64) -> StepSettings {
    StepSettings {
        max_substep: h,
        tolerance: 1e3,
        method: Integrator::Rk4,
        ..StepSettings::default()
    }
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
    let fine = fixed_step_rk4(1e-5);
    // the default of every preset, and where that is the exponential step Rosenbrock-W too,
    // its fallback
    let w = StepSettings {
        method: Integrator::RosenbrockW,
        ..StepSettings::default()
    };
    for name in presets::suspension_names() {
        let model = HalfCarModel::new(&presets::suspension(name).unwrap()).unwrap();
        let mut settings = vec![StepSettings::default()];
        if Integrator::Auto.resolve(&model) == Integrator::Exponential {
            settings.push(w.clone());
        }
        for scenario in [BumpScenario::BumpBoth, BumpScenario::BumpRight] {
            let reference = run(name, scenario, fine.clone());
            for st in &settings {
                let coarse = run(name, scenario, st.clone());
                let method = st.method.name();
                for ((key, a), (_, b)) in peaks(&coarse).iter().zip(peaks(&reference).iter()) {
                    if *b == 0.0 {
                        // an exact zero of RK4 (roll on the symmetric bump) is rounding-level
                        // for the implicit and exponential steps, whose LU and matrix
                        // exponentials are not mirror-exact
                        assert!(a.abs() < 1e-9, "{name} {scenario:?} {method} {key}: {a}");
                        continue;
                    }
                    let err = (a - b).abs() / b.abs();
                    assert!(
                        err < 0.01,
                        "{name} {scenario:?} {method} {key}: {a} vs {b} ({:.3} %)",
                        100.0 * err
                    );
                }
            }
        }
    }
}

#[test]
fn a_loose_tolerance_would_fail_the_convergence_check() {
    // guards the test above: the check can fail (error control off, steps at the stability cap)
    let loose = StepSettings {
        tolerance: 1e3,
        method: Integrator::Rk4,
        ..StepSettings::default()
    };
    let fine = fixed_step_rk4(1e-5);
    let a = run("his-paper", BumpScenario::BumpBoth, loose).peak_acc;
    let b = run("his-paper", BumpScenario::BumpBoth, fine).peak_acc;
    assert!((a - b).abs() / b > 0.01, "{a} vs {b}");
}

/// RMS figures of `name` over 5 s of an ISO road of `class` at 15 m/s.
fn road_rms(name: &str, class: Iso8608Class, speed: f64, settings: StepSettings) -> [f64; 3] {
    let m = HalfCarModel::new(&presets::suspension(name).unwrap()).unwrap();
    let mut s = Simulator::new(m, PhysicsMode::Nonlinear, settings).unwrap();
    let mut road = Iso8608Road::new(Iso8608Config {
        class,
        seed: 7,
        ..Iso8608Config::default()
    })
    .unwrap();
    let m = record(&mut s, &mut road, None, speed, 5.0).unwrap().metrics;
    [m.rms_acc_w, m.rms_travel_l, m.rms_tyre_dyn]
}

#[test]
fn random_road_rms_figures_converge_for_every_preset_that_does_not_cavitate() {
    // The 1-atm `his-paper` (and its valve variant) is left out: its cavities collapse on
    // every class-C road, and its rms body acceleration over 5 s scatters by ±4 % between
    // tolerances 2e-3…2e-5 and fixed steps 2e-5…5e-6 s (3.04–3.27 m/s², measured): no
    // integrator setting converges it, so its random-road figures carry that uncertainty.
    let default = StepSettings::default();
    let fine = fixed_step_rk4(2e-5);
    for name in ["passive", "his-paper-precharged", "his-classic"] {
        // 40 m/s: the road's cut-off at 320 Hz, the exponential step's road floor in use
        for (class, speed) in [
            (Iso8608Class::C, 15.0),
            (Iso8608Class::E, 15.0),
            (Iso8608Class::C, 40.0),
        ] {
            let a = road_rms(name, class, speed, default.clone());
            let b = road_rms(name, class, speed, fine.clone());
            for (k, (x, y)) in a.iter().zip(&b).enumerate() {
                let err = (x - y).abs() / y.abs();
                // 1 %, as for the bump peaks; measured ≤ 0.1 %. On roads the sub-steps sit
                // mostly at their stability cap, so this guards the cap and any other
                // integrator (a Rosenbrock-W step per control interval with the equilibrium
                // Jacobian missed it by 22 % on his-paper-precharged), not the tolerance.
                assert!(
                    err < 0.01,
                    "{name} {class:?} {speed} m/s figure {k}: {x} vs {y}"
                );
            }
        }
    }
}

#[test]
fn a_loose_rosenbrock_tolerance_would_fail_the_convergence_check() {
    // guards the bump test for the implicit sub-steps: at 30× the default tolerance the
    // lowest pressure on his-classic's bump drifts by more than 1 %
    let loose = StepSettings {
        method: Integrator::RosenbrockW,
        w_tolerance: 3.0,
        ..StepSettings::default()
    };
    let fine = fixed_step_rk4(1e-5);
    let a = run("his-classic", BumpScenario::BumpBoth, loose);
    let b = run("his-classic", BumpScenario::BumpBoth, fine);
    let worst = peaks(&a)
        .iter()
        .zip(peaks(&b).iter())
        .filter(|(_, (_, y))| *y != 0.0)
        .map(|((_, x), (_, y))| (x - y).abs() / y.abs())
        .fold(0.0, f64::max);
    assert!(worst > 0.01, "worst peak error {:.3} %", 100.0 * worst);
}

#[test]
fn a_loose_exponential_tolerance_would_fail_the_convergence_check() {
    // guards the bump test for the exponential sub-steps: at 1.5× the default tolerance the
    // lowest pressure on his-classic's bump drifts by more than 1 % (measured 1.4 %)
    let loose = StepSettings {
        exp_tolerance: 0.3,
        ..StepSettings::default()
    };
    let a = run("his-classic", BumpScenario::BumpBoth, loose);
    let b = run("his-classic", BumpScenario::BumpBoth, fixed_step_rk4(1e-5));
    let err = (a.min_pressure.unwrap() - b.min_pressure.unwrap()) / b.min_pressure.unwrap();
    assert!(
        err.abs() > 0.01,
        "lowest pressure off by {:.3} %",
        100.0 * err
    );
}

#[test]
fn auto_steps_precharged_networks_exponentially_and_the_rest_by_rk4() {
    for (name, expected) in [
        ("passive", Integrator::Rk4),
        ("his-paper", Integrator::Rk4),
        ("his-paper-valves", Integrator::Rk4),
        ("his-paper-precharged", Integrator::Exponential),
        ("his-classic", Integrator::Exponential),
    ] {
        let m = HalfCarModel::new(&presets::suspension(name).unwrap()).unwrap();
        let s = Simulator::new(m, PhysicsMode::Nonlinear, StepSettings::default()).unwrap();
        assert_eq!(s.integrator(), expected, "{name}");
    }
}

#[test]
fn a_reset_forgets_the_integrator_history_so_a_rerun_repeats_the_first_bit_for_bit() {
    // class E ends the first run with the exponential step below its top level
    for (method, class) in [
        (Integrator::RosenbrockW, Iso8608Class::A),
        (Integrator::Exponential, Iso8608Class::E),
    ] {
        reset_repeats(method, class);
    }
}

fn reset_repeats(method: Integrator, class: Iso8608Class) {
    let m = HalfCarModel::new(&presets::suspension("his-classic").unwrap()).unwrap();
    let settings = StepSettings {
        method,
        ..StepSettings::default()
    };
    let mut s = Simulator::new(m, PhysicsMode::Nonlinear, settings).unwrap();
    // W's Jacobian, its age and the step levels are history: a reset must drop them
    let inputs = hisrl_envs::physics::Inputs::default();
    let trace = |s: &mut Simulator| {
        let mut road = Iso8608Road::new(Iso8608Config {
            class,
            seed: 11,
            ..Iso8608Config::default()
        })
        .unwrap();
        let mut out = Vec::new();
        for _ in 0..300 {
            s.step(&inputs, &mut road, 10.0).unwrap();
            out.extend(s.state().iter().map(|v| v.to_bits()));
            // a Jacobian kept over the reset shows in the work: its first step is rejected
            // once more before the retaken Jacobian gives the same bits
            out.extend([s.substeps() as u64, s.rejected_substeps() as u64]);
        }
        out
    };
    let first = trace(&mut s);
    s.reset();
    assert_eq!(first, trace(&mut s), "{}", method.name());
}

#[test]
fn implicit_and_exponential_settings_out_of_range_are_refused_by_name() {
    for (settings, field) in [
        (
            StepSettings {
                exp_tolerance: f64::NAN,
                ..StepSettings::default()
            },
            "step.exp_tolerance",
        ),
        (
            StepSettings {
                w_tolerance: 0.0,
                ..StepSettings::default()
            },
            "step.w_tolerance",
        ),
        (
            StepSettings {
                jacobian_refresh: 0,
                ..StepSettings::default()
            },
            "step.jacobian_refresh",
        ),
    ] {
        let err = settings.validate().unwrap_err().to_string();
        assert!(err.contains(field), "{err}");
    }
}
