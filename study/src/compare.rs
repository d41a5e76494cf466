//! `compare`: every controller on the same held-out roads and the fixed scenarios; mean and
//! 95 % bootstrap CI per metric, each controller's change against the uncontrolled suspension
//! and against the passive car with *paired* bootstrap CIs (same roads), early terminations.
//! `eval` is the same study with one policy, the uncontrolled suspension and no scenarios.
use std::collections::BTreeMap;
use std::path::PathBuf;

use hisrl_envs::controller::Controller;
use hisrl_envs::env::{env_config, ActionMode, EnvConfig, HalfCarEnv, RoadKind};
use hisrl_envs::evaluate::{run_episode, EpisodeRecord};
use hisrl_envs::policy::PolicyFile;
use hisrl_envs::presets;
use serde::Serialize;

use crate::controllers::{self, ControllerName, PASSIVE_CAR};
use crate::held_out::{metric_map, run_roads, HeldOutRoads, RoadRuns, RoadsReport};
use crate::scenarios::SCENARIOS;
use crate::stats::Stat;
use crate::StudyError;

/// The env compared on when neither the spec nor a policy names one.
pub const DEFAULT_ENV: &str = "HisPaper-Active-v0";

/// The baselines of `hisrl compare` by default.
pub const DEFAULT_BASELINES: &str = "uncontrolled,passive-car,skyhook,groundhook,lqr,h2,lqg";

/// The baselines of the comparison `hisrl train` ends with.
pub const FINAL_BASELINES: &str = "uncontrolled,passive-car,skyhook,lqr,h2,lqg,untrained";

/// Metrics shown in report tables and bar charts, in this order.
pub const KEY_METRICS: [&str; 12] = [
    "rms_acc_w",
    "rms_roll_acc_w",
    "vdv_w",
    "rms_travel_l",
    "rms_travel_r",
    "rms_tyre_dyn",
    "contact_loss_frac",
    "cavitation_frac",
    "energy_j",
    "rms_force_hf",
    "smoothness",
    "rms_roll",
];

/// What to compare.
#[derive(Clone, Debug)]
pub struct CompareSpec {
    /// Env id; `None`: the env pinned in the first policy, else [`DEFAULT_ENV`].
    pub env: Option<String>,
    /// Env overrides `key=value`.
    pub set: Vec<String>,
    /// Run on `env`/`set` even where they differ from a policy's training env.
    pub allow_env_mismatch: bool,
    /// The controllers, in report order (`uncontrolled` is put first when missing). With a
    /// policy among them, `untrained` is the first policy's own network at its initialisation.
    pub controllers: Vec<ControllerName>,
    /// The held-out roads.
    pub roads: HeldOutRoads,
    /// Whether to run the fixed scenarios too.
    pub scenarios: bool,
    /// Whether to keep the first road's and the bump-right trajectories (for plots).
    pub record: bool,
    /// Whether the caller runs the Pareto study beside it ([`crate::pareto::pareto`]).
    pub pareto: bool,
    /// Run on the env's ideal plant: its actuator model (`action.lag`, `rate_limit`,
    /// `latency_steps`), sensor noise and randomisation removed ([`ideal_plant`]).
    pub ideal: bool,
}

impl CompareSpec {
    /// The comparison `hisrl train` ends with: `policy` (a file or checkpoint directory)
    /// against [`FINAL_BASELINES`] on its own env, on `episodes` test roads.
    pub fn for_policy(policy: PathBuf, episodes: usize) -> Result<Self, StudyError> {
        let mut controllers = ControllerName::parse_list(FINAL_BASELINES)?;
        controllers.push(ControllerName::Policy(policy));
        Ok(Self {
            env: None,
            set: Vec::new(),
            allow_env_mismatch: false,
            controllers,
            roads: HeldOutRoads::test(episodes)?,
            scenarios: true,
            record: true,
            pareto: false,
            ideal: false,
        })
    }

    fn policies(&self) -> impl Iterator<Item = &PathBuf> {
        self.controllers.iter().filter_map(|c| match c {
            ControllerName::Policy(p) => Some(p),
            _ => None,
        })
    }
}

/// A controller's figures on one fixed scenario: metric → value.
pub type ScenarioTable = BTreeMap<String, BTreeMap<String, BTreeMap<String, f64>>>;

