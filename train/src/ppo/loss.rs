//! The clipped PPO objective on one minibatch, as one burn graph (Schulman et al. 2017):
//!
//! ```text
//! log π(a|s) as in `gaussian.rs`,     ρ = exp(log π − log π_old)
//! L_π = mean max(−A ρ, −A clip(ρ, 1 − ε, 1 + ε))
//! L_V = ½ mean (V(s) − R)²   (or the max with the value clipped around V_old)
//! H   = Σ_i ln σ_i + (n/2) ln(2πe)   (`gaussian.rs`)
//! L   = L_π + c_V L_V − c_H H  [+ λ_T L_T + λ_S L_S]
//! ```
//!
//! with, when their weights are above 0, CAPS's smoothness terms on the mean action (Mysore et
//! al., "Regularizing Action Policies for Smooth Control with Reinforcement Learning", ICRA
//! 2021), as squared distances (the paper's D is the L2 distance itself):
//!
//! ```text
//! L_T = mean_k ‖μ(s_k) − μ(s_k')‖²   over the samples k whose next step k' of the same episode
//!                                    is stored (not the rollout's last step)
//! L_S = mean ‖μ(s) − μ(s + ε)‖²,     ε ~ N(0, σ_S² I) in normalised observations
//! ```
use burn::tensor::{Device, Int, Tensor, TensorData};
use hisrl_envs::env::Mirror;
use hisrl_envs::policy::{image_matrix, network_rows};

use super::gaussian;
use super::minibatch::Minibatch;
use crate::adam::values;
use crate::agent::Agent;

/// Coefficients of the objective.
#[derive(Clone, Copy, Debug)]
pub struct LossCoefficients {
    /// Ratio clipping ε.
    pub clip: f32,
    /// Value-loss weight.
    pub vf: f32,
    /// Entropy weight.
    pub ent: f32,
    /// Clip the value loss too.
    pub clip_value: bool,
    /// λ_T, the weight of `L_T` (0: not computed).
    pub smooth_temporal: f32,
    /// λ_S, the weight of `L_S` (0: not computed).
    pub smooth_spatial: f32,
}

/// Diagnostics of one minibatch (scalars read back from the graph).
#[derive(Clone, Copy, Debug, Default)]
pub struct LossStats {
    /// `L_π`.
    pub policy_loss: f32,
    /// `L_V`.
    pub value_loss: f32,
    /// `H`.
    pub entropy: f32,
    /// `mean((ρ − 1) − ln ρ)`, an unbiased estimate of KL(old ‖ new).
    pub approx_kl: f32,
    /// Fraction of samples with `|ρ − 1| > ε`.
    pub clipfrac: f32,
    /// `L_T` (0 when not computed).
    pub smooth_temporal: f32,
    /// `L_S` (0 when not computed).
    pub smooth_spatial: f32,
}

/// The terms of `L` on one minibatch as they enter its sum, each with its weight (read back
/// from the graph; 0 when not computed): the setting that feeds a term moves it alone.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LossTerms {
    /// `L_π`.
    pub policy: f32,
    /// `c_V L_V`.
    pub value: f32,
    /// `−c_H H`.
    pub entropy: f32,
    /// `λ_T L_T`.
    pub smooth_temporal: f32,
    /// `λ_S L_S`.
    pub smooth_spatial: f32,
}

impl LossStats {
    /// The terms of `L` these diagnostics give under the coefficients `c`.
    pub fn terms(&self, c: &LossCoefficients) -> LossTerms {
        LossTerms {
            policy: self.policy_loss,
            value: c.vf * self.value_loss,
            entropy: -c.ent * self.entropy,
            smooth_temporal: c.smooth_temporal * self.smooth_temporal,
            smooth_spatial: c.smooth_spatial * self.smooth_spatial,
        }
    }

    /// Adds `o` (for a mean over minibatches).
    pub fn add(&mut self, o: &Self) {
        self.policy_loss += o.policy_loss;
        self.value_loss += o.value_loss;
        self.entropy += o.entropy;
        self.approx_kl += o.approx_kl;
        self.clipfrac += o.clipfrac;
        self.smooth_temporal += o.smooth_temporal;
        self.smooth_spatial += o.smooth_spatial;
    }

    /// The sum divided by `count` minibatches.
    pub fn mean(&self, count: usize) -> Self {
        let c = count.max(1) as f32;
        Self {
            policy_loss: self.policy_loss / c,
            value_loss: self.value_loss / c,
            entropy: self.entropy / c,
            approx_kl: self.approx_kl / c,
            clipfrac: self.clipfrac / c,
            smooth_temporal: self.smooth_temporal / c,
            smooth_spatial: self.smooth_spatial / c,
        }
    }
}

