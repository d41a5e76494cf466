//! One rollout of the vector env under the frozen Gaussian actor: normalised observations,
//! sampled actions and their log-probabilities, scaled rewards, episode ends, and the critic's
//! values of every stored observation and of the ones after the last step.
use std::time::Instant;

use super::PpoTrainer;
use crate::ppo::acting::GaussianActor;
use crate::ppo::profile::Phase;
use crate::stream_seeds;
use crate::TrainError;

impl PpoTrainer {
    /// One rollout into `self.rollout`, values included. At a checkpoint boundary the
    /// environments start new episodes from a seed derived from the update index, so that a
    /// resumed run sees the same roads.
    pub(super) fn collect(&mut self) -> Result<(), TrainError> {
        let (n, t_max) = (self.cfg.env.num_envs, self.ppo.rollout_steps);
        let (d, a) = (self.envs.obs_dim(), self.envs.act_dim());
        let ckpt_every = self.interval(self.ppo.checkpoint_every_steps);
        if self.fresh_process || self.counters.update.is_multiple_of(ckpt_every) {
            let roads = stream_seeds::derive(self.cfg.seed, stream_seeds::ROADS);
            self.envs
                .reset(stream_seeds::derive(roads, self.counters.update));
            self.resetting.iter_mut().for_each(|r| *r = false);
            self.reward_scale.restart();
            self.fresh_process = false;
        }
        self.rest_normalised = self.rest.clone().map(|mut r| {
            self.obs_norm.rms.normalize(&mut r);
            r
        });
        let mut actor = GaussianActor::freeze(
            &self.agent,
            d,
            self.mirror.clone(),
            self.rest_normalised.clone(),
        );
        let mut actions = vec![0.0f32; n * a];
        let r = &mut self.rollout;
        let times = &mut self.times;
        let mut lap = Instant::now();
        for t in 0..t_max {
            for i in 0..n {
                let k = t * n + i;
                let valid = !self.resetting[i];
                let raw = &self.envs.obs[i * d..(i + 1) * d];
                let o = &mut r.obs[k * d..(k + 1) * d];
                self.obs_norm.observe(raw, valid, o);
                let act = &mut actions[i * a..(i + 1) * a];
                r.log_probs[k] = actor.sample(o, &mut self.rng, act);
                r.actions[k * a..(k + 1) * a].copy_from_slice(act);
                r.valid[k] = valid;
            }
            lap = times.lap(Phase::Inference, lap);
            self.envs.step(&actions).map_err(|(i, e)| TrainError::Env {
                index: i,
                source: e,
            })?;
            lap = times.lap(Phase::EnvStep, lap);
            for i in 0..n {
                let k = t * n + i;
                let (terminated, truncated) = (self.envs.terminated[i], self.envs.truncated[i]);
                let ended = terminated || truncated;
                r.rewards[k] = 0.0;
                if r.valid[k] {
                    let reward = self.envs.rewards[i];
                    r.rewards[k] = if self.ppo.normalize_rewards {
                        self.reward_scale.scale(i, reward, ended)
                    } else {
                        reward
                    } as f32;
                    if let Some(e) = &self.envs.infos[i].episode {
                        self.episodes.record(e);
                    }
                }
                r.terminated[k] = r.valid[k] && terminated;
                r.truncated[k] = r.valid[k] && truncated;
                self.resetting[i] = ended;
            }
            self.counters.global_step += n as u64;
            lap = times.lap(Phase::Inference, lap);
        }
        // values of every stored observation and of the observations after the last step
        let rows = n * t_max;
        let mut all = r.obs.clone();
        for i in 0..n {
            let mut o = self.envs.obs[i * d..(i + 1) * d].to_vec();
            self.obs_norm.rms.normalize(&mut o);
            all.extend(o);
        }
        r.values
            .copy_from_slice(&self.agent.values_of(&all, rows + n));
        times.lap(Phase::Values, lap);
        Ok(())
    }
}