/// The result of [`compare`]; serialises as `compare.json`.
#[derive(Clone, Debug, Serialize)]
pub struct CompareReport {
    /// Env id compared on.
    pub env: String,
    /// Road episodes per controller.
    pub episodes: usize,
    /// Which roads.
    pub roads: RoadsReport,
    /// Road seeds, in order.
    pub seeds: Vec<u64>,
    /// Speeds of the roads [m/s].
    pub speeds: Vec<f64>,
    /// The controller changes are taken against (`uncontrolled`).
    pub reference: String,
    /// Controller labels in report order.
    pub order: Vec<String>,
    /// Per controller: metric → mean and 95 % bootstrap CI.
    pub controllers: BTreeMap<String, BTreeMap<String, Stat>>,
    /// Per controller but the reference: metric → relative change against it on the same roads
    /// (`Σx/Σref − 1`, negative = lower) with its paired 95 % CI.
    pub change_vs_uncontrolled: BTreeMap<String, BTreeMap<String, Stat>>,
    /// The same against the passive car, when it ran.
    pub change_vs_passive_car: BTreeMap<String, BTreeMap<String, Stat>>,
    /// Per controller: why episodes ended early, counted.
    pub early_terminations: BTreeMap<String, BTreeMap<String, usize>>,
    /// Per fixed scenario, per controller: metric → value.
    pub scenarios: ScenarioTable,
    /// Per controller but the reference: the largest ratio of its third-octave PSD of the body
    /// heave acceleration above 30 Hz to the reference's, on the first road (when recorded;
    /// [`crate::spectra::high_band_ratio`]).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub psd_ratio_above_30hz: BTreeMap<String, f64>,
    /// What the reader should know (controllers skipped, envs rebuilt, roads not test roads).
    pub notes: Vec<String>,
    /// Per controller in report order: its episodes on the roads.
    #[serde(skip)]
    pub runs: Vec<RoadRuns>,
    /// Per controller in report order: its recorded bump-right run (when recorded).
    #[serde(skip)]
    pub bump_right: Vec<EpisodeRecord>,
}

/// The passive car of Table 1 under `cfg`'s roads, episodes and actuators (active: a car
/// without valves has nothing to drive semi-actively).
pub fn passive_car(cfg: &EnvConfig) -> Result<HalfCarEnv, StudyError> {
    let mut car = cfg.clone();
    car.suspension = "passive".into();
    car.action.mode = ActionMode::Active;
    Ok(HalfCarEnv::with_suspension(
        car,
        presets::suspension("passive")?,
    )?)
}

/// `env` with an ideal actuator and exact sensors: `action.lag`, `action.rate_limit`,
/// `action.latency_steps`, `observation.noise` and `[randomize]` removed (the observation
/// layout, the suspension and the reward kept, so a policy runs on it unchanged); `None` when
/// it has none of them.
pub fn ideal_plant(env: &HalfCarEnv) -> Result<Option<HalfCarEnv>, StudyError> {
    let mut cfg = env.config().clone();
    let real = cfg.action.lag.is_some()
        || cfg.action.rate_limit.is_some()
        || cfg.action.latency_steps > 0
        || cfg.observation.noise.is_some();
    if !real {
        return Ok(None);
    }
    cfg.action.lag = None;
    cfg.action.rate_limit = None;
    cfg.action.latency_steps = 0;
    cfg.observation.noise = None;
    cfg.randomize = None;
    Ok(Some(HalfCarEnv::with_plant(
        cfg,
        env.plant_config().clone(),
    )?))
}

/// The env of a study: the first policy's pinned env (checked against the others'), else the
/// one asked for; its ideal plant under `spec.ideal`.
pub(crate) fn study_env(
    spec: &CompareSpec,
    notes: &mut Vec<String>,
) -> Result<(HalfCarEnv, Option<PolicyFile>), StudyError> {
    let (env, file) = pinned_study_env(spec, notes)?;
    if !spec.ideal {
        return Ok((env, file));
    }
    match ideal_plant(&env)? {
        Some(ideal) => {
            notes.push(format!(
                "ideal plant: {} without its actuator model and sensor noise (the force is the \
                 command at once, the sensors exact); the references are designed for it",
                env.config().id
            ));
            Ok((ideal, file))
        }
        None => {
            notes.push(format!(
                "--ideal: {} has an ideal actuator and exact sensors already",
                env.config().id
            ));
            Ok((env, file))
        }
    }
}

