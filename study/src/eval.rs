//! `eval`: one policy against the uncontrolled suspension on held-out roads, with its return
//! and its score against the LQ optima of the env's reward (`lqg`, `h2`, where they can be
//! designed) — the [`compare`](crate::compare::compare) study with those controllers and no
//! fixed scenarios, so its means and intervals are `compare`'s.
use std::collections::BTreeMap;
use std::path::PathBuf;

use hisrl_envs::metrics::Metric;
use serde::Serialize;

use crate::compare::{compare, CompareSpec};
use crate::factory::{self, ControllerName};
use crate::held_out::{HeldOutRoads, RoadRuns, RoadsReport};
use crate::stats::Stat;
use crate::StudyError;

/// What to evaluate.
#[derive(Clone, Debug)]
pub struct EvalSpec {
    /// A policy file, or a checkpoint (run or step) directory holding one.
    pub checkpoint: PathBuf,
    /// Env id; `None`: the env pinned in the policy.
    pub env: Option<String>,
    /// Env overrides `key=value`.
    pub set: Vec<String>,
    /// Run on `env`/`set` even where they differ from the policy's training env.
    pub allow_env_mismatch: bool,
    /// The held-out roads.
    pub roads: HeldOutRoads,
}

/// The result of [`evaluate`]; serialises as `eval.json`.
#[derive(Clone, Debug, Serialize)]
pub struct EvalReport {
    /// What was asked for.
    pub checkpoint: PathBuf,
    /// The policy file it denotes.
    pub policy: PathBuf,
    /// Env id evaluated on.
    pub env: String,
    /// The env's overrides (asked for, else those pinned in the policy).
    pub env_overrides: Option<Vec<String>>,
    /// Road episodes.
    pub episodes: usize,
    /// Which roads.
    pub roads: RoadsReport,
    /// Road seeds, in order.
    pub seeds: Vec<u64>,
    /// The policy's metrics: mean and 95 % bootstrap CI.
    pub metrics: BTreeMap<Metric, Stat>,
    /// The uncontrolled suspension's.
    pub uncontrolled: BTreeMap<Metric, Stat>,
    /// The policy's change against it on the same roads, paired 95 % CI (negative = lower).
    pub change_vs_uncontrolled: BTreeMap<Metric, Stat>,
    /// The policy's return: mean and 95 % bootstrap CI.
    #[serde(rename = "return")]
    pub episode_return: Option<Stat>,
    /// The policy's score against each LQ optimum that ran (`lqg`, `h2 (oracle)`), with its
    /// paired 95 % CI ([`crate::score`]).
    pub score: BTreeMap<String, Stat>,
    /// Why episodes ended early, counted, for `policy` and `uncontrolled`.
    pub early_terminations: BTreeMap<String, BTreeMap<String, usize>>,
    /// What the reader should know.
    pub notes: Vec<String>,
    /// The policy's episodes.
    #[serde(skip)]
    pub policy_runs: RoadRuns,
}

/// Runs the study `spec`.
pub fn evaluate(spec: &EvalSpec) -> Result<EvalReport, StudyError> {
    let file = factory::policy_path(&spec.checkpoint)?;
    let pinned = factory::load_policy_file(&spec.checkpoint)?;
    let mut r = compare(&CompareSpec {
        env: spec.env.clone(),
        set: spec.set.clone(),
        allow_env_mismatch: spec.allow_env_mismatch,
        controllers: vec![
            ControllerName::Uncontrolled,
            ControllerName::Policy(spec.checkpoint.clone()),
            ControllerName::Lqg,
            ControllerName::H2,
        ],
        roads: spec.roads,
        scenarios: false,
        record: false,
        pareto: false,
        ideal: false,
    })?;
    let label = r.order[1].clone();
    let take =
        |m: &mut BTreeMap<String, BTreeMap<Metric, Stat>>, k: &str| m.remove(k).unwrap_or_default();
    let metrics = take(&mut r.controllers, &label);
    let uncontrolled = take(&mut r.controllers, &r.reference);
    let change = take(&mut r.change_vs_uncontrolled, &label);
    let mut ended = BTreeMap::new();
    ended.insert(
        "policy".to_string(),
        r.early_terminations.remove(&label).unwrap_or_default(),
    );
    ended.insert(
        "uncontrolled".to_string(),
        r.early_terminations
            .remove(&r.reference)
            .unwrap_or_default(),
    );
    Ok(EvalReport {
        checkpoint: spec.checkpoint.clone(),
        policy: file,
        env: r.env,
        env_overrides: if spec.env.is_some() || !spec.set.is_empty() {
            Some(spec.set.clone())
        } else {
            pinned.env.as_ref().map(|e| e.overrides.clone())
        },
        episodes: r.episodes,
        roads: r.roads,
        seeds: r.seeds,
        metrics,
        uncontrolled,
        change_vs_uncontrolled: change,
        episode_return: r.returns.remove(&label),
        score: r.score.remove(&label).unwrap_or_default(),
        early_terminations: ended,
        notes: r.notes,
        policy_runs: r.runs.swap_remove(1),
    })
}
