//! The full car's invariants (docs/physics.md, "The full car"): equilibrium, energy, fluid
//! content, left–right symmetry, the rear wheels' delay, step convergence, warp against roll
//! stiffness with the HIS and with anti-roll bars, static loads in a turn and under braking
//! against the hand statics, the diagonal obstacle, and the modes.
use hisrl_envs::physics::full_car::{
    full_car_impedance_response, FullCarConfig, FullCarModel, FullCarScenario, FullCarSimulator,
    FullInputs, FullSignals,
};
use hisrl_envs::presets;
use hisrl_envs::roads::{EventRoad, EventShape, Road, RoadEvent, Track};

const G: f64 = 9.81;
const DT: f64 = 0.01;

fn preset(name: &str) -> FullCarConfig {
    presets::full_car(name).unwrap()
}

fn sim(cfg: &FullCarConfig, dt: f64) -> FullCarSimulator {
    FullCarSimulator::new(FullCarModel::new(cfg).unwrap(), dt).unwrap()
}

/// Steps `steps` control steps; every step's signals.
fn run(
    s: &mut FullCarSimulator,
    u: &FullInputs,
    road: &mut dyn Road,
    speed: f64,
    steps: usize,
) -> Vec<FullSignals> {
    (0..steps)
        .map(|_| s.step(u, road, speed).unwrap().clone())
        .collect()
}

fn bump(track: Track, start: f64, height: f64, length: f64) -> EventRoad {
    EventRoad {
        events: vec![RoadEvent {
            start,
            shape: EventShape::HalfSine { height, length },
            track,
        }],
    }
}

#[test]
fn zero_input_from_equilibrium_stays_at_equilibrium() {
    for name in presets::full_car_names() {
        let mut s = sim(&preset(name), DT);
        let x0 = s.state().to_vec();
        run(
            &mut s,
            &FullInputs::default(),
            &mut EventRoad::default(),
            15.0,
            100,
        );
        for (i, (a, b)) in s.state().iter().zip(&x0).enumerate() {
            // rounding only, as the half car: nodes of one circuit reach p₀ to within an ulp,
            // and an ulp of pressure difference moves nothing by a picometre
            assert!(
                (a - b).abs() <= 1e-12_f64.max(1e-15 * b.abs()),
                "{name}: state {i} drifted from {b} to {a}"
            );
        }
    }
}

/// The preset with every dissipative element removed.
fn lossless(name: &str) -> FullCarConfig {
    let mut cfg = preset(name);
    cfg.front.strut.damper = 0.0;
    cfg.rear.strut.damper = 0.0;
    cfg.vehicle.tyre.damping = 0.0;
    if let Some(h) = &mut cfg.hydraulics {
        h.fluid.kinematic_viscosity = 0.0;
        for p in &mut h.pipes {
            p.valve = None;
            p.turbulent = false;
        }
        for c in &mut h.cylinders {
            c.viscous_friction = 0.0;
            c.coulomb_friction = 0.0;
        }
    }
    cfg
}

/// Worst |E(t) − E(0)| [J] and E(0) over 0.3 s from a displaced, moving start, at `dt`.
fn energy_drift(cfg: &FullCarConfig, dt: f64) -> (f64, f64) {
    let mut s = sim(cfg, dt);
    let m = s.model().clone();
    let mut x = s.state().to_vec();
    let nq = m.layout().n_q;
    x[0] = 0.02; // heave [m]
    x[1] = 0.01; // roll [rad]
    x[2] = -0.01; // pitch [rad]
    x[nq + 3] = 0.3; // front-left wheel [m/s]
    s.set_state(&x).unwrap();
    let e0 = m.total_energy(s.state(), [0.0; 4]);
    let mut worst: f64 = 0.0;
    for _ in 0..(0.3 / dt) as usize {
        s.step(&FullInputs::default(), &mut EventRoad::default(), 0.0)
            .unwrap();
        worst = worst.max((m.total_energy(s.state(), [0.0; 4]) - e0).abs());
    }
    (worst, e0)
}

