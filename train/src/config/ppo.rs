//! The `[ppo]` section: PPO's hyperparameters and their ranges.
use hisrl_envs::ConfigError;
use serde::{Deserialize, Serialize};

use super::ranges::{non_negative, positive, widths};

/// PPO hyperparameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PpoSection {
    /// Environment steps to train for (summed over the vector of environments; whole
    /// rollouts: the run ends at the first multiple of the rollout size ≥ this).
    pub total_steps: u64,
    /// Evaluate every this many environment steps (absent: only at the end).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eval_every_steps: Option<u64>,
    /// Write a checkpoint every this many environment steps (absent: only at the end).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every_steps: Option<u64>,
    /// Critic hidden widths (multiples of 4).
    pub critic_hidden: Vec<usize>,
    /// Initial log standard deviation of the actions (in action units, [-1, 1] = ±max force).
    pub init_log_std: f32,
    /// Steps per environment per rollout.
    pub rollout_steps: usize,
    /// Adam learning rate.
    pub learning_rate: f32,
    /// Anneal the learning rate linearly to zero over the run.
    pub anneal_lr: bool,
    /// Discount factor per control step.
    pub gamma: f64,
    /// GAE λ.
    pub gae_lambda: f64,
    /// Clipping range of the probability ratio.
    pub clip_coef: f32,
    /// Clip the value loss around the old values as well.
    pub clip_value_loss: bool,
    /// Passes over each rollout.
    pub epochs: usize,
    /// Samples per gradient step.
    pub minibatch_size: usize,
    /// Entropy bonus weight.
    pub ent_coef: f32,
    /// Value-loss weight.
    pub vf_coef: f32,
    /// Global L2 norm the gradient is clipped to.
    pub max_grad_norm: f32,
    /// Stop a rollout's epochs once the mean approximate KL of an epoch exceeds this
    /// (absent: never).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_kl: Option<f32>,
    /// Normalise advantages per minibatch.
    pub normalize_advantages: bool,
    /// Scale rewards by the running standard deviation of the discounted return.
    pub normalize_rewards: bool,
    /// CAPS temporal smoothness weight λ_T (Mysore et al. 2021): adds
    /// `λ_T · mean ‖μ(s_t) − μ(s_{t+1})‖²` of the mean action over consecutive steps of one
    /// episode to the loss (0: off).
    #[serde(default)]
    pub smooth_temporal: f32,
    /// CAPS spatial smoothness weight λ_S: adds `λ_S · mean ‖μ(s) − μ(s + ε)‖²`,
    /// `ε ~ N(0, σ_S² I)` in normalised observations, to the loss (0: off).
    #[serde(default)]
    pub smooth_spatial: f32,
    /// σ_S of the spatial term's perturbation [normalised observation units: running
    /// standard deviations].
    #[serde(default)]
    pub smooth_spatial_std: f32,
}

impl PpoSection {
    /// Steps of one rollout over `num_envs` environments.
    pub fn batch_size(&self, num_envs: usize) -> usize {
        num_envs * self.rollout_steps
    }
}

/// Most transitions of one PPO rollout (`env.num_envs × ppo.rollout_steps`): ~120 bytes each
/// with a 24-entry observation, so ≈ 0.5 GB.
pub(super) const MAX_ROLLOUT_TRANSITIONS: f64 = 4_194_304.0;

/// Most PPO steps of one run (about a week at 16 k steps/s).
const MAX_TOTAL_STEPS: u64 = 10_000_000_000;

/// Largest CAPS smoothness weight: past it the smoothness terms drown the PPO objective.
const MAX_SMOOTHING_WEIGHT: f32 = 1000.0;

/// Largest σ_S of the spatial perturbation [normalised observation units]: normalised
/// observations are clipped to ±10.
const MAX_SMOOTHING_STD: f32 = 10.0;

/// Checks every field of the `[ppo]` section.
pub(super) fn validate_ppo(p: &PpoSection) -> Result<(), ConfigError> {
    widths("ppo.critic_hidden", &p.critic_hidden)?;
    if !p.init_log_std.is_finite() || p.init_log_std.abs() > 5.0 {
        return Err(ConfigError::OutOfRange {
            field: "ppo.init_log_std".into(),
            value: f64::from(p.init_log_std),
            accepted: "[-5, 5]",
        });
    }
    if !(1..=MAX_TOTAL_STEPS).contains(&p.total_steps) {
        return Err(ConfigError::OutOfRange {
            field: "ppo.total_steps".into(),
            value: p.total_steps as f64,
            accepted: "1 to 10^10 (about a week at 16 k steps/s)",
        });
    }
    positive(&[
        ("ppo.rollout_steps", p.rollout_steps as f64),
        ("ppo.learning_rate", f64::from(p.learning_rate)),
        ("ppo.clip_coef", f64::from(p.clip_coef)),
        ("ppo.epochs", p.epochs as f64),
        ("ppo.minibatch_size", p.minibatch_size as f64),
        ("ppo.max_grad_norm", f64::from(p.max_grad_norm)),
    ])?;
    non_negative(&[("ppo.ent_coef", p.ent_coef), ("ppo.vf_coef", p.vf_coef)])?;
    for (field, every) in [
        ("ppo.eval_every_steps", p.eval_every_steps),
        ("ppo.checkpoint_every_steps", p.checkpoint_every_steps),
    ] {
        if every == Some(0) {
            return Err(ConfigError::NotPositive {
                field: field.into(),
                value: 0.0,
            });
        }
    }
    if let Some(kl) = p.target_kl {
        positive(&[("ppo.target_kl", f64::from(kl))])?;
    }
    for (field, value) in [
        ("ppo.smooth_temporal", p.smooth_temporal),
        ("ppo.smooth_spatial", p.smooth_spatial),
    ] {
        if !(0.0..=MAX_SMOOTHING_WEIGHT).contains(&value) {
            return Err(ConfigError::OutOfRange {
                field: field.into(),
                value: f64::from(value),
                accepted: "[0, 1000] (0: off)",
            });
        }
    }
    let std = p.smooth_spatial_std;
    let (above_low, accepted) = if p.smooth_spatial > 0.0 {
        (std > 0.0, "(0, 10] when ppo.smooth_spatial > 0")
    } else {
        (std >= 0.0, "[0, 10]")
    };
    if !(above_low && std <= MAX_SMOOTHING_STD) {
        return Err(ConfigError::OutOfRange {
            field: "ppo.smooth_spatial_std".into(),
            value: f64::from(std),
            accepted,
        });
    }
    for (field, value) in [("ppo.gamma", p.gamma), ("ppo.gae_lambda", p.gae_lambda)] {
        if !(0.0..=1.0).contains(&value) {
            return Err(ConfigError::OutOfRange {
                field: field.into(),
                value,
                accepted: "[0, 1]",
            });
        }
    }
    Ok(())
}
