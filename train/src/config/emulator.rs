//! The `[emulator]` section: the paper's specialized learning through a plant emulator, and
//! its ranges (on their own and against the env's observation).
use hisrl_envs::ConfigError;
use serde::{Deserialize, Serialize};

use super::ranges::{non_negative, positive};

/// The paper's specialized learning (`docs/learning.md`, Trainer 2): exploratory data, a QNN plant
/// emulator, a QNN controller trained through it, in collect–refit–retrain rounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmulatorSection {
    /// Collect–refit–retrain rounds (1 = the paper's single pass).
    pub rounds: usize,
    /// Environment steps collected per round (over all environments).
    pub collect_steps: u64,
    /// Exploration: Gaussian action noise std added to the controller [action units].
    pub explore_std: f32,
    /// Steps each noise sample is held (low-frequency excitation) [control steps].
    pub explore_hold: usize,
    /// Fraction of each round's transitions held out for the emulator's accuracy.
    pub holdout_fraction: f64,
    /// Emulator hidden widths (multiples of 4).
    pub emulator_hidden: Vec<usize>,
    /// Members of the emulator ensemble (1: the paper's single emulator; PETS uses 5), each
    /// initialised and shuffled from its own seed and fitted alone; the ensemble predicts with
    /// their mean.
    #[serde(default = "one_member")]
    pub ensemble: usize,
    /// How the controller's cost rolls the ensemble: `mean` (every step the members' mean) or
    /// `sample` (one member drawn per gradient step, the others' cost saved).
    #[serde(default)]
    pub ensemble_cost: EnsembleCost,
    /// Emulator passes over the data per round.
    pub emulator_epochs: usize,
    /// Emulator Adam learning rate.
    pub emulator_lr: f32,
    /// Samples per gradient step (emulator and controller).
    pub minibatch_size: usize,
    /// Horizon H of the controller cost through the emulator (1 = eq 21's one-step rule); with
    /// `auto_horizon`, the longest it may be.
    pub horizon: usize,
    /// Choose H after every refit: the longest of the accuracy report's horizons (1, 2, 5, 10,
    /// 20, 40, …, at most `horizon`) up to which the ensemble's held-out error stays below
    /// persistence's ("no change") at every reported horizon.
    #[serde(default)]
    pub auto_horizon: bool,
    /// Steps of the emulator's fit: each recorded window is rolled out this far by the
    /// recorded actions and every prediction scored (1 = the one-step fit; more teaches the
    /// emulator not to drift over the controller's horizon).
    #[serde(default = "one_step")]
    pub fit_horizon: usize,
    /// Observation entries that no action changes (the road under the wheels): in every
    /// emulator rollout (fit, accuracy, controller cost) they are set to the recorded values
    /// instead of predicted. Indices into the observation; empty = none.
    #[serde(default)]
    pub exogenous: Vec<usize>,
    /// Controller gradient steps per round.
    pub controller_steps: usize,
    /// Controller Adam learning rate.
    pub controller_lr: f32,
    /// Cost weight per observation entry (raw units), `J = Σ_h Σ_k w_k ô_k² + λ Σ u²`.
    pub cost_weights: Vec<f32>,
    /// Cost weight per observation entry on its squared rate of change (raw units per second;
    /// on the body's heave and roll rates, its accelerations: the comfort term), one per entry
    /// or empty for none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub change_weights: Vec<f32>,
    /// λ: weight of the squared actions.
    pub action_penalty: f32,
    /// μ: weight of the squared change of the actions between steps (0: none).
    #[serde(default)]
    pub rate_penalty: f32,
    /// Global L2 norm gradients are clipped to.
    pub max_grad_norm: f32,
}

/// How the controller's cost rolls an emulator ensemble.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnsembleCost {
    /// The members' mean at every step.
    #[default]
    Mean,
    /// One member, drawn per gradient step.
    Sample,
}

fn one_step() -> usize {
    1
}

fn one_member() -> usize {
    1
}

/// The emulator section's per-observation entries against the env's observation.
pub(super) fn validate_emulator_for(
    e: &EmulatorSection,
    env: &hisrl_envs::env::SuspensionEnv,
) -> Result<(), ConfigError> {
    let obs_dim = hisrl_envs::env::Env::observation_space(env).dim();
    // (field, weights, what else is accepted)
    for (field, weights, or) in [
        ("emulator.cost_weights", &e.cost_weights, ""),
        (
            "emulator.change_weights",
            &e.change_weights,
            "; empty for none",
        ),
    ] {
        let optional_and_empty = !or.is_empty() && weights.is_empty();
        if weights.len() != obs_dim && !optional_and_empty {
            return Err(ConfigError::Override {
                entry: field.into(),
                reason: format!(
                    "{} weights for {obs_dim} observation entries ({}){or}",
                    weights.len(),
                    env.observation_names().join(", ")
                ),
            });
        }
    }
    if let Some(&bad) = e.exogenous.iter().find(|&&i| i >= obs_dim) {
        return Err(ConfigError::OutOfRange {
            field: "emulator.exogenous".into(),
            value: bad as f64,
            accepted: "observation indices below the observation's length",
        });
    }
    Ok(())
}

/// Checks every field of the `[emulator]` section on its own.
pub(super) fn validate_emulator(e: &EmulatorSection) -> Result<(), ConfigError> {
    positive(&[
        ("emulator.rounds", e.rounds as f64),
        ("emulator.collect_steps", e.collect_steps as f64),
        ("emulator.explore_hold", e.explore_hold as f64),
        ("emulator.emulator_epochs", e.emulator_epochs as f64),
        ("emulator.emulator_lr", f64::from(e.emulator_lr)),
        ("emulator.minibatch_size", e.minibatch_size as f64),
        ("emulator.horizon", e.horizon as f64),
        ("emulator.fit_horizon", e.fit_horizon as f64),
        ("emulator.controller_steps", e.controller_steps as f64),
        ("emulator.controller_lr", f64::from(e.controller_lr)),
        ("emulator.max_grad_norm", f64::from(e.max_grad_norm)),
    ])?;
    non_negative(&[
        ("emulator.explore_std", e.explore_std),
        ("emulator.action_penalty", e.action_penalty),
        ("emulator.rate_penalty", e.rate_penalty),
    ])?;
    for (field, weights) in [
        ("emulator.cost_weights", &e.cost_weights),
        ("emulator.change_weights", &e.change_weights),
    ] {
        if let Some(w) = weights.iter().find(|w| !(**w >= 0.0 && w.is_finite())) {
            return Err(ConfigError::Negative {
                field: field.into(),
                value: f64::from(*w),
            });
        }
    }
    if !(1..=16).contains(&e.ensemble) {
        return Err(ConfigError::OutOfRange {
            field: "emulator.ensemble".into(),
            value: e.ensemble as f64,
            accepted: "1 to 16 members",
        });
    }
    if !(0.0..0.9).contains(&e.holdout_fraction) {
        return Err(ConfigError::OutOfRange {
            field: "emulator.holdout_fraction".into(),
            value: e.holdout_fraction,
            accepted: "[0, 0.9)",
        });
    }
    if let Some(&w) = e.emulator_hidden.iter().find(|w| **w == 0 || **w % 4 != 0) {
        return Err(ConfigError::OutOfRange {
            field: "emulator.emulator_hidden".into(),
            value: w as f64,
            accepted: "positive multiples of 4",
        });
    }
    Ok(())
}
