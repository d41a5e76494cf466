//! Acting in the rollout: the actor frozen for the step loop (the plain-Rust `QnnPolicy`,
//! exported from the module once per rollout) plus Gaussian noise of the current log-std.
//!
//! ```text
//! a = μ(s) + σ ⊙ ε,  ε ~ N(0, I),   log π(a|s) = −Σ_i (ε_i²/2 + ln σ_i) − (n/2) ln 2π
//! ```
use hisrl_envs::controllers::{Controller, PlantView};
use hisrl_envs::env::Mirror;
use hisrl_envs::policy::{PolicyFile, QnnPolicy};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::agent::Agent;

/// ½ ln 2π.
const HALF_LN_2PI: f32 = 0.918_938_5;

/// The frozen stochastic policy of one rollout.
pub struct GaussianActor {
    actor: QnnPolicy,
    std: Vec<f32>,
    log_norm: f32,
    mu: Vec<f32>,
}

impl GaussianActor {
    /// Freezes `agent`'s actor (mirror-symmetric under `mirror`, offset to zero at the
    /// normalised observation `rest`, if given) and noise.
    pub fn freeze(
        agent: &Agent,
        obs_dim: usize,
        mirror: Option<Mirror>,
        rest: Option<Vec<f32>>,
    ) -> Self {
        let log_std = agent.log_std_values();
        let act_dim = log_std.len();
        let mut file = PolicyFile::zeros("", "", obs_dim, act_dim, &[]);
        file.layers = agent.actor_layers();
        file.mirror = mirror;
        file.rest_observation = rest;
        Self {
            actor: QnnPolicy::from_file(file, "actor"),
            std: log_std.iter().map(|l| l.exp()).collect(),
            log_norm: log_std.iter().sum::<f32>() + HALF_LN_2PI * act_dim as f32,
            mu: vec![0.0; act_dim],
        }
    }

    /// Samples an action for the normalised observation `obs` into `action`; returns its
    /// log-probability.
    pub fn sample(&mut self, obs: &[f32], rng: &mut ChaCha8Rng, action: &mut [f32]) -> f32 {
        let plant = PlantView {
            state: &[],
            road: [0.0; 2],
        };
        self.actor.act(obs, &plant, &mut self.mu);
        let mut log_prob = -self.log_norm;
        for ((a, mu), std) in action.iter_mut().zip(&self.mu).zip(&self.std) {
            let eps: f32 = StandardNormal.sample(rng);
            *a = mu + std * eps;
            log_prob -= 0.5 * eps * eps;
        }
        log_prob
    }
}
