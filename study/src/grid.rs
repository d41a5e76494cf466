//! The robustness grid: every controller, designed or trained on the nominal env, run unchanged
//! over speed × ISO 8608 class and over one-at-a-time off-nominal plants around the nominal
//! operating point (payload, fluid temperature, actuator lag, sensor noise). Each cell runs the
//! same held-out test roads (same road seeds: paired across cells) and reports each
//! controller's paired change against the uncontrolled suspension of that cell, with the one
//! bootstrap of [`crate::stats`]. The sourced values are in `docs/evaluation.md#robustness-grid`.
use std::collections::BTreeMap;

use hisrl_envs::controller::Controller;
use hisrl_envs::env::{
    env_config, is_vg15_at_40c, vg15_at, EnvConfig, HalfCarEnv, ObservationMode, ObservationNoise,
    PlantConfig, RoadKind, PAYLOAD_MASS, PAYLOAD_ROLL_INERTIA,
};
use hisrl_envs::policy::PolicyFile;
use hisrl_envs::presets;
use hisrl_envs::roads::Iso8608Class;
use hisrl_envs::ConfigError;
use rayon::prelude::*;
use serde::Serialize;

use crate::compare::DEFAULT_ENV;
use crate::controllers::{self, ControllerName, NAMES, PASSIVE_CAR, UNCONTROLLED};
use crate::held_out::{run_roads, HeldOutRoads, RoadRuns, RoadsReport};
use crate::stats::Stat;
use crate::StudyError;

/// Speeds of the grid [m/s].
pub const GRID_SPEEDS: [f64; 5] = [5.0, 10.0, 15.0, 20.0, 30.0];

/// ISO 8608 classes of the grid.
pub const GRID_CLASSES: [Iso8608Class; 4] = [
    Iso8608Class::A,
    Iso8608Class::B,
    Iso8608Class::C,
    Iso8608Class::D,
];

/// The nominal operating point the one-at-a-time perturbations are taken around (that of
/// every registered random-road env): class C at 15 m/s.
pub const NOMINAL: (Iso8608Class, f64) = (Iso8608Class::C, 15.0);

/// Test roads per cell by default: the full grid of `HisClassic-Active-v0` with
/// `checkpoints/ppo-default` and every baseline then fits the 15 min budget on a 2-core
/// machine (docs/evaluation.md#robustness-grid).
pub const DEFAULT_GRID_EPISODES: usize = 100;

/// First-order actuator lags [s]: `τ = 1/(2π f_c)` at 20 Hz (a fully active actuator, about
/// twice wheel hop) and at 8 Hz (slow-active, a little above the 5 Hz of Mercedes' ABC); both
/// bandwidths are judgements bracketed by ABC's 5 Hz.
pub const LAGS: [(f64, &str); 2] = [
    (1.0 / (2.0 * std::f64::consts::PI * 20.0), "lag 8 ms"),
    (1.0 / (2.0 * std::f64::consts::PI * 8.0), "lag 20 ms"),
];

/// One off-nominal change of the plant, the actuators or the sensors.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Perturbation {
    /// Added sprung mass [kg] and roll inertia [kg·m²] (on the env's suspension and on the
    /// passive car alike).
    Payload {
        /// [kg]
        added_mass: f64,
        /// [kg·m²]
        added_roll_inertia: f64,
    },
    /// The ISO VG 15 mineral oil at another temperature (applied only to a suspension that
    /// runs that oil at 40 °C; the passive car has no fluid).
    Fluid {
        /// [°C]
        temperature_c: f64,
        /// [m²/s]
        kinematic_viscosity: f64,
        /// [Pa]
        bulk_modulus: f64,
        /// [kg/m³]
        density: f64,
    },
    /// A first-order actuator lag (`action.lag`) [s].
    ActuatorLag {
        /// [s]
        tau: f64,
    },
    /// Accelerometer noise on the body accelerations (`observation.noise`).
    SensorNoise(ObservationNoise),
}

/// A perturbation with its name in reports and where its values come from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedPerturbation {
    /// Its name (a row of the one-at-a-time map).
    pub name: String,
    /// What changes.
    pub perturbation: Perturbation,
    /// Where the values come from.
    pub source: String,
}