fn tensor1(v: &[f32], device: &Device) -> Tensor<1> {
    Tensor::from_data(TensorData::new(v.to_vec(), [v.len()]), device)
}

fn tensor2(v: &[f32], rows: usize, device: &Device) -> Tensor<2> {
    let cols = v.len() / rows.max(1);
    Tensor::from_data(TensorData::new(v.to_vec(), [rows, cols]), device)
}

/// The action mean `[b × act_dim]` of `b` normalised observations `obs` (also as the tensor
/// `obs_t`): the actor's, with `mirror` its symmetric part `½ (μ(x) + μ(P_o x) P_aᵀ)`, and with
/// `rest` (a normalised observation) less that mean at `rest`, as `hisrl_envs::policy` defines
/// it for `QnnPolicy` (its dense form); one forward pass over `[x; P_o x; rest]`.
fn action_mean(
    agent: &Agent,
    (obs, obs_t): (&[f32], &Tensor<2>),
    act_dim: usize,
    mirror: Option<&Mirror>,
    rest: Option<&[f32]>,
    device: &Device,
) -> Tensor<2> {
    let [b, d] = obs_t.dims();
    if mirror.is_none() && rest.is_none() {
        return agent.actor.forward(obs_t.clone()).slice([0..b, 0..act_dim]);
    }
    let (rows, n_obs) = network_rows(obs, d, mirror, rest);
    let n = rows.len() / d;
    let mu = agent
        .actor
        .forward(tensor2(&rows, n, device))
        .slice([0..n, 0..act_dim]);
    let p_t = mirror.map(|m| tensor2(&image_matrix(&m.action), act_dim, device));
    // the symmetric part of the rows `own` whose mirror images are the rows `image`
    let symmetric = |own: std::ops::Range<usize>, image: std::ops::Range<usize>| {
        let own = mu.clone().slice([own, 0..act_dim]);
        match &p_t {
            Some(p) => {
                (own + mu.clone().slice([image, 0..act_dim]).matmul(p.clone())).mul_scalar(0.5)
            }
            None => own,
        }
    };
    let mean = symmetric(0..b, b..2 * b);
    match rest {
        // the rest observation is its own mirror image (a car at rest is symmetric)
        Some(_) => mean - symmetric(n_obs..n, n_obs..n),
        None => mean,
    }
}

/// The mean actions `[b × act_dim]` of `batch` and, where `temporal` and `spatial` ask, `L_T`
/// and `L_S` (see the module doc): one [`action_mean`] pass over the observations, then the
/// next ones of the paired samples, then the perturbed ones.
fn means_and_smoothness(
    agent: &Agent,
    batch: &Minibatch,
    act_dim: usize,
    (temporal, spatial): (bool, bool),
    (mirror, rest): (Option<&Mirror>, Option<&[f32]>),
    device: &Device,
) -> (Tensor<2>, Option<Tensor<1>>, Option<Tensor<1>>) {
    let b = batch.size;
    let d = batch.obs.len() / b;
    let mut obs = batch.obs.clone();
    if temporal {
        obs.extend_from_slice(&batch.next_obs);
    }
    if spatial {
        obs.extend_from_slice(&batch.perturbed_obs);
    }
    let rows = obs.len() / d;
    let all = action_mean(
        agent,
        (&obs, &tensor2(&obs, rows, device)),
        act_dim,
        mirror,
        rest,
        device,
    );
    let mu = all.clone().slice([0..b, 0..act_dim]);
    let mean_sq_distance = |x: Tensor<2>, y: Tensor<2>| (x - y).powi_scalar(2).sum_dim(1).mean();
    let m = if temporal { batch.paired.len() } else { 0 };
    let l_t = temporal.then(|| {
        let idx: Vec<i64> = batch.paired.iter().map(|&r| r as i64).collect();
        let paired = Tensor::<1, Int>::from_data(TensorData::new(idx, [m]), device);
        let next = all.clone().slice([b..b + m, 0..act_dim]);
        mean_sq_distance(mu.clone().select(0, paired), next)
    });
    let l_s = spatial.then(|| {
        let perturbed = all.slice([b + m..2 * b + m, 0..act_dim]);
        mean_sq_distance(mu.clone(), perturbed)
    });
    (mu, l_t, l_s)
}

