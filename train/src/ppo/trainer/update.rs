//! One update: epochs × minibatches of the clipped objective on the rollout (each minibatch's
//! loss terms recorded), Adam steps with global-norm clipping, the early stop on the epoch's
//! KL; and the update's scalars in the log.
use std::time::Instant;

use rand::seq::SliceRandom;

use super::{device, PpoTrainer};
use crate::logging::ScalarLog;
use crate::ppo::loss::{ppo_loss, LossCoefficients, LossStats, LossTerms};
use crate::ppo::minibatch::Minibatch;
use crate::ppo::profile::Phase;
use crate::stream_seeds;
use crate::TrainError;

/// One minibatch step of an update: where it fell and its loss, before the step.
#[derive(Clone, Copy, Debug)]
pub struct MinibatchRecord {
    /// Epoch within the update (from 0).
    pub epoch: usize,
    /// Minibatch within the epoch (from 0).
    pub index: usize,
    /// Its diagnostics.
    pub stats: LossStats,
    /// Its terms of the objective, weighted.
    pub terms: LossTerms,
}

/// What one update did: its mean diagnostics, and each minibatch's loss in order.
#[derive(Clone, Debug)]
pub struct UpdateReport {
    /// The update's index in the run (from 0).
    pub update: u64,
    /// The diagnostics' means over the minibatches.
    pub loss: LossStats,
    /// Every minibatch step, in order.
    pub minibatches: Vec<MinibatchRecord>,
    /// Explained variance of the rollout's values (`None`: returns of no variance).
    pub explained_variance: Option<f64>,
    /// The update's learning rate.
    pub learning_rate: f32,
    /// Mean global gradient norm before clipping.
    pub grad_norm: f32,
}

impl PpoTrainer {
    /// Epochs × minibatches of clipped-PPO steps on the rollout at learning rate `lr` (with
    /// CAPS's smoothness terms where their weights are above 0); mean diagnostics.
    pub(super) fn learn(&mut self, lr: f32) -> UpdateReport {
        let p = &self.ppo;
        let coeffs = LossCoefficients {
            clip: p.clip_coef,
            vf: p.vf_coef,
            ent: p.ent_coef,
            clip_value: p.clip_value_loss,
            smooth_temporal: p.smooth_temporal,
            smooth_spatial: p.smooth_spatial,
        };
        let device = device();
        let r = &self.rollout;
        let mut idx = r.valid_indices();
        let mut sum = LossStats::default();
        let mut minibatches = Vec::new();
        let (mut grad_norm, mut count) = (0.0, 0usize);
        for epoch in 0..p.epochs {
            idx.shuffle(&mut self.rng);
            let (mut epoch_kl, mut epoch_batches) = (0.0, 0);
            for (i, chunk) in idx.chunks(p.minibatch_size).enumerate() {
                let lap = Instant::now();
                let mut mb = Minibatch::gather(r, chunk, p.normalize_advantages);
                if p.smooth_temporal > 0.0 {
                    mb.gather_next(r, chunk);
                }
                if p.smooth_spatial > 0.0 {
                    let seed =
                        stream_seeds::spatial_noise(self.cfg.seed, self.counters.update, epoch, i);
                    mb.perturb(p.smooth_spatial_std, seed);
                }
                let lap = self.times.lap(Phase::Gather, lap);
                let (loss, stats) = ppo_loss(
                    &self.agent,
                    &mb,
                    coeffs,
                    self.mirror.as_ref(),
                    self.rest_normalised.as_deref(),
                    &device,
                );
                let lap = self.times.lap(Phase::Forward, lap);
                let grads = loss.backward();
                let lap = self.times.lap(Phase::Backward, lap);
                let (agent, norm) = self
                    .adam
                    .step(self.agent.clone(), &grads, lr, p.max_grad_norm);
                self.agent = agent;
                self.times.lap(Phase::Optimizer, lap);
                grad_norm += norm;
                sum.add(&stats);
                minibatches.push(MinibatchRecord {
                    epoch,
                    index: i,
                    stats,
                    terms: stats.terms(&coeffs),
                });
                count += 1;
                epoch_kl += stats.approx_kl;
                epoch_batches += 1;
            }
            if p.target_kl
                .is_some_and(|kl| epoch_kl / epoch_batches.max(1) as f32 > kl)
            {
                break;
            }
        }
        UpdateReport {
            update: self.counters.update,
            loss: sum.mean(count),
            minibatches,
            explained_variance: r.explained_variance(),
            learning_rate: lr,
            grad_norm: grad_norm / count.max(1) as f32,
        }
    }

    pub(super) fn log_update(
        &mut self,
        log: &mut ScalarLog,
        s: &UpdateReport,
        sps: f64,
    ) -> Result<(), TrainError> {
        let step = self.counters.global_step;
        if let Some((ret, len)) = self.episodes.mean() {
            log.scalar("charts/episodic_return", ret, step)?;
            log.scalar("charts/episodic_length", len, step)?;
        }
        log.scalar("charts/SPS", sps, step)?;
        log.scalar("charts/learning_rate", f64::from(s.learning_rate), step)?;
        let log_std = self.agent.log_std_values();
        let std =
            log_std.iter().map(|l| f64::from(l.exp())).sum::<f64>() / log_std.len().max(1) as f64;
        log.scalar("charts/action_std", std, step)?;
        log.scalar("losses/policy_loss", f64::from(s.loss.policy_loss), step)?;
        log.scalar("losses/value_loss", f64::from(s.loss.value_loss), step)?;
        log.scalar("losses/entropy", f64::from(s.loss.entropy), step)?;
        log.scalar("losses/approx_kl", f64::from(s.loss.approx_kl), step)?;
        log.scalar("losses/clipfrac", f64::from(s.loss.clipfrac), step)?;
        if self.ppo.smooth_temporal > 0.0 {
            let l = f64::from(s.loss.smooth_temporal);
            log.scalar("losses/smooth_temporal", l, step)?;
        }
        if self.ppo.smooth_spatial > 0.0 {
            let l = f64::from(s.loss.smooth_spatial);
            log.scalar("losses/smooth_spatial", l, step)?;
        }
        if let Some(ev) = s.explained_variance {
            log.scalar("losses/explained_variance", ev, step)?;
        }
        log.scalar("losses/grad_norm", f64::from(s.grad_norm), step)?;
        Ok(())
    }
}