/// The one-at-a-time perturbations of the grid, in map order.
pub fn default_perturbations() -> Vec<NamedPerturbation> {
    let fluid_source =
        "hisrl_envs::env::vg15_at — viscosity: ASTM D341 (Walther) line through ISO \
        VG 15 at 40 °C (15 mm²/s, ISO 3448) and 3.8 mm²/s at 100 °C (judgement, 3.5–4.1 for HM to \
        HV oils), giving 3.1e-4 m²/s at −20 °C and 5.5e-6 m²/s at +80 °C; bulk modulus: falls with \
        temperature (Danfoss 520L0463), 0.55 %/K a judgement; density: 7e-4 /K expansion \
        (judgement)";
    let mut p = vec![NamedPerturbation {
        name: "payload +2 passengers".into(),
        perturbation: Perturbation::Payload {
            added_mass: PAYLOAD_MASS,
            added_roll_inertia: PAYLOAD_ROLL_INERTIA,
        },
        source: "ISO 2416:1992: 68 kg per occupant + 7 kg luggage; half of 150 kg on this \
                 plane and occupants at 0.37 m from the centreline (judgements)"
            .into(),
    }];
    for t in [-20.0, 80.0] {
        let (nu, density, k) = vg15_at(t);
        p.push(NamedPerturbation {
            name: format!("fluid {t:+} °C"),
            perturbation: Perturbation::Fluid {
                temperature_c: t,
                kinematic_viscosity: nu,
                bulk_modulus: k,
                density,
            },
            source: fluid_source.into(),
        });
    }
    for (tau, name) in LAGS {
        p.push(NamedPerturbation {
            name: name.into(),
            perturbation: Perturbation::ActuatorLag { tau },
            source: "τ = 1/(2π f_c), f_c = 20 Hz and 8 Hz: judgements bracketed by the 5 Hz \
                     of Mercedes' ABC (Mercedes-Benz)"
                .into(),
        });
    }
    p.push(NamedPerturbation {
        name: "sensor noise".into(),
        perturbation: Perturbation::SensorNoise(ObservationNoise::default()),
        source: "Analog Devices ADXL313 data sheet Rev. C, Table 1 (X/Y): 150 µg/√Hz, ±50 mg \
                 zero-g offset taken as the offset's standard deviation"
            .into(),
    });
    p
}

/// Picks perturbations of [`default_perturbations`] by name (comma separated; `payload`,
/// `fluid-cold`, `fluid-hot`, `lag-8ms`, `lag-20ms`, `noise`; `all`; `none`).
pub fn perturbations_named(list: &str) -> Result<Vec<NamedPerturbation>, ConfigError> {
    const KEYS: [&str; 6] = [
        "payload",
        "fluid-cold",
        "fluid-hot",
        "lag-8ms",
        "lag-20ms",
        "noise",
    ];
    let all = default_perturbations();
    let mut out = Vec::new();
    for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        match name {
            "all" => return Ok(all),
            "none" => {}
            _ => match KEYS.iter().position(|k| *k == name) {
                Some(i) if !out.contains(&all[i]) => out.push(all[i].clone()),
                Some(_) => {}
                None => {
                    return Err(ConfigError::UnknownName {
                        field: "--perturbations".into(),
                        value: name.into(),
                        accepted: format!("{}, all or none", KEYS.join(", ")),
                    })
                }
            },
        }
    }
    Ok(out)
}

