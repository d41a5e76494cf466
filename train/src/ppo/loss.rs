//! The clipped PPO objective on one minibatch, as one burn graph (Schulman et al. 2017):
//!
//! ```text
//! log π(a|s) as in `gaussian.rs`,     ρ = exp(log π − log π_old)
//! L_π = mean max(−A ρ, −A clip(ρ, 1 − ε, 1 + ε))
//! L_V = ½ mean (V(s) − R)²   (or the max with the value clipped around V_old)
//! H   = Σ_i ln σ_i + (n/2) ln(2πe)   (`gaussian.rs`)
//! L   = L_π + c_V L_V − c_H H
//! ```
use burn::tensor::{Device, Tensor, TensorData};
use hisrl_envs::env::Mirror;
use hisrl_envs::policy::{image_matrix, network_rows};

use super::gaussian;
use super::rollout::Rollout;
use crate::adam::values;
use crate::agent::Agent;

/// One minibatch, gathered from the rollout.
#[derive(Clone, Debug, Default)]
pub struct Minibatch {
    /// Samples.
    pub size: usize,
    /// Normalised observations `[size × obs_dim]`.
    pub obs: Vec<f32>,
    /// Actions `[size × act_dim]`.
    pub actions: Vec<f32>,
    /// Log-probabilities under the acting policy.
    pub old_log_probs: Vec<f32>,
    /// Advantages (normalised or not, as the config says).
    pub advantages: Vec<f32>,
    /// Value targets.
    pub returns: Vec<f32>,
    /// Values under the acting critic.
    pub old_values: Vec<f32>,
}

impl Minibatch {
    /// The samples `indices` of `r`, advantages normalised over the minibatch when
    /// `normalize_advantages` (and it holds more than one sample).
    pub fn gather(r: &Rollout, indices: &[usize], normalize_advantages: bool) -> Self {
        let (d, a) = (r.obs_dim, r.act_dim);
        let mut mb = Self {
            size: indices.len(),
            ..Self::default()
        };
        for &k in indices {
            mb.obs.extend_from_slice(&r.obs[k * d..(k + 1) * d]);
            mb.actions.extend_from_slice(&r.actions[k * a..(k + 1) * a]);
            mb.old_log_probs.push(r.log_probs[k]);
            mb.advantages.push(r.advantages[k]);
            mb.returns.push(r.returns[k]);
            mb.old_values.push(r.values[k]);
        }
        let n = indices.len();
        if normalize_advantages && n > 1 {
            let m = mb.advantages.iter().sum::<f32>() / n as f32;
            let var = mb.advantages.iter().map(|x| (x - m).powi(2)).sum::<f32>() / (n - 1) as f32;
            let s = var.sqrt() + 1e-8;
            mb.advantages.iter_mut().for_each(|x| *x = (*x - m) / s);
        }
        mb
    }
}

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
}

impl LossStats {
    /// Adds `o` (for a mean over minibatches).
    pub fn add(&mut self, o: &Self) {
        self.policy_loss += o.policy_loss;
        self.value_loss += o.value_loss;
        self.entropy += o.entropy;
        self.approx_kl += o.approx_kl;
        self.clipfrac += o.clipfrac;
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

/// The loss tensor (scalar) of `batch` under `agent` (its actor mirror-symmetric under
/// `mirror` and offset to zero at the normalised observation `rest`, if given), and its
/// diagnostics.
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
    let mu = action_mean(agent, (&batch.obs, &obs), act_dim, mirror, rest, device);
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
    let loss = policy_loss.clone() + value_loss.clone().mul_scalar(c.vf)
        - entropy.clone().mul_scalar(c.ent);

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
    };
    (loss, stats)
}