/// The loss tensor (scalar) of `batch` under `agent` (its actor mirror-symmetric under
/// `mirror` and offset to zero at the normalised observation `rest`, if given), and its
/// diagnostics. `L_T` and `L_S` enter when their weight is above 0 and `batch` carries their
/// observations; otherwise the graph is the plain PPO loss's.
pub fn ppo_loss(
    agent: &Agent,
    batch: &Minibatch,
    c: LossCoefficients,
    mirror: Option<&Mirror>,
    rest: Option<&[f32]>,
    device: &Device,
) -> (Tensor<1>, LossStats) {
    let b = batch.size;
    let act_dim = batch.actions.len() / b;
    let obs = tensor2(&batch.obs, b, device);
    let actions = tensor2(&batch.actions, b, device);
    let temporal = c.smooth_temporal > 0.0 && !batch.paired.is_empty();
    let spatial = c.smooth_spatial > 0.0 && !batch.perturbed_obs.is_empty();
    let (mu, l_t, l_s) = if temporal || spatial {
        means_and_smoothness(
            agent,
            batch,
            act_dim,
            (temporal, spatial),
            (mirror, rest),
            device,
        )
    } else {
        let mu = action_mean(agent, (&batch.obs, &obs), act_dim, mirror, rest, device);
        (mu, None, None)
    };
    let log_std = agent.log_std.val().reshape([1, act_dim]);
    let log_prob = gaussian::log_prob(actions, mu, log_std.clone());
    let log_ratio = log_prob - tensor1(&batch.old_log_probs, device);
    let ratio = log_ratio.clone().exp();
    let adv = tensor1(&batch.advantages, device);
    let pg1 = adv.clone().neg() * ratio.clone();
    let pg2 = adv.neg() * ratio.clone().clamp(1.0 - c.clip, 1.0 + c.clip);
    let policy_loss = pg1.max_pair(pg2).mean();

    let value = agent
        .critic
        .forward_linear_output(obs)
        .slice([0..b, 0..1])
        .reshape([b]);
    let returns = tensor1(&batch.returns, device);
    let value_loss = if c.clip_value {
        let old = tensor1(&batch.old_values, device);
        let clipped = old.clone() + (value.clone() - old).clamp(-c.clip, c.clip);
        let a = (value - returns.clone()).powi_scalar(2);
        let b2 = (clipped - returns).powi_scalar(2);
        a.max_pair(b2).mean().mul_scalar(0.5)
    } else {
        (value - returns).powi_scalar(2).mean().mul_scalar(0.5)
    };
    let entropy = gaussian::entropy(log_std);
    let mut loss = policy_loss.clone() + value_loss.clone().mul_scalar(c.vf)
        - entropy.clone().mul_scalar(c.ent);
    if let Some(l) = &l_t {
        loss = loss + l.clone().mul_scalar(c.smooth_temporal);
    }
    if let Some(l) = &l_s {
        loss = loss + l.clone().mul_scalar(c.smooth_spatial);
    }

    let lr = values(log_ratio.detach());
    // e^l − 1 − l via exp_m1: no cancellation for the tiny log-ratios of the first epoch
    let approx_kl = lr.iter().map(|l| l.exp_m1() - l).sum::<f32>() / b as f32;
    let clipfrac = lr.iter().filter(|l| l.exp_m1().abs() > c.clip).count() as f32 / b as f32;
    let scalar = |t: Tensor<1>| values(t.detach()).first().copied().unwrap_or(f32::NAN);
    let stats = LossStats {
        policy_loss: scalar(policy_loss),
        value_loss: scalar(value_loss),
        entropy: scalar(entropy),
        approx_kl,
        clipfrac,
        smooth_temporal: l_t.map_or(0.0, scalar),
        smooth_spatial: l_s.map_or(0.0, scalar),
    };
    (loss, stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::adam::{parameter_values, Adam};
    use crate::agent::AgentConfig;

    const D: usize = 8;

    fn device() -> Device {
        Device::flex().autodiff()
    }

    /// An actor of full-size initial weights (so the means differ from sample to sample).
    fn agent(device: &Device) -> Agent {
        AgentConfig::new(D, 2, vec![8], vec![8], 11)
            .with_init_log_std(-1.0)
            .init(device)
    }

    /// `b` samples of spread observations with zero advantages (no policy gradient), every one
    /// paired with a next observation nearby.
    fn minibatch(b: usize) -> Minibatch {
        let obs = |s: usize, k: usize| (((s * D + k) * 7919 % 31) as f32 - 15.0) / 8.0;
        let mut mb = Minibatch {
            size: b,
            ..Minibatch::default()
        };
        for s in 0..b {
            mb.obs.extend((0..D).map(|k| obs(s, k)));
            mb.next_obs.extend((0..D).map(|k| 0.8 * obs(s, k) + 0.3));
            mb.paired.push(s);
            mb.actions.extend([0.1, -0.1]);
            mb.old_log_probs.push(-1.0);
            mb.advantages.push(0.0);
            mb.returns.push(0.5);
            mb.old_values.push(0.0);
        }
        mb
    }

    fn coefficients(smooth_temporal: f32, smooth_spatial: f32) -> LossCoefficients {
        LossCoefficients {
            clip: 0.2,
            vf: 0.5,
            ent: 0.01,
            clip_value: false,
            smooth_temporal,
            smooth_spatial,
        }
    }

    #[test]
    fn the_temporal_term_pulls_consecutive_means_together() {
        let device = device();
        let mut agent = agent(&device);
        let mb = minibatch(16);
        let c = coefficients(1.0, 0.0);
        let (loss, before) = ppo_loss(&agent, &mb, c, None, None, &device);
        assert!(before.smooth_temporal > 1e-3, "{}", before.smooth_temporal);
        let mut adam = Adam::new();
        for _ in 0..5 {
            let (loss, _) = ppo_loss(&agent, &mb, c, None, None, &device);
            agent = adam.step(agent, &loss.backward(), 1e-2, 10.0).0;
        }
        drop(loss);
        let (_, after) = ppo_loss(&agent, &mb, c, None, None, &device);
        // zero advantages: the actor moves by L_T alone, so it must fall
        assert!(
            after.smooth_temporal < 0.9 * before.smooth_temporal,
            "{} → {}",
            before.smooth_temporal,
            after.smooth_temporal
        );
    }

    #[test]
    fn zero_weights_give_the_plain_loss_to_the_bit() {
        let device = device();
        let agent = agent(&device);
        let plain = Minibatch {
            paired: Vec::new(),
            next_obs: Vec::new(),
            ..minibatch(16)
        };
        let mut smooth = minibatch(16);
        smooth.perturb(0.1, 5);
        let step = |mb: &Minibatch, c: LossCoefficients| {
            let (loss, stats) = ppo_loss(&agent, mb, c, None, None, &device);
            let value = crate::adam::values(loss.clone().detach())[0];
            let next = Adam::new()
                .step(agent.clone(), &loss.backward(), 1e-2, 10.0)
                .0;
            (
                value.to_bits(),
                stats.policy_loss.to_bits(),
                parameter_values(&next),
            )
        };
        let want = step(&plain, coefficients(0.0, 0.0));
        // the smoothing data carried but weighted 0 changes nothing
        assert_eq!(step(&smooth, coefficients(0.0, 0.0)), want);
        // and weighted above 0 it does
        assert_ne!(step(&smooth, coefficients(0.5, 0.0)).0, want.0);
        assert_ne!(step(&smooth, coefficients(0.0, 0.5)).0, want.0);
    }

    #[test]
    fn the_spatial_term_is_the_mean_squared_change_of_the_mean_action_under_its_noise() {
        let device = device();
        let agent = agent(&device);
        let mut mb = minibatch(8);
        mb.perturb(0.2, 42);
        let again = {
            let mut m = minibatch(8);
            m.perturb(0.2, 42);
            m.perturbed_obs
        };
        // one seed, one noise: the same bits
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&again), bits(&mb.perturbed_obs));
        let mut other = minibatch(8);
        other.perturb(0.2, 43);
        assert_ne!(bits(&other.perturbed_obs), bits(&mb.perturbed_obs));
        // the noise has the asked spread: 64 draws of N(0, 0.2²), std within 30 % (3σ of a
        // 64-sample standard deviation is ≈ 27 %)
        let eps: Vec<f32> = mb
            .perturbed_obs
            .iter()
            .zip(&mb.obs)
            .map(|(p, o)| p - o)
            .collect();
        let std = (eps.iter().map(|e| e * e).sum::<f32>() / eps.len() as f32).sqrt();
        assert!((std / 0.2 - 1.0).abs() < 0.3, "{std}");
        // L_S against the frozen means
        let (_, stats) = ppo_loss(&agent, &mb, coefficients(0.0, 1.0), None, None, &device);
        let mean = |obs: &[f32]| {
            let t = tensor2(obs, 8, &device);
            values(action_mean(&agent, (obs, &t), 2, None, None, &device).detach())
        };
        let (a, p) = (mean(&mb.obs), mean(&mb.perturbed_obs));
        let want = a.iter().zip(&p).map(|(x, y)| (x - y).powi(2)).sum::<f32>() / 8.0;
        // one graph vs another over the same rows: f32 rounding
        assert!(
            (stats.smooth_spatial - want).abs() < 1e-6 * want.max(1.0),
            "{}",
            stats.smooth_spatial
        );
        assert!(want > 0.0);
    }
}