fn pinned_study_env(
    spec: &CompareSpec,
    notes: &mut Vec<String>,
) -> Result<(HalfCarEnv, Option<PolicyFile>), StudyError> {
    let mut policies = spec.policies();
    let Some(first) = policies.next() else {
        let id = spec.env.as_deref().unwrap_or(DEFAULT_ENV);
        return Ok((HalfCarEnv::new(env_config(id, &spec.set)?)?, None));
    };
    let file = controllers::load_policy_file(first)?;
    let env = controllers::policy_env(
        &file,
        &controllers::policy_path(first)?,
        spec.env.as_deref(),
        &spec.set,
        spec.allow_env_mismatch,
        notes,
    )?;
    let here = env.pinned(&[]);
    for p in policies {
        let other = controllers::load_policy_file(p)?;
        let difference = other.env.as_ref().and_then(|e| e.first_difference(&here));
        if let Some(difference) = difference.filter(|_| !spec.allow_env_mismatch) {
            return Err(StudyError::EnvMismatch {
                policy: p.clone(),
                trained: other.env_id.clone(),
                difference: format!("{difference} (against the env of the first policy)"),
            });
        }
    }
    Ok((env, Some(file)))
}

/// The controllers to run, with `uncontrolled` first and those that cannot run here dropped
/// (with a note).
fn runnable(
    spec: &CompareSpec,
    cfg: &EnvConfig,
    full_car: bool,
    notes: &mut Vec<String>,
) -> Vec<ControllerName> {
    let mut names = vec![ControllerName::Uncontrolled];
    for c in &spec.controllers {
        if names.contains(c) {
            continue;
        }
        let feedback = matches!(
            c,
            ControllerName::Lqr
                | ControllerName::H2
                | ControllerName::H2Smooth
                | ControllerName::Lqg
        );
        // the full car has its own lqr; the ISO-weighted designs are the half car's
        let half_car_only = matches!(
            c,
            ControllerName::H2
                | ControllerName::H2Smooth
                | ControllerName::Lqg
                | ControllerName::PassiveCar
        );
        if half_car_only && full_car {
            notes.push(format!(
                "skipping {}: built for the roll-plane half car, {} runs the full car",
                c.label(),
                cfg.id
            ));
        } else if feedback && cfg.action.mode == ActionMode::SemiActive {
            notes.push(format!(
                "skipping {}: state feedback needs active forces, {} drives valves",
                c.label(),
                cfg.id
            ));
        } else if *c == ControllerName::PassiveCar && cfg.suspension == "passive" {
            notes.push(format!(
                "skipping {PASSIVE_CAR}: {} is the passive car already",
                cfg.id
            ));
        } else {
            names.push(c.clone());
        }
    }
    names
}

/// Per controller after the first (the reference): its high-band PSD ratio on the first
/// recorded road.
fn high_band_ratios(labels: &[String], runs: &[RoadRuns], dt: f64) -> BTreeMap<String, f64> {
    let acc = |r: &RoadRuns| -> Option<Vec<f64>> {
        r.first
            .as_ref()
            .map(|rec| rec.body_trace().iter().map(|s| s[4]).collect())
    };
    let Some(reference) = runs.first().and_then(acc) else {
        return BTreeMap::new();
    };
    labels
        .iter()
        .zip(runs)
        .skip(1)
        .filter_map(|(l, r)| {
            let ratio = crate::spectra::high_band_ratio(&acc(r)?, &reference, dt)?;
            Some((l.clone(), ratio))
        })
        .collect()
}