impl Perturbation {
    /// Applies it to an env config and its car; returns the fields it changed
    /// (`field: old → new`), empty when it changes nothing here. On the full car the payload is
    /// both axles' planes' (twice the half car's mass and roll inertia, at the centre of
    /// gravity: the pitch inertia and the front/rear split of the load unchanged, a judgement
    /// for occupants seated near it), and there is no sensor noise to replace.
    pub fn apply(&self, cfg: &mut EnvConfig, plant: &mut PlantConfig) -> Vec<String> {
        let mut changed = Vec::new();
        let mut set = |field: &str, slot: &mut f64, value: f64| {
            if *slot != value {
                changed.push(format!("{field}: {} → {}", short(*slot), short(value)));
                *slot = value;
            }
        };
        let full_car = matches!(plant, PlantConfig::Full(_));
        match self {
            Self::Payload {
                added_mass,
                added_roll_inertia,
            } => {
                let (mass, inertia) = match plant {
                    PlantConfig::Half(s) => (&mut s.vehicle.body_mass, &mut s.vehicle.roll_inertia),
                    PlantConfig::Full(f) => (&mut f.vehicle.body_mass, &mut f.vehicle.roll_inertia),
                };
                let planes = if full_car { 2.0 } else { 1.0 };
                let (m, i) = (
                    *mass + planes * added_mass,
                    *inertia + planes * added_roll_inertia,
                );
                set("vehicle.body_mass", mass, m);
                set("vehicle.roll_inertia", inertia, i);
            }
            Self::Fluid {
                kinematic_viscosity,
                bulk_modulus,
                density,
                ..
            } => {
                let hydraulics = match plant {
                    PlantConfig::Half(s) => s.hydraulics.as_mut(),
                    PlantConfig::Full(f) => f.hydraulics.as_mut(),
                };
                if let Some(f) = hydraulics.map(|h| &mut h.fluid) {
                    if is_vg15_at_40c(f) {
                        set(
                            "hydraulics.fluid.kinematic_viscosity",
                            &mut f.kinematic_viscosity,
                            *kinematic_viscosity,
                        );
                        set(
                            "hydraulics.fluid.bulk_modulus",
                            &mut f.bulk_modulus,
                            *bulk_modulus,
                        );
                        set("hydraulics.fluid.density", &mut f.density, *density);
                    }
                }
            }
            Self::ActuatorLag { tau } => {
                if cfg.action.lag != Some(*tau) {
                    let old = cfg.action.lag.map_or("none".into(), short);
                    changed.push(format!("action.lag: {old} → {} s", short(*tau)));
                    cfg.action.lag = Some(*tau);
                }
            }
            Self::SensorNoise(n) => {
                if cfg.observation.mode == ObservationMode::Sensors && !full_car {
                    changed.push(format!(
                        "observation.noise: accel_density {}, accel_bias {}",
                        n.accel_density, n.accel_bias
                    ));
                    // the accelerometers replaced, the env's other sensors kept
                    let mut noise = cfg.observation.noise.clone().unwrap_or_default();
                    noise.accel_density = n.accel_density;
                    noise.accel_bias = n.accel_bias;
                    cfg.observation.noise = Some(noise);
                }
            }
        }
        changed
    }

    /// Why it changes nothing on `plant` / `cfg`, for the notes.
    fn why_not(&self, plant: &PlantConfig, cfg: &EnvConfig) -> String {
        let hydraulics = match plant {
            PlantConfig::Half(s) => s.hydraulics.is_some(),
            PlantConfig::Full(f) => f.hydraulics.is_some(),
        };
        match self {
            Self::Fluid { .. } if !hydraulics => {
                format!("the {} suspension has no HIS fluid", plant.name())
            }
            Self::Fluid { .. } => format!(
                "the temperature values are for the ISO VG 15 mineral oil of his-classic; the \
                 {} fluid is another (its temperature data are not sourced)",
                plant.name()
            ),
            Self::SensorNoise(_) if matches!(plant, PlantConfig::Full(_)) => {
                format!(
                    "{} runs the full car, which has no sensor-noise model yet",
                    cfg.id
                )
            }
            Self::SensorNoise(_) => format!(
                "{} observes {:?}, which has no accelerometer entries",
                cfg.id, cfg.observation.mode
            ),
            _ => "it is already so".into(),
        }
    }
}