#[test]
fn energy_is_conserved_with_every_loss_removed_and_the_drift_shrinks_with_the_step() {
    for name in presets::full_car_names() {
        let cfg = lossless(name);
        // short control steps, as the half car's energy test: the exponential integrator's
        // error control (HIS) and RK4's sub-steps (the others) then sit well inside their
        // accurate range on the lossless network's fastest pipe modes (~500 Hz)
        let (coarse, _) = energy_drift(&cfg, 2e-5);
        let (fine, e0) = energy_drift(&cfg, 5e-6);
        // what remains is the integrator's error: it shrinks with the step (a modelling error
        // would not), and at the fine step is below 1e-5 of the energy
        assert!(fine < 1e-5 * e0, "{name}: drift {fine} J of {e0} J");
        assert!(
            fine < 0.2 * coarse || fine < 1e-10 * e0,
            "{name}: drift {fine} J does not shrink with the step (coarse {coarse} J)"
        );
    }
    // and the real car dissipates
    let mut s = sim(&preset("full-car-his"), DT);
    let m = s.model().clone();
    let mut x = s.state().to_vec();
    x[0] = 0.03;
    s.set_state(&x).unwrap();
    let e0 = m.total_energy(s.state(), [0.0; 4]);
    run(
        &mut s,
        &FullInputs::default(),
        &mut EventRoad::default(),
        0.0,
        200,
    );
    assert!(m.total_energy(s.state(), [0.0; 4]) < 0.5 * e0);
}

#[test]
fn fluid_content_per_circuit_is_conserved_over_a_harsh_bump() {
    let mut s = sim(&preset("full-car-his"), DT);
    let c0 = s.model().circuit_contents(s.state());
    assert_eq!(c0.len(), 2);
    let mut road = bump(Track::Left, 3.0, 0.15, 0.5);
    for _ in 0..150 {
        s.step(&FullInputs::default(), &mut road, 25.0).unwrap();
        let c = s.model().circuit_contents(s.state());
        for (a, b) in c.iter().zip(&c0) {
            // the contents only move between nodes: rounding of ~1e-16 per flow per step
            assert!(((a - b) / b).abs() < 1e-12, "{a} vs {b}");
        }
    }
}

#[test]
fn a_bump_under_both_tracks_rolls_nothing_and_a_mirrored_bump_mirrors_the_car() {
    for name in presets::full_car_names() {
        let cfg = preset(name);
        let mut s = sim(&cfg, DT);
        for sig in run(
            &mut s,
            &FullInputs::default(),
            &mut bump(Track::Both, 2.0, 0.08, 1.0),
            15.0,
            100,
        ) {
            assert!(
                sig.acc_roll.abs() < 1e-9,
                "{name}: roll acc {}",
                sig.acc_roll
            );
            assert!((sig.travel[0] - sig.travel[1]).abs() < 1e-12);
            assert!((sig.travel[2] - sig.travel[3]).abs() < 1e-12);
        }
        let mut l = sim(&cfg, DT);
        let mut r = sim(&cfg, DT);
        let left = run(
            &mut l,
            &FullInputs::default(),
            &mut bump(Track::Left, 2.0, 0.08, 1.0),
            15.0,
            100,
        );
        let right = run(
            &mut r,
            &FullInputs::default(),
            &mut bump(Track::Right, 2.0, 0.08, 1.0),
            15.0,
            100,
        );
        for (a, b) in left.iter().zip(&right) {
            // the mirror image to rounding: roll changes sign, left and right swap
            let tol = 1e-9 * (1.0 + a.acc_roll.abs());
            assert!((a.acc_roll + b.acc_roll).abs() < tol, "{name}");
            assert!((a.acc_heave - b.acc_heave).abs() < 1e-9 * (1.0 + a.acc_heave.abs()));
            assert!((a.acc_pitch - b.acc_pitch).abs() < 1e-9 * (1.0 + a.acc_pitch.abs()));
            for (i, j) in [(0, 1), (2, 3)] {
                assert!((a.travel[i] - b.travel[j]).abs() < 1e-9);
                assert!((a.tyre_load[i] - b.tyre_load[j]).abs() < 1e-6);
            }
        }
    }
}

#[test]
fn the_rear_wheel_meets_the_bump_a_wheelbase_later() {
    let cfg = preset("full-car-passive");
    let speed = 10.0;
    let mut s = sim(&cfg, 0.001);
    let sig = run(
        &mut s,
        &FullInputs::default(),
        &mut bump(Track::Left, 1.0, 0.02, 0.3),
        speed,
        800,
    );
    // the first step at which each wheel's road rises
    let first = |i: usize| sig.iter().position(|s| s.road[i] > 1e-6).unwrap();
    let delay = (first(2) - first(0)) as f64 * 0.001;
    let expected = cfg.vehicle.wheelbase() / speed;
    assert!(
        (delay - expected).abs() <= 0.001,
        "{delay} s vs L/v = {expected} s"
    );
    assert!(
        sig.iter().all(|s| s.road[1] == 0.0 && s.road[3] == 0.0),
        "right track flat"
    );
}

