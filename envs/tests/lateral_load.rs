//! Lateral load (`docs/physics.md`, cornering and fishhook): the steady roll of the passive car
//! matches the statics written out by hand, the retuned HIS rolls at most 0.67× the passive
//! car in a 0.4 g turn, and a fishhook converges like the bumps while fluid content and the
//! pressure floor hold.
use hisrl_envs::manoeuvre::{Manoeuvre, ManoeuvreKind, G};
use hisrl_envs::metrics::Metrics;
use hisrl_envs::physics::{HalfCarModel, Integrator, PhysicsMode, Simulator, StepSettings};
use hisrl_envs::presets;
use hisrl_envs::roads::EventRoad;
use hisrl_envs::scenario::{record, Trajectory};

fn run(name: &str, m: &Manoeuvre, seconds: f64, settings: StepSettings) -> Trajectory {
    let model = HalfCarModel::new(&presets::suspension(name).unwrap()).unwrap();
    let mut s = Simulator::new(model, PhysicsMode::Nonlinear, settings).unwrap();
    record(&mut s, &mut EventRoad::default(), Some(m), 15.0, seconds).unwrap()
}

fn cornering(name: &str) -> Metrics {
    let m = Manoeuvre::new(ManoeuvreKind::Cornering, 0.4, 0.5);
    run(name, &m, 6.0, StepSettings::default()).metrics
}

#[test]
fn passive_steady_roll_matches_the_hand_statics() {
    let cfg = presets::suspension("passive").unwrap();
    let v = &cfg.vehicle;
    let (l, ks, kt) = (v.half_track_left, cfg.strut.spring, v.tyre.stiffness);
    let a_y = 0.4 * G;
    // body: K_s (θ_b − θ_w) = m_s a_y h_s + m_s g h_s θ_b, with K_s = 2 l² k_s;
    // wheels: θ_w = (F_s + F_d) / (k_t l), the spring force F_s = K_s (θ_b − θ_w) / (2 l) and
    // the direct transfer F_d = a_y (m_s h_rc + 2 m_u r_w) / (2 l) per wheel; solved by hand:
    let k_roll = 2.0 * l * l * ks;
    let f_d =
        a_y * (v.body_mass * v.roll_axis_height + 2.0 * v.wheel_mass * v.wheel_radius) / (2.0 * l);
    let m_lat = v.body_mass * a_y * v.cog_above_roll_axis;
    let k_g = v.body_mass * v.gravity * v.cog_above_roll_axis;
    // θ_w = (K_s (θ_b − θ_w)/(2l) + F_d)/(k_t l) → θ_w (k_t l + K_s/(2l)) = K_s θ_b/(2l) + F_d
    let (p, q) = (
        k_roll / (2.0 * l) / (kt * l + k_roll / (2.0 * l)),
        f_d / (kt * l + k_roll / (2.0 * l)),
    );
    // K_s (θ_b − p θ_b − q) = m_lat + k_g θ_b
    let theta = (m_lat + k_roll * q) / (k_roll * (1.0 - p) - k_g);
    let got = cornering("passive").steady_roll;
    // a held turn is static: the only error is what the 1 s ramp and the ζ = 0.5 roll mode
    // leave after 5 s (e^{-ζ ω t} ~ 1e-13)
    assert!((got / theta - 1.0).abs() < 1e-3, "{got} vs hand {theta}");
}

#[test]
fn the_retuned_his_rolls_at_most_two_thirds_of_the_passive_car() {
    let passive = cornering("passive").steady_roll;
    let his = cornering("his-classic");
    // the HIS exists to stiffen roll: ≤ 0.67× the springs-only car (issue target)
    assert!(
        his.steady_roll <= 0.67 * passive,
        "{} vs {passive}",
        his.steady_roll
    );
    assert_eq!(his.cavitation_frac, 0.0);
    assert!(his.peak_ltr > 0.1 && his.peak_ltr < 1.0);
}

#[test]
fn a_right_hand_turn_lowers_the_left_side_and_loads_the_left_tyre_in_every_layout() {
    let m = Manoeuvre::new(ManoeuvreKind::Cornering, 0.4, 0.5);
    for name in presets::suspension_names() {
        let traj = run(name, &m, 3.0, StepSettings::default());
        let last = traj.rows.last().unwrap();
        assert!(last.heave[1] > 0.0, "{name}: roll {}", last.heave[1]);
        assert!(
            last.signals.tyre_load[0] > last.signals.tyre_load[1],
            "{name}"
        );
        // a turn moves no net load: the tyres still carry the car's weight
        let total: f64 = last.signals.tyre_load.iter().sum();
        let weight = {
            let v = presets::suspension(name).unwrap().vehicle;
            (v.body_mass + 2.0 * v.wheel_mass) * v.gravity
        };
        assert!(
            (total / weight - 1.0).abs() < 1e-3,
            "{name}: {total} vs {weight}"
        );
    }
}

#[test]
fn fishhook_peaks_are_within_one_percent_of_a_fine_fixed_step_rk4_reference() {
    let m = Manoeuvre::new(ManoeuvreKind::Fishhook, 0.6, 0.5);
    let fine = StepSettings {
        max_substep: 1e-5,
        tolerance: 1e3,
        method: Integrator::Rk4,
        ..StepSettings::default()
    };
    for name in ["passive", "his-classic", "his-paper-precharged"] {
        let coarse = run(name, &m, 5.0, StepSettings::default());
        // the invariants hold under lateral load too: fluid content per circuit to rounding
        // (1e-12 relative: sums of ~1e-4 m³ over thousands of steps), no pressure below the floor
        let (start, end) = &coarse.circuit_contents;
        for (a, b) in start.iter().zip(end) {
            assert!(
                (a - b).abs() <= 1e-12 * a.abs(),
                "{name}: content {a} -> {b}"
            );
        }
        if let Some(h) = presets::suspension(name).unwrap().hydraulics {
            let p = coarse.metrics.min_pressure.unwrap();
            let floor = h.fluid.air_release_pressure;
            assert!(
                p >= floor,
                "{name}: {p} Pa below the air-release floor {floor}"
            );
        }
        let a = coarse.metrics;
        let b = run(name, &m, 5.0, fine.clone()).metrics;
        for (key, x, y) in [
            ("peak_roll", a.peak_roll, b.peak_roll),
            ("peak_roll_rate", a.peak_roll_rate, b.peak_roll_rate),
            ("peak_ltr", a.peak_ltr, b.peak_ltr),
            ("max_travel", a.max_travel, b.max_travel),
        ] {
            assert!((x - y).abs() < 0.01 * y.abs(), "{name} {key}: {x} vs {y}");
        }
    }
}