/// `v` to four significant digits, for the `changed` lines (the JSON keeps every digit in
/// `perturbations`).
fn short(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        let digits = (3 - v.abs().log10().floor().max(-3.0) as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// The baselines of the grid by default: every controller name but a policy file
/// ([`NAMES`] without `policy:FILE`), so a controller added there joins the grid.
pub fn default_controllers() -> Result<Vec<ControllerName>, ConfigError> {
    let names: Vec<&str> = NAMES
        .split(',')
        .map(str::trim)
        .filter(|n| !n.starts_with("policy:"))
        .collect();
    ControllerName::parse_list(&names.join(","))
}

/// What to run.
#[derive(Clone, Debug)]
pub struct GridSpec {
    /// Env id; `None`: the env pinned in the first policy, else [`DEFAULT_ENV`]. With a policy,
    /// it must name the policy's own env (every controller runs on the policy's pinned env).
    pub env: Option<String>,
    /// The controllers (`uncontrolled` is put first when missing).
    pub controllers: Vec<ControllerName>,
    /// The held-out roads of every cell.
    pub roads: HeldOutRoads,
    /// Speed axis [m/s].
    pub speeds: Vec<f64>,
    /// Class axis.
    pub classes: Vec<Iso8608Class>,
    /// The one-at-a-time perturbations around [`NOMINAL`].
    pub perturbations: Vec<NamedPerturbation>,
    /// Worker threads (`None`: one per core); results do not depend on it.
    pub threads: Option<usize>,
}

/// One cell: an operating point, perhaps with a perturbation.
#[derive(Clone, Debug, Serialize)]
pub struct GridCell {
    /// Road class.
    pub class: Iso8608Class,
    /// Speed [m/s].
    pub speed: f64,
    /// The perturbation's name, `None` on the speed × class grid.
    pub perturbation: Option<String>,
    /// The fields it changed on the env's suspension and config (`field: old → new`).
    pub changed: Vec<String>,
    /// The fields it changed on the passive car, where it ran.
    pub changed_passive_car: Vec<String>,
    /// Road seeds, in order (the same in every cell).
    pub seeds: Vec<u64>,
    /// Per controller: metric → mean and 95 % bootstrap CI.
    pub controllers: BTreeMap<String, BTreeMap<String, Stat>>,
    /// Per controller but the reference: metric → change against this cell's uncontrolled
    /// suspension on the same roads, with its paired 95 % CI.
    pub change_vs_uncontrolled: BTreeMap<String, BTreeMap<String, Stat>>,
    /// Per controller: why episodes ended early, counted.
    pub early_terminations: BTreeMap<String, BTreeMap<String, usize>>,
}

/// The result of [`grid`]; serialises as `grid.json`.
#[derive(Clone, Debug, Serialize)]
pub struct GridReport {
    /// Env id the controllers were designed on.
    pub env: String,
    /// The env's overrides (a policy's pinned env).
    pub env_overrides: Vec<String>,
    /// Road episodes per controller and cell.
    pub episodes: usize,
    /// Which roads.
    pub roads: RoadsReport,
    /// Road seeds of every cell, in order.
    pub seeds: Vec<u64>,
    /// The controller changes are taken against (`uncontrolled`, per cell).
    pub reference: String,
    /// Controller labels in report order, the reference first.
    pub order: Vec<String>,
    /// Speed axis [m/s].
    pub speeds: Vec<f64>,
    /// Class axis.
    pub classes: Vec<Iso8608Class>,
    /// The operating point of the one-at-a-time cells.
    pub nominal: NominalReport,
    /// The one-at-a-time perturbations, with their values and sources.
    pub perturbations: Vec<NamedPerturbation>,
    /// The speed × class cells (class by class, speeds in order), then the nominal cell when
    /// the axes do not hold it, then one cell per perturbation.
    pub cells: Vec<GridCell>,
    /// What the reader should know.
    pub notes: Vec<String>,
}

/// The nominal operating point.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct NominalReport {
    /// Road class.
    pub class: Iso8608Class,
    /// Speed [m/s].
    pub speed: f64,
}

impl GridReport {
    /// The cell of `class` at `speed` without a perturbation.
    pub fn cell(&self, class: Iso8608Class, speed: f64) -> Option<&GridCell> {
        self.cells
            .iter()
            .find(|c| c.perturbation.is_none() && c.class == class && c.speed == speed)
    }

    /// The cell of the perturbation `name`.
    pub fn perturbed(&self, name: &str) -> Option<&GridCell> {
        self.cells
            .iter()
            .find(|c| c.perturbation.as_deref() == Some(name))
    }
}

/// One cell to run: its operating point and perturbation.
struct CellPlan {
    class: Iso8608Class,
    speed: f64,
    perturbation: Option<NamedPerturbation>,
}

/// The env a study designs on, with the first policy's file, and its overrides.
fn nominal_env(
    spec: &GridSpec,
    notes: &mut Vec<String>,
) -> Result<(HalfCarEnv, Option<PolicyFile>, Vec<String>), StudyError> {
    let mut policies = spec.controllers.iter().filter_map(|c| match c {
        ControllerName::Policy(p) => Some(p),
        _ => None,
    });
    let Some(first) = policies.next() else {
        let id = spec.env.as_deref().unwrap_or(DEFAULT_ENV);
        return Ok((HalfCarEnv::new(env_config(id, &[])?)?, None, Vec::new()));
    };
    let path = controllers::policy_path(first)?;
    let file = controllers::load_policy_file(first)?;
    let pinned_id = file.env.as_ref().map_or(&file.env_id, |e| &e.config.id);
    if let Some(id) = spec.env.as_deref().filter(|id| id != pinned_id) {
        return Err(StudyError::GridEnv {
            policy: path,
            trained: pinned_id.clone(),
            difference: format!("--env asks for {id}"),
        });
    }
    let env = controllers::policy_env(&file, &path, None, &[], false, notes)?;
    let overrides = file
        .env
        .as_ref()
        .map(|e| e.overrides.clone())
        .unwrap_or_default();
    if !overrides.is_empty() {
        notes.push(format!(
            "every controller runs on the env pinned in {}: {} with {:?}",
            first.display(),
            env.config().id,
            overrides
        ));
    }
    let here = env.pinned(&[]);
    for p in policies {
        let other = controllers::load_policy_file(p)?;
        if let Some(difference) = other.env.as_ref().and_then(|e| e.first_difference(&here)) {
            return Err(StudyError::GridEnv {
                policy: p.clone(),
                trained: other.env_id.clone(),
                difference: format!("its env differs from the first policy's at {difference}"),
            });
        }
    }
    Ok((env, Some(file), overrides))
}

/// The env of one cell for `passive_car` or the study's suspension.
fn cell_env(
    nominal: &HalfCarEnv,
    plan: &CellPlan,
    passive_car: bool,
) -> Result<(HalfCarEnv, Vec<String>), StudyError> {
    let mut cfg = nominal.config().clone();
    cfg.road.kind = RoadKind::Road;
    cfg.road.classes = vec![plan.class];
    cfg.road.speed = [plan.speed, plan.speed];
    let mut plant = if passive_car {
        cfg.suspension = PASSIVE_CAR_PRESET.into();
        cfg.action.mode = hisrl_envs::env::ActionMode::Active;
        PlantConfig::Half(presets::suspension(PASSIVE_CAR_PRESET)?)
    } else {
        nominal.plant_config().clone()
    };
    let changed = plan
        .perturbation
        .as_ref()
        .map(|p| p.perturbation.apply(&mut cfg, &mut plant))
        .unwrap_or_default();
    Ok((HalfCarEnv::with_plant(cfg, plant)?, changed))
}

/// The suspension preset of `passive-car`.
const PASSIVE_CAR_PRESET: &str = "passive";

/// Runs the grid `spec`; `progress(done, total)` is called after each controller's cell (from
/// the worker threads).
pub fn grid(
    spec: &GridSpec,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<GridReport, StudyError> {
    check_axes(spec)?;
    let mut notes: Vec<String> = spec.roads.warning().into_iter().collect();
    let (nominal, like, env_overrides) = nominal_env(spec, &mut notes)?;
    let full_car = nominal.simulator().is_none();
    let payload = |p: &NamedPerturbation| matches!(p.perturbation, Perturbation::Payload { .. });
    if full_car && spec.perturbations.iter().any(payload) {
        notes.push(format!(
            "payload on the full car {}: both axles' planes, {} kg and twice the half car's roll \
             inertia at the centre of gravity (the pitch inertia and the front/rear split \
             unchanged: a judgement); its source's \"half on this plane\" is the half car's",
            nominal.config().id,
            2.0 * PAYLOAD_MASS
        ));
    }
    let cfg = nominal.config().clone();
    if cfg.road.kind != RoadKind::Road {
        notes.push(format!(
            "{}'s own road is {}: the grid runs ISO 8608 random roads at its speeds and classes",
            cfg.id,
            serde_json::to_value(cfg.road.kind)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default()
        ));
    }

    // the controllers, each built (designed) once on the nominal env: those that cannot run
    // are skipped, the others run unchanged on every cell
    let mut names = vec![ControllerName::Uncontrolled];
    let mut labels = vec![UNCONTROLLED.to_string()];
    let mut ctls = vec![controllers::build(
        &ControllerName::Uncontrolled,
        &nominal,
        like.as_ref(),
    )?];
    for c in &spec.controllers {
        if names.contains(c) {
            continue;
        }
        if *c == ControllerName::PassiveCar && cfg.suspension == PASSIVE_CAR_PRESET {
            notes.push(format!(
                "skipping {PASSIVE_CAR}: {} is the passive car already",
                cfg.id
            ));
            continue;
        }
        if *c == ControllerName::PassiveCar && full_car {
            notes.push(format!(
                "skipping {PASSIVE_CAR}: the half car of Table 1; {} runs the full car",
                cfg.id
            ));
            continue;
        }
        match controllers::build(c, &nominal, like.as_ref()) {
            Ok(ctl) => {
                let label = if ctl.is_oracle() {
                    format!("{} (oracle)", c.label())
                } else {
                    c.label()
                };
                if labels.contains(&label) {
                    return Err(StudyError::DuplicateLabel { label });
                }
                names.push(c.clone());
                labels.push(label);
                ctls.push(ctl);
            }
            Err(StudyError::Controller { name, reason }) => {
                notes.push(format!("skipping {name}: {reason}"));
            }
            Err(StudyError::HalfCarOnly(e)) => {
                notes.push(format!("skipping {}: {e}", c.label()));
            }
            Err(e) => return Err(e),
        }
    }

    let plans = cell_plans(spec);
    let specs = spec.roads.specs(&{
        let mut c = cfg.clone();
        c.road.classes = vec![NOMINAL.0];
        c.road.speed = [NOMINAL.1; 2];
        c
    });
    let seeds: Vec<u64> = specs.iter().map(|s| s.road_seed).collect();
    let total = plans.len() * names.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    // one task per controller, run unchanged on every cell (its state is reset at each
    // episode)
    type CellRun = Result<(RoadRuns, Vec<String>), StudyError>;
    let run = |(c, mut ctl): (usize, Box<dyn Controller>)| -> Result<Vec<CellRun>, StudyError> {
        let car = names[c] == ControllerName::PassiveCar;
        Ok(plans
            .iter()
            .map(|plan| {
                let (mut env, changed) = cell_env(&nominal, plan, car)?;
                let cell_specs = spec.roads.specs(env.config());
                let runs = run_roads(&mut env, ctl.as_mut(), &cell_specs, false)?;
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n, total);
                Ok((runs, changed))
            })
            .collect())
    };
    let per_controller: Vec<Result<Vec<CellRun>, StudyError>> = match spec.threads {
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|source| StudyError::Threads { threads: t, source })?
            .install(|| ctls.into_par_iter().enumerate().map(run).collect()),
        None => ctls.into_par_iter().enumerate().map(run).collect(),
    };
    // back to cell-major order: for each cell, every controller
    let mut columns = per_controller
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .map(Vec::into_iter)
        .collect::<Vec<_>>();
    let mut results_in_order = Vec::with_capacity(total);
    for _ in 0..plans.len() {
        for column in &mut columns {
            results_in_order.extend(column.next());
        }
    }
    let results = results_in_order;
    let mut results = results.into_iter();

    let seed = spec.roads.bootstrap_seed();
    let mut cells = Vec::new();
    for plan in &plans {
        let mut runs = Vec::new();
        let mut changed = Vec::new();
        let mut changed_car = Vec::new();
        for name in &names {
            let (r, ch) = results
                .next()
                .unwrap_or_else(|| unreachable!("one result per task"))?;
            if *name == ControllerName::PassiveCar {
                changed_car = ch;
            } else {
                changed = ch;
            }
            runs.push(r);
        }
        let mut cell = GridCell {
            class: plan.class,
            speed: plan.speed,
            perturbation: plan.perturbation.as_ref().map(|p| p.name.clone()),
            changed,
            changed_passive_car: changed_car,
            seeds: spec
                .roads
                .specs(&{
                    let mut c = cfg.clone();
                    c.road.classes = vec![plan.class];
                    c.road.speed = [plan.speed; 2];
                    c
                })
                .iter()
                .map(|s| s.road_seed)
                .collect(),
            controllers: BTreeMap::new(),
            change_vs_uncontrolled: BTreeMap::new(),
            early_terminations: BTreeMap::new(),
        };
        for (i, (label, r)) in labels.iter().zip(&runs).enumerate() {
            cell.controllers.insert(label.clone(), r.stats(seed));
            cell.early_terminations
                .insert(label.clone(), r.terminations());
            if i > 0 {
                cell.change_vs_uncontrolled
                    .insert(label.clone(), r.change_against(&runs[0], seed));
            }
        }
        if let Some(p) = &plan.perturbation {
            if cell.changed.is_empty() {
                notes.push(format!(
                    "{} changes nothing on {}: {} (the cell equals nominal)",
                    p.name,
                    cfg.id,
                    p.perturbation.why_not(nominal.plant_config(), &cfg)
                ));
            }
            if names.contains(&ControllerName::PassiveCar) && cell.changed_passive_car.is_empty() {
                notes.push(format!(
                    "{} changes nothing on {PASSIVE_CAR}: {}",
                    p.name,
                    match p.perturbation {
                        Perturbation::Fluid { .. } => "it has no HIS fluid".into(),
                        _ => "it applies no force and reads no sensor".to_string(),
                    }
                ));
            }
        }
        cells.push(cell);
    }
    Ok(GridReport {
        env: cfg.id.clone(),
        env_overrides,
        episodes: spec.roads.episodes(),
        roads: spec.roads.report(),
        seeds,
        reference: labels[0].clone(),
        order: labels,
        speeds: spec.speeds.clone(),
        classes: spec.classes.clone(),
        nominal: NominalReport {
            class: NOMINAL.0,
            speed: NOMINAL.1,
        },
        perturbations: spec.perturbations.clone(),
        cells,
        notes,
    })
}

