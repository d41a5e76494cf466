//! The observation layout against the writer and against the hand-written layout it replaced:
//! for every registered env and its option variants, each written entry equals its quantity
//! read independently from the plant over its scale, the names are byte for byte those of the
//! old hand-written list (pinned policy files store them), and the mirror is the one the old
//! name matching gave.
use hisrl_envs::env::{
    env_config, env_ids, ActionMode, Env, EnvConfig, ObservationMode, Quantity, SignedPermutation,
    SuspensionEnv,
};

/// The option variants of an env: its base, then lateral, actuator, preview and full state
/// (those the env accepts).
fn variants(id: &str) -> Vec<Vec<String>> {
    let sets: [&[&str]; 6] = [
        &[],
        &[
            "observation.lateral=true",
            "road.kind=\"cornering\"",
            "road.bump_time=0.0",
        ],
        &[
            "observation.actuator=true",
            "action.latency_steps=1",
            "action.lag=0.01",
        ],
        &["observation.preview=[1.0, 2.5]"],
        &["observation.mode=\"full_state\""],
        &[
            "observation.mode=\"full_state\"",
            "observation.lateral=true",
            "observation.actuator=true",
            "observation.preview=[0.5, 3.0]",
        ],
    ];
    sets.iter()
        .map(|s| s.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .filter(|s| env_config(id, s).is_ok_and(|c| SuspensionEnv::new(c).is_ok()))
        .collect()
}

/// Every (id, overrides, config) to check; the base of every id builds.
fn cases() -> Vec<(String, Vec<String>, EnvConfig)> {
    let mut out = Vec::new();
    for id in env_ids() {
        let v = variants(id);
        assert!(v.first().is_some_and(|s| s.is_empty()), "{id} builds");
        for set in v {
            let cfg = env_config(id, &set).unwrap();
            out.push((id.to_string(), set, cfg));
        }
    }
    out
}

#[test]
fn the_names_are_those_of_the_old_hand_written_list() {
    let cases = cases();
    assert!(cases.len() > 2 * env_ids().len(), "{} cases", cases.len());
    for (id, set, cfg) in cases {
        let env = SuspensionEnv::new(cfg.clone()).unwrap();
        assert_eq!(
            env.observation_names(),
            legacy_names(&cfg, env.corners()),
            "{id} {set:?}"
        );
        assert_eq!(
            env.observation_layout().len(),
            env.observation_space().dim()
        );
    }
}

#[test]
fn the_mirror_is_the_one_the_old_name_matching_gave() {
    let mut checked = 0;
    for (id, set, cfg) in cases() {
        let env = SuspensionEnv::new(cfg).unwrap();
        let Ok(m) = env.mirror() else {
            assert_eq!(
                env.config().action.mode,
                ActionMode::SemiActive,
                "{id} {set:?}"
            );
            continue;
        };
        let names: Vec<String> = env.observation_names().to_vec();
        assert_eq!(
            m.observation,
            legacy_mirror(&names).unwrap(),
            "{id} {set:?}"
        );
        checked += 1;
    }
    assert!(checked > 10, "{checked} mirrors");
}

/// Quantities the half car's sensor noise or band limits change (`observation.noise`).
fn sensed(q: Quantity) -> bool {
    matches!(
        q,
        Quantity::HeaveAcc
            | Quantity::RollAcc
            | Quantity::RollRate
            | Quantity::Travel
            | Quantity::TravelRate
            | Quantity::TravelDifference
            | Quantity::LowerChamberDp
            | Quantity::UpperChamberDp
    )
}

/// The quantity of the entry, read from the env's plant and road without the writer.
fn quantity(env: &mut SuspensionEnv, q: Quantity, corner: Option<usize>, command: &[f64]) -> f64 {
    let c = corner.unwrap_or(0);
    match q {
        // under the wheel the felt road, ahead the profile
        Quantity::RoadHeight { ahead: 0.0 } => return env.road_now().0[c],
        Quantity::RoadHeight { ahead } => return env.road_ahead(ahead).height[c],
        Quantity::RoadRate => return env.road_now().1[c],
        _ => {}
    }
    let dt = env.config().episode.control_dt;
    let manoeuvre = env.manoeuvre();
    let a_y = |t: f64| manoeuvre.map_or(0.0, |m| m.lateral_acc(t));
    let plant = env.plant();
    let x = plant.state();
    let nq = plant.n_q();
    let t = plant.time();
    let sample = plant.sample();
    let nodes = plant.strut_chamber_nodes();
    let dp = |k: usize| {
        nodes.as_ref().map_or(0.0, |n| {
            (plant.pressure()[n[k]] - plant.initial_pressure(n[k])) * 1e-6
        })
    };
    match q {
        Quantity::HeaveAcc => sample.acc_heave,
        Quantity::RollAcc => sample.acc_roll,
        Quantity::PitchAcc => sample.acc_pitch.unwrap(),
        Quantity::HeaveRate => x[nq],
        Quantity::RollRate => sample.roll_rate,
        Quantity::PitchRate => x[nq + 2],
        Quantity::Heave => sample.heave,
        Quantity::Roll => sample.roll,
        Quantity::Pitch => sample.pitch,
        Quantity::WheelHeave => sample.wheel[c],
        // the half car's (full state): wheels after body heave and roll
        Quantity::WheelRate => x[nq + 2 + c],
        Quantity::Travel => sample.travel[c],
        Quantity::TravelRate => plant.travel_rate()[c],
        Quantity::LowerChamberDp => dp(2 * c),
        Quantity::UpperChamberDp => dp(2 * c + 1),
        Quantity::RoadHeight { .. } | Quantity::RoadRate => unreachable!("read above"),
        Quantity::LateralAcc => a_y(t),
        Quantity::LateralAccRate => (a_y(t) - a_y(t - dt)) / dt,
        Quantity::TravelDifference => {
            let s = sample.travel;
            let side = |k: usize| s.iter().skip(k).step_by(2).sum::<f64>() / (s.len() / 2) as f64;
            side(0) - side(1)
        }
        Quantity::ActingForce => plant.acting_force()[c],
        Quantity::Command => command[c],
    }
}

#[test]
fn every_written_entry_is_its_quantity_over_its_scale() {
    let mut checked = 0usize;
    for (id, set, cfg) in cases() {
        let mut env = SuspensionEnv::new(cfg.clone()).unwrap();
        let noise =
            cfg.observation.noise.is_some() && cfg.observation.mode == ObservationMode::Sensors;
        let fmax = cfg.action.max_force;
        let n = env.action_space().dim();
        let (mut obs, _) = env.reset(Some(7));
        let mut command = vec![0.0; n];
        for k in 0..40 {
            if k > 0 {
                let a: Vec<f32> = (0..n)
                    .map(|i| (((k * 7 + i * 5) % 13) as f32 / 6.0 - 1.0) * 0.8)
                    .collect();
                let s = env.step(&a).unwrap();
                obs = s.obs;
                command = a.iter().map(|a| f64::from(*a) * fmax).collect();
                if s.terminated || s.truncated {
                    break;
                }
            }
            let entries = env.observation_layout().entries().to_vec();
            for (i, e) in entries.iter().enumerate() {
                if noise && sensed(e.quantity) {
                    continue;
                }
                let want = ((quantity(&mut env, e.quantity, e.corner, &command) / e.scale) as f32)
                    .clamp(-10.0, 10.0);
                let name = &env.observation_names()[i];
                assert!(
                    (obs[i] - want).abs() <= 1e-5 * (1.0 + want.abs()),
                    "{id} {set:?} step {k}: entry {i} ({name}) is {}, its quantity over its scale {want}",
                    obs[i]
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 10_000, "{checked} entries checked");
}

// The hand-written names and the name-matching mirror the layout replaced, frozen.

/// The full car's corners as named in its observation entries, in corner order.
const FULL_CAR_CORNERS: [&str; 4] = ["front left", "front right", "rear left", "rear right"];

/// Observation entry names (with their scaling) for a configuration on a car of `corners`
/// struts (2: half car, 4: full car).
fn legacy_names(cfg: &EnvConfig, corners: usize) -> Vec<String> {
    let sides: &[&str] = if corners == 4 {
        &FULL_CAR_CORNERS
    } else {
        &["left", "right"]
    };
    let mut names: Vec<String> = match cfg.observation.mode {
        ObservationMode::Sensors if corners == 4 => {
            let mut names: Vec<String> = [
                "body: heave acc /10 [m/s2]",
                "body: roll acc /10 [rad/s2]",
                "body: pitch acc /10 [rad/s2]",
                "body: heave rate [m/s]",
                "body: roll rate [rad/s]",
                "body: pitch rate [rad/s]",
                "body: roll /0.1 [rad]",
                "body: pitch /0.1 [rad]",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect();
            for c in sides {
                for what in [
                    "travel /0.1 [m]",
                    "travel rate [m/s]",
                    "lower chamber dp [MPa]",
                    "upper chamber dp [MPa]",
                ] {
                    names.push(format!("{c}: {what}"));
                }
            }
            names
        }
        ObservationMode::Sensors => [
            "body: heave acc /10 [m/s2]",
            "body: roll acc /10 [rad/s2]",
            "body: heave rate [m/s]",
            "body: roll rate [rad/s]",
            "left: travel /0.1 [m]",
            "left: travel rate [m/s]",
            "left: lower chamber dp [MPa]",
            "left: upper chamber dp [MPa]",
            "right: travel /0.1 [m]",
            "right: travel rate [m/s]",
            "right: lower chamber dp [MPa]",
            "right: upper chamber dp [MPa]",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        ObservationMode::FullState => [
            "pos: body heave /0.1 [m]",
            "pos: roll /0.1 [rad]",
            "pos: left wheel /0.1 [m]",
            "pos: right wheel /0.1 [m]",
            "vel: body heave [m/s]",
            "vel: roll [rad/s]",
            "vel: left wheel [m/s]",
            "vel: right wheel [m/s]",
            "road: left height /0.1 [m]",
            "road: right height /0.1 [m]",
            "road: left rate [m/s]",
            "road: right rate [m/s]",
            "pressure: left lower dp [MPa]",
            "pressure: left upper dp [MPa]",
            "pressure: right lower dp [MPa]",
            "pressure: right upper dp [MPa]",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    };
    if cfg.observation.lateral {
        for n in [
            "lateral: a_y /10 [m/s2]",
            "lateral: a_y rate /10 [m/s3]",
            "lateral: roll /0.1 [rad]",
            "lateral: travel difference /0.2 [m]",
        ] {
            names.push(n.to_string());
        }
    }
    if cfg.observation.actuator {
        for what in ["force", "command"] {
            for c in sides {
                names.push(format!("actuator: {c} {what} /Fmax [-]"));
            }
        }
    }
    for d in &cfg.observation.preview {
        names.push(format!("preview {d} m: left height /0.1 [m]"));
        names.push(format!("preview {d} m: right height /0.1 [m]"));
    }
    names
}

/// Words of an observation name that make it roll-signed (negated in the mirror).
const ROLL_SIGNED: [&str; 3] = ["roll", "a_y", "difference"];

/// The mirror of the observation entries `names`: `left` ↔ `right` by name, roll-signed ones
/// negated in place; `None` names the entry without a partner.
fn legacy_mirror(names: &[String]) -> Result<SignedPermutation, String> {
    let mut source = Vec::with_capacity(names.len());
    let mut sign = Vec::with_capacity(names.len());
    for name in names {
        let partner = if name.contains("left") {
            name.replace("left", "right")
        } else if name.contains("right") {
            name.replace("right", "left")
        } else {
            name.clone()
        };
        let s = names
            .iter()
            .position(|n| *n == partner)
            .ok_or_else(|| format!("observation {name:?} has no mirror entry {partner:?}"))?;
        let negated = ROLL_SIGNED.iter().any(|w| name.contains(w));
        if negated && s != source.len() {
            return Err(format!(
                "observation {name:?} is both sided and roll-signed"
            ));
        }
        source.push(s);
        sign.push(if negated { -1.0 } else { 1.0 });
    }
    Ok(SignedPermutation { source, sign })
}
