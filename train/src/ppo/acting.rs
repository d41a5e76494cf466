//! Acting in the rollout: the actor frozen for the step loop (the plain-Rust `QnnPolicy`,
//! exported from the module once per rollout, so its mirror and rest options act as the
//! frozen policy's) plus the Gaussian noise of the current log-std (`gaussian.rs`).
use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::env::Mirror;
use hisrl_envs::policy::{PolicyFile, QnnPolicy};
use rand_chacha::ChaCha8Rng;

use super::gaussian::GaussianNoise;
use crate::agent::Agent;

/// The frozen stochastic policy of one rollout.
pub struct GaussianActor {
    actor: QnnPolicy,
    noise: GaussianNoise,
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
            noise: GaussianNoise::new(&log_std),
            mu: vec![0.0; act_dim],
        }
    }

    /// Samples an action for the normalised observation `obs` into `action`; returns its
    /// log-probability.
    pub fn sample(&mut self, obs: &[f32], rng: &mut ChaCha8Rng, action: &mut [f32]) -> f32 {
        let plant = PlantView {
            state: &[],
            road: hisrl_envs::corners::PerCorner::default(),
        };
        self.actor.act(obs, &plant, &mut self.mu);
        self.noise.sample(&self.mu, rng, action)
    }
}
