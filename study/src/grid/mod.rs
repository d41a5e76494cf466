//! The robustness grid: every controller, designed or trained on the nominal env, run unchanged
//! over speed × ISO 8608 class and over one-at-a-time off-nominal plants around the nominal
//! operating point (payload, fluid temperature, actuator lag, sensor noise). Each cell runs the
//! same held-out test roads (same road seeds: paired across cells) and reports each
//! controller's paired change against the uncontrolled suspension of that cell, with the one
//! bootstrap of [`crate::stats`]. The sourced values are in `docs/evaluation.md#robustness-grid`.
use std::collections::BTreeMap;

use hisrl_envs::metrics::Metric;
use hisrl_envs::roads::Iso8608Class;
use hisrl_envs::ConfigError;
use serde::Serialize;

pub use perturbation::{
    default_perturbations, perturbations_named, NamedPerturbation, Perturbation, LAGS,
};
pub use run::grid;

use crate::factory::{ControllerName, NAMES};
use crate::held_out::{HeldOutRoads, RoadsReport};
use crate::stats::Stat;
use crate::StudyError;

mod cells;
mod perturbation;
mod run;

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
    /// Env id; `None`: the env pinned in the first policy, else [`crate::compare::DEFAULT_ENV`]. With a policy,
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
    pub controllers: BTreeMap<String, BTreeMap<Metric, Stat>>,
    /// Per controller but the reference: metric → change against this cell's uncontrolled
    /// suspension on the same roads, with its paired 95 % CI.
    pub change_vs_uncontrolled: BTreeMap<String, BTreeMap<Metric, Stat>>,
    /// Per controller: why episodes ended early, counted.
    pub early_terminations: BTreeMap<String, BTreeMap<String, usize>>,
    /// Per controller: its score against the LQ optima of the env's reward designed at the
    /// nominal point and run unchanged here (`lqg`, `h2 (oracle)`; [`crate::score`]), with its
    /// paired 95 % CI; none where a reference does not lower this cell's uncontrolled cost.
    pub score: BTreeMap<String, BTreeMap<String, Stat>>,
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