/// Runs the study `spec`.
pub fn compare(spec: &CompareSpec) -> Result<CompareReport, StudyError> {
    let mut notes: Vec<String> = spec.roads.warning().into_iter().collect();
    let (mut env, reference) = study_env(spec, &mut notes)?;
    let cfg = env.config().clone();
    let full_car = env.simulator().is_none();
    let names = runnable(spec, &cfg, full_car, &mut notes);
    // the passive car's env only where it runs
    let car_runs = names.contains(&ControllerName::PassiveCar);
    let mut car_env = car_runs.then(|| passive_car(&cfg)).transpose()?;
    let mut ctls = names
        .iter()
        .map(|n| controllers::build(n, &env, reference.as_ref()))
        .collect::<Result<Vec<_>, _>>()?;
    let labels: Vec<String> = names
        .iter()
        .zip(&ctls)
        .map(|(n, c)| {
            if c.is_oracle() {
                format!("{} (oracle)", n.label())
            } else {
                n.label()
            }
        })
        .collect();
    for (i, l) in labels.iter().enumerate() {
        if labels[..i].contains(l) {
            return Err(StudyError::DuplicateLabel { label: l.clone() });
        }
    }
    let on_car: Vec<bool> = names
        .iter()
        .map(|n| *n == ControllerName::PassiveCar)
        .collect();

    let specs = spec.roads.specs(&cfg);
    let mut runs = Vec::new();
    for (c, &car) in ctls.iter_mut().zip(&on_car) {
        let plant = match (&mut car_env, car) {
            (Some(car_env), true) => car_env,
            _ => &mut env,
        };
        runs.push(run_roads(plant, c.as_mut(), &specs, spec.record)?);
    }
    let (scenarios, bump_right) = if spec.scenarios {
        run_scenarios(spec, &env, &mut ctls, &labels, &on_car)?
    } else {
        Default::default()
    };

    let seed = spec.roads.bootstrap_seed();
    let mut report = CompareReport {
        env: cfg.id.clone(),
        episodes: spec.roads.episodes(),
        roads: spec.roads.report(),
        seeds: specs.iter().map(|s| s.road_seed).collect(),
        speeds: specs.iter().map(|s| s.speed).collect(),
        reference: labels[0].clone(),
        order: labels.clone(),
        controllers: BTreeMap::new(),
        change_vs_uncontrolled: BTreeMap::new(),
        change_vs_passive_car: BTreeMap::new(),
        early_terminations: BTreeMap::new(),
        scenarios,
        psd_ratio_above_30hz: high_band_ratios(&labels, &runs, cfg.episode.control_dt),
        notes,
        runs: Vec::new(),
        bump_right,
    };
    let car = on_car.iter().position(|&c| c);
    for (i, (label, r)) in labels.iter().zip(&runs).enumerate() {
        report.controllers.insert(label.clone(), r.stats(seed));
        report
            .early_terminations
            .insert(label.clone(), r.terminations());
        if i > 0 {
            report
                .change_vs_uncontrolled
                .insert(label.clone(), r.change_against(&runs[0], seed));
        }
        if let Some(car) = car.filter(|&c| c != i) {
            report
                .change_vs_passive_car
                .insert(label.clone(), r.change_against(&runs[car], seed));
        }
    }
    report.runs = runs;
    Ok(report)
}

/// Every controller on every fixed scenario, on the same suspension and actuators.
fn run_scenarios(
    spec: &CompareSpec,
    env: &HalfCarEnv,
    ctls: &mut [Box<dyn Controller>],
    labels: &[String],
    on_car: &[bool],
) -> Result<(ScenarioTable, Vec<EpisodeRecord>), StudyError> {
    let mut table = ScenarioTable::new();
    let mut bump_right = Vec::new();
    for sc in &SCENARIOS {
        let scfg = sc.config(env.config());
        let mut car_senv = on_car
            .contains(&true)
            .then(|| passive_car(&scfg))
            .transpose()?;
        let mut senv = HalfCarEnv::with_plant(scfg, env.plant_config().clone())?;
        let episode = sc.spec(env.config(), spec.roads.first_seed());
        for ((c, label), &car) in ctls.iter_mut().zip(labels).zip(on_car) {
            let plant = match (&mut car_senv, car) {
                (Some(car_senv), true) => car_senv,
                _ => &mut senv,
            };
            let record = spec.record && sc.kind == RoadKind::BumpRight;
            let rec = run_episode(plant, c.as_mut(), episode, record)?;
            table
                .entry(sc.name.into())
                .or_default()
                .insert(label.clone(), metric_map(&rec.summary.metrics));
            if record {
                bump_right.push(rec);
            }
        }
    }
    Ok((table, bump_right))
}