/// The axes are not empty and hold no value twice, the speeds lie in (0, 60] m/s, and a
/// thread count is at least 1.
fn check_axes(spec: &GridSpec) -> Result<(), ConfigError> {
    if spec.speeds.is_empty() || spec.classes.is_empty() {
        return Err(ConfigError::OutOfRange {
            field: if spec.speeds.is_empty() {
                "--speeds"
            } else {
                "--classes"
            }
            .into(),
            value: 0.0,
            accepted: "[1, ∞) values",
        });
    }
    for (i, v) in spec.speeds.iter().enumerate() {
        if spec.speeds[..i].contains(v) {
            return Err(ConfigError::Duplicate {
                field: "--speeds".into(),
                value: v.to_string(),
            });
        }
    }
    for (i, c) in spec.classes.iter().enumerate() {
        if spec.classes[..i].contains(c) {
            return Err(ConfigError::Duplicate {
                field: "--classes".into(),
                value: format!("{c:?}"),
            });
        }
    }
    for &v in &spec.speeds {
        hisrl_envs::limits::positive_at_most(
            "--speeds",
            v,
            hisrl_envs::limits::MAX_SPEED,
            "(0, 60] m/s",
        )?;
    }
    if let Some(&t) = spec.threads.as_ref().filter(|&&t| t == 0) {
        return Err(ConfigError::OutOfRange {
            field: "--threads".into(),
            value: t as f64,
            accepted: "[1, ∞)",
        });
    }
    Ok(())
}