#[test]
fn bump_peaks_are_within_one_percent_of_a_fine_fixed_step_rk4_reference() {
    for name in presets::full_car_names() {
        let cfg = preset(name);
        let model = FullCarModel::new(&cfg).unwrap();
        let peaks = |mut s: FullCarSimulator| {
            let sig = run(
                &mut s,
                &FullInputs::default(),
                &mut bump(Track::Left, 2.0, 0.1, 1.0),
                15.0,
                150,
            );
            let peak = |f: &dyn Fn(&FullSignals) -> f64| {
                sig.iter().map(f).fold(0.0, |a: f64, b| a.max(b.abs()))
            };
            [
                peak(&|s| s.acc_heave),
                peak(&|s| s.acc_roll),
                peak(&|s| s.acc_pitch),
                peak(&|s| s.travel[0]),
                peak(&|s| s.travel[2]),
            ]
        };
        // the default stepping (exponential with a network, RK4 ≤ 1 ms without) against RK4
        // at 10 µs sub-steps, over the same control instants
        let default = peaks(FullCarSimulator::new(model.clone(), DT).unwrap());
        let reference = peaks(FullCarSimulator::reference(model, DT, 1e-5).unwrap());
        for (c, f) in default.iter().zip(&reference) {
            assert!(
                ((c - f) / f).abs() < 0.01,
                "{name}: {default:?} vs {reference:?}"
            );
        }
    }
}

/// Pattern stiffness of `name` [N/m per wheel]: (bounce, pitch, roll, warp).
fn stiffness(name: &str) -> [f64; 4] {
    let m = FullCarModel::new(&preset(name)).unwrap();
    let p = m.pattern_stiffness();
    std::array::from_fn(|i| p[i].total)
}

#[test]
fn the_his_stiffens_roll_but_not_warp_and_the_equal_bars_stiffen_both() {
    let [_, _, roll_p, warp_p] = stiffness("full-car-passive");
    let [_, pitch_h, roll_h, warp_h] = stiffness("full-car-his");
    let [_, pitch_a, roll_a, warp_a] = stiffness("full-car-arb");
    // pure warp moves no net fluid into either circuit: the springs alone (±5 %)
    assert!(
        (warp_h / warp_p - 1.0).abs() < 0.05,
        "warp {warp_h} vs springs {warp_p}"
    );
    assert!(roll_h >= 2.0 * roll_p, "roll {roll_h} vs passive {roll_p}");
    // the bars were sized to the HIS's roll (calc in full-car-arb.toml) and stiffen warp too
    assert!((roll_a / roll_h - 1.0).abs() < 0.05, "{roll_a} vs {roll_h}");
    assert!(
        warp_a >= 2.0 * warp_h,
        "bars' warp {warp_a} vs HIS {warp_h}"
    );
    assert!(
        (pitch_h / pitch_a - 1.0).abs() < 0.05,
        "pitch rides on the springs: {pitch_h}"
    );
}

/// Holds `u` (ramped in over 1 s) on a flat road for 8 s: the settled car and its signals.
fn settle(cfg: &FullCarConfig, u: &FullInputs) -> (FullCarSimulator, FullSignals) {
    let mut s = sim(cfg, DT);
    let mut flat = EventRoad::default();
    for k in 0..800 {
        let ramp = (k as f64 * DT).min(1.0);
        let held = FullInputs {
            lateral_acc: ramp * u.lateral_acc,
            longitudinal_acc: ramp * u.longitudinal_acc,
            ..u.clone()
        };
        s.step(&held, &mut flat, 0.0).unwrap();
    }
    let sig = s.signals().clone();
    (s, sig)
}

