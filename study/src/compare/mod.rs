//! `compare`: every controller on the same held-out roads and the fixed scenarios; mean and
//! 95 % bootstrap CI per metric, each controller's change against the uncontrolled suspension
//! and against the passive car with *paired* bootstrap CIs (same roads), early terminations.
//! `eval` is the same study with one policy, the uncontrolled suspension and no scenarios.
use std::collections::BTreeMap;
use std::path::PathBuf;

use hisrl_envs::env::CarKind;
use hisrl_envs::metrics::Metric;
use hisrl_envs::runner::EpisodeRecord;
use serde::Serialize;

pub(crate) use plants::study_env;
pub use plants::{ideal_plant, passive_car};

use crate::factory::{self, ControllerName};
use crate::held_out::{run_roads, HeldOutRoads, RoadRuns, RoadsReport};
use crate::score;
use crate::stats::Stat;
use crate::StudyError;
use runs::{high_band_ratios, run_scenarios, runnable};

mod plants;
mod runs;

/// The env compared on when neither the spec nor a policy names one.
pub const DEFAULT_ENV: &str = "HisPaper-Active-v0";

/// The baselines of `hisrl compare` by default.
pub const DEFAULT_BASELINES: &str = "uncontrolled,passive-car,skyhook,groundhook,lqr,h2,lqg";

/// The baselines of the comparison `hisrl train` ends with.
pub const FINAL_BASELINES: &str = "uncontrolled,passive-car,skyhook,lqr,h2,lqg,untrained";

/// Metrics shown in report tables and bar charts, in this order.
pub const KEY_METRICS: [Metric; 12] = [
    Metric::RmsAccW,
    Metric::RmsRollAccW,
    Metric::VdvW,
    Metric::RmsTravelL,
    Metric::RmsTravelR,
    Metric::RmsTyreDyn,
    Metric::ContactLossFrac,
    Metric::CavitationFrac,
    Metric::EnergyJ,
    Metric::RmsForceHf,
    Metric::Smoothness,
    Metric::RmsRoll,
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
pub type ScenarioTable = BTreeMap<String, BTreeMap<String, BTreeMap<Metric, f64>>>;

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
    /// Per controller: its return, mean and 95 % bootstrap CI (minus its `episode_cost`, whose
    /// terms are the `cost_*` metrics).
    pub returns: BTreeMap<String, Stat>,
    /// Per controller: its score against each LQ optimum of the env's reward that ran (`lqg`,
    /// `h2 (oracle)`), `(C_u − C)/(C_u − C_LQ)` of the mean episode costs with its paired 95 %
    /// CI ([`crate::score`]).
    pub score: BTreeMap<String, BTreeMap<String, Stat>>,
    /// Per controller: metric → mean and 95 % bootstrap CI.
    pub controllers: BTreeMap<String, BTreeMap<Metric, Stat>>,
    /// Per controller but the reference: metric → relative change against it on the same roads
    /// (`Σx/Σref − 1`, negative = lower) with its paired 95 % CI.
    pub change_vs_uncontrolled: BTreeMap<String, BTreeMap<Metric, Stat>>,
    /// The same against the passive car, when it ran.
    pub change_vs_passive_car: BTreeMap<String, BTreeMap<Metric, Stat>>,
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

/// Runs the study `spec`.
pub fn compare(spec: &CompareSpec) -> Result<CompareReport, StudyError> {
    let mut notes: Vec<String> = spec.roads.warning().into_iter().collect();
    let (mut env, reference) = study_env(spec, &mut notes)?;
    let cfg = env.config().clone();
    let full_car = env.plant().kind() == CarKind::FullCar;
    let names = runnable(spec, &cfg, full_car, &mut notes);
    // the passive car's env only where it runs
    let car_runs = names.contains(&ControllerName::PassiveCar);
    let mut car_env = car_runs.then(|| passive_car(&cfg)).transpose()?;
    let mut ctls = names
        .iter()
        .map(|n| factory::build(n, &env, reference.as_ref()))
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
        returns: score::returns(&labels, &runs, seed),
        score: BTreeMap::new(),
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
    report.score = score::scores(&labels, &runs, seed, &mut report.notes);
    report.runs = runs;
    Ok(report)
}