/// The cells of `spec` in report order.
fn cell_plans(spec: &GridSpec) -> Vec<CellPlan> {
    let mut plans: Vec<CellPlan> = spec
        .classes
        .iter()
        .flat_map(|&class| {
            spec.speeds.iter().map(move |&speed| CellPlan {
                class,
                speed,
                perturbation: None,
            })
        })
        .collect();
    let has_nominal = spec.classes.contains(&NOMINAL.0) && spec.speeds.contains(&NOMINAL.1);
    if !has_nominal && !spec.perturbations.is_empty() {
        plans.push(CellPlan {
            class: NOMINAL.0,
            speed: NOMINAL.1,
            perturbation: None,
        });
    }
    for p in &spec.perturbations {
        plans.push(CellPlan {
            class: NOMINAL.0,
            speed: NOMINAL.1,
            perturbation: Some(p.clone()),
        });
    }
    plans
}

impl GridSpec {
    /// The full grid of `env` (or a policy's own env) for `controllers`, on `episodes` test
    /// roads per cell.
    pub fn full(
        env: Option<String>,
        controllers: Vec<ControllerName>,
        episodes: usize,
    ) -> Result<Self, StudyError> {
        Ok(Self {
            env,
            controllers,
            roads: HeldOutRoads::named(
                episodes,
                crate::held_out::TEST_SEEDS.start,
                ["--episodes", "--seed"],
            )?,
            speeds: GRID_SPEEDS.to_vec(),
            classes: GRID_CLASSES.to_vec(),
            perturbations: default_perturbations(),
            threads: None,
        })
    }
}