/// Hand statics of a steady turn on a car whose axles roll independently (springs and bars):
/// per axle the suspension `K_s = k_s t²/2 + k_arb` and tyre `K_t = k_t t²/2` roll stiffness,
/// the wheel roll `θ_w = (K_s θ + F_d t)/(K_t + K_s)` with the direct transfer `F_d`, and the
/// body `Σ K_s (θ − θ_w) = m_s a_y h_s + m_s g h_s θ`; returns the tyre loads.
fn hand_turn(cfg: &FullCarConfig, a_y: f64) -> [f64; 4] {
    let v = &cfg.vehicle;
    let l = v.wheelbase();
    let h_s = v.cog_height - v.roll_axis_height;
    let axles = [
        (
            &cfg.front,
            v.track_front,
            v.body_mass * v.cog_to_rear_axle / l,
            v.wheel_mass_front,
        ),
        (
            &cfg.rear,
            v.track_rear,
            v.body_mass * v.cog_to_front_axle / l,
            v.wheel_mass_rear,
        ),
    ];
    let kt = v.tyre.stiffness;
    // θ_w = p θ + q per axle; body: Σ K_s ((1 − p) θ − q) = m_lat + k_g θ
    let (mut lhs, mut rhs) = (-v.body_mass * G * h_s, v.body_mass * a_y * h_s);
    let mut pq = Vec::new();
    for (axle, t, m_axle, m_u) in axles {
        let ks = axle.strut.spring * t * t / 2.0 + axle.anti_roll_bar;
        let kt_roll = kt * t * t / 2.0;
        let f_d = a_y * (m_axle * v.roll_axis_height + 2.0 * m_u * v.wheel_radius) / t;
        let (p, q) = (ks / (kt_roll + ks), f_d * t / (kt_roll + ks));
        lhs += ks * (1.0 - p);
        rhs += ks * q;
        pq.push((p, q, kt_roll, t));
    }
    let theta = rhs / lhs;
    let f0 = v.static_tyre_loads();
    let mut out = [0.0; 4];
    for (a, &(p, q, kt_roll, t)) in pq.iter().enumerate() {
        let dw = kt_roll * (p * theta + q) / t; // the left tyre gains it, the right loses it
        out[2 * a] = f0[2 * a] + dw;
        out[2 * a + 1] = f0[2 * a + 1] - dw;
    }
    out
}

#[test]
fn tyre_loads_in_a_steady_turn_and_under_braking_match_the_hand_statics() {
    // the shipped cars, and the passive car with raised roll and pitch axes (anti-dive
    // geometry): the direct transfer through the links then carries part of the load
    let mut raised = preset("full-car-passive");
    raised.name = "raised-axes".into();
    raised.vehicle.roll_axis_height = 0.25;
    raised.vehicle.pitch_axis_height = 0.15;
    let cars: Vec<FullCarConfig> = presets::full_car_names()
        .into_iter()
        .map(preset)
        .chain([raised])
        .collect();
    for cfg in cars {
        let name = cfg.name.as_str();
        let v = &cfg.vehicle;
        let f0 = v.static_tyre_loads();
        let m_u: f64 = 2.0 * (v.wheel_mass_front + v.wheel_mass_rear);
        // braking at 0.5 g: statically determinate front to rear, for any suspension; the
        // pitched body moves its centre of gravity h_p φ forward
        let a_x = -0.5 * G;
        let u = FullInputs {
            longitudinal_acc: a_x,
            ..FullInputs::default()
        };
        let (car, got) = settle(&cfg, &u);
        let phi = car.state()[2];
        let h_p = v.cog_height - v.pitch_axis_height;
        let front = 0.5
            * (-a_x * (v.body_mass * v.cog_height + m_u * v.wheel_radius)
                - v.body_mass * G * h_p * phi)
            / v.wheelbase();
        let hand = [f0[0] + front, f0[1] + front, f0[2] - front, f0[3] - front];
        for i in 0..4 {
            // a held input is static: what is left after 7 s is the ramp's transient (< 1e-4);
            // 1e-3 of the static load resolves the pitched body's own shift (~0.7 %)
            assert!(
                ((got.tyre_load[i] - hand[i]) / f0[i]).abs() < 1e-3,
                "{name} braking {i}: {:?} vs {hand:?}",
                got.tyre_load
            );
        }
        // a 0.4 g right-hand turn: the overturning moment for any suspension, per axle for
        // the cars whose axles roll independently
        let a_y = 0.4 * G;
        let u = FullInputs {
            lateral_acc: a_y,
            ..FullInputs::default()
        };
        let (car, got) = settle(&cfg, &u);
        let theta = car.state()[1];
        let moment: f64 = (0..4)
            .map(|i| (got.tyre_load[i] - f0[i]) * -v.corner_positions()[i].1)
            .sum();
        let h_s = v.cog_height - v.roll_axis_height;
        let hand_moment = a_y * (v.body_mass * v.cog_height + m_u * v.wheel_radius)
            + v.body_mass * G * h_s * theta;
        assert!(
            ((moment - hand_moment) / hand_moment).abs() < 0.01,
            "{name}: {moment} vs {hand_moment}"
        );
        if cfg.hydraulics.is_none() {
            let hand = hand_turn(&cfg, a_y);
            for i in 0..4 {
                assert!(
                    ((got.tyre_load[i] - hand[i]) / f0[i]).abs() < 0.01,
                    "{name} turn {i}: {:?} vs {hand:?}",
                    got.tyre_load
                );
            }
        }
    }
}

#[test]
fn the_diagonal_obstacle_lifts_a_wheel_of_the_bar_car_but_none_of_the_his() {
    let min_load = |name: &str| {
        let cfg = preset(name);
        let mut s = sim(&cfg, DT);
        let sig: Vec<FullSignals> = FullCarScenario::Articulation
            .run(&mut s)
            .unwrap()
            .rows
            .into_iter()
            .map(|(_, s)| s)
            .collect();
        let f0 = cfg.vehicle.static_tyre_loads();
        (0..4)
            .map(|i| {
                sig.iter()
                    .map(|s| s.tyre_load[i] / f0[i])
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (his, arb) = (min_load("full-car-his"), min_load("full-car-arb"));
    assert_eq!(
        arb, 0.0,
        "the bar car keeps every wheel down (min load {arb})"
    );
    assert!(
        his > 0.2,
        "the HIS lifts a wheel (min load {his} of static)"
    );
}

#[test]
fn modes_show_the_his_roll_as_stiff_as_the_bars() {
    let freq = |name: &str, label: &str| {
        let m = FullCarModel::new(&preset(name)).unwrap();
        m.modes()
            .unwrap()
            .into_iter()
            .find(|md| md.label == label)
            .unwrap_or_else(|| panic!("{name} has no {label}"))
            .freq_hz
    };
    let (p, h, a) = (
        freq("full-car-passive", "body roll"),
        freq("full-car-his", "body roll"),
        freq("full-car-arb", "body roll"),
    );
    assert!(h > 1.3 * p, "HIS roll {h} Hz vs passive {p} Hz");
    assert!((h / a - 1.0).abs() < 0.05, "HIS roll {h} Hz vs bars {a} Hz");
    for name in presets::full_car_names() {
        for label in ["body bounce", "body pitch"] {
            freq(name, label);
        }
    }
}

#[test]
fn slow_road_waves_lift_and_tilt_the_body_as_the_statics_say() {
    // at 0.05 Hz the car responds statically: heave follows an in-phase road one to one; an
    // anti-phase road tilts it by 2/t rad per metre, and the tilted body's weight leans it
    // further by K/(K − m_s g h_s), K = Σ k_i y_i² with each corner's suspension roll
    // stiffness in series with its tyre; the rear's delay L/v pitches it by
    // 2 sin(ωL/2v)/L, leaned likewise by the pitch stiffness
    let m = FullCarModel::new(&preset("full-car-his")).unwrap();
    let lin = m.linear_model().unwrap();
    let cfg = m.config();
    let v = &cfg.vehicle;
    let (l, speed) = (v.wheelbase(), 15.0);
    let heave = lin.frequency_response(&[0.05], [1.0, 1.0], l, speed)[0].unwrap();
    let roll = lin.frequency_response(&[0.05], [-1.0, 1.0], l, speed)[0].unwrap();
    let kt = v.tyre.stiffness;
    let series = |k: f64| k * kt / (k + kt);
    let hydraulic_roll = m.pattern_stiffness()[2].hydraulic;
    let (mut k_roll, mut k_pitch) = (0.0, 0.0);
    for (i, (x, y)) in v.corner_positions().into_iter().enumerate() {
        let k = cfg.axle(i).strut.spring;
        k_roll += series(k + hydraulic_roll) * y * y;
        k_pitch += series(k) * x * x;
    }
    let lean = |k: f64, h: f64| k / (k - v.body_mass * v.gravity * h);
    let w = 2.0 * std::f64::consts::PI * 0.05;
    let expected_roll = 2.0 / v.track_front * lean(k_roll, v.cog_height - v.roll_axis_height);
    let expected_pitch =
        2.0 * (0.5 * w * l / speed).sin() / l * lean(k_pitch, v.cog_height - v.pitch_axis_height);
    // 1 %: the body's 1.5–2.4 Hz modes add (0.05/1.5)² ≈ 0.1 % at 0.05 Hz
    assert!((heave[0].norm() - 1.0).abs() < 0.01, "{}", heave[0]);
    assert!(
        (roll[1].norm() / expected_roll - 1.0).abs() < 0.01,
        "{} vs {expected_roll}",
        roll[1]
    );
    assert!(
        roll[0].norm() < 1e-6,
        "anti-phase lifts nothing: {}",
        roll[0]
    );
    assert!(
        (heave[2].norm() / expected_pitch - 1.0).abs() < 0.01,
        "{} vs {expected_pitch}",
        heave[2]
    );
}

#[test]
fn the_linear_model_agrees_with_the_impedance_method_within_two_percent_below_20_hz() {
    let freqs: Vec<f64> = (0..60)
        .map(|i| 0.3 * 1.07_f64.powi(i))
        .filter(|&f| f < 20.0)
        .collect();
    for name in presets::full_car_names() {
        let cfg = preset(name);
        let m = FullCarModel::new(&cfg).unwrap();
        let lin = m.linear_model().unwrap();
        let l = cfg.vehicle.wheelbase();
        for excitation in [[1.0, 1.0], [-1.0, 1.0], [1.0, 0.0]] {
            let ss = lin.frequency_response(&freqs, excitation, l, 15.0);
            let imp = full_car_impedance_response(&cfg, &freqs, excitation, 15.0).unwrap();
            for (k, (a, b)) in ss.iter().zip(&imp).enumerate() {
                let (a, b) = (a.unwrap(), b.unwrap());
                for dof in 0..3 {
                    // 2 % of the larger of the two responses, as the half car's check; the
                    // floor keeps a response that is zero by symmetry (roll on an in-phase
                    // road) from dividing rounding by rounding
                    let scale = a[dof].norm().max(b[dof].norm()).max(1e-3);
                    assert!(
                        (a[dof] - b[dof]).norm() < 0.02 * scale,
                        "{name} {excitation:?} {} Hz dof {dof}: {} vs {}",
                        freqs[k],
                        a[dof],
                        b[dof]
                    );
                }
            }
        }
    }
}

#[test]
fn a_miswired_chamber_fails_the_impedance_check() {
    // the guard of the check above: front-left's chambers swapped between the circuits in the
    // impedance assembly only
    let cfg = preset("full-car-his");
    let lin = FullCarModel::new(&cfg).unwrap().linear_model().unwrap();
    let mut wrong = cfg.clone();
    let c = &mut wrong.hydraulics.as_mut().unwrap().cylinders[0];
    std::mem::swap(&mut c.lower, &mut c.upper);
    let freqs = [0.5, 1.0, 2.0, 5.0];
    let l = cfg.vehicle.wheelbase();
    let ss = lin.frequency_response(&freqs, [-1.0, 1.0], l, 15.0);
    let imp = full_car_impedance_response(&wrong, &freqs, [-1.0, 1.0], 15.0).unwrap();
    let worst = ss
        .iter()
        .zip(&imp)
        .map(|(a, b)| {
            let (a, b) = (a.unwrap()[1], b.unwrap()[1]);
            (a - b).norm() / a.norm().max(b.norm())
        })
        .fold(0.0, f64::max);
    assert!(worst > 0.1, "a miswired chamber went unnoticed ({worst})");
}

#[test]
fn every_scenario_runs_on_every_full_car_with_finite_signals_loads_and_pressures() {
    for name in presets::full_car_names() {
        let cfg = preset(name);
        let floor = cfg
            .hydraulics
            .as_ref()
            .map_or(0.0, |h| h.fluid.air_release_pressure);
        for scenario in FullCarScenario::ALL {
            let mut s = sim(&cfg, 0.005);
            let run = scenario.run(&mut s).unwrap().rows;
            if scenario == FullCarScenario::BumpLeft {
                // the 8 cm bump at 10 m/s throws the left wheels off the road: the load floor
                // below is met, not merely never approached
                assert!(run.iter().any(|(_, s)| s.tyre_load[0] == 0.0), "{name}");
            }
            for (t, sig) in run {
                let what = format!("{name} {} at {t} s", scenario.name());
                assert!(
                    [
                        sig.acc_heave,
                        sig.acc_roll,
                        sig.acc_pitch,
                        sig.roll,
                        sig.pitch
                    ]
                    .iter()
                    .all(|v| v.is_finite()),
                    "{what}"
                );
                // a tyre pushes, never pulls; no node below the air-release pressure
                assert!(sig.tyre_load.iter().all(|&f| f >= 0.0), "{what}");
                assert!(sig.pressure.iter().all(|&p| p >= floor), "{what}");
            }
        }
    }
}
