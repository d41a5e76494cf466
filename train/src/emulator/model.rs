//! The plant emulator and the controller objective through it (`docs/learning.md`, Trainer 2).
//!
//! Emulator: a QNN from the normalised observation and the action (one more quaternion,
//! `(u_l, u_r, 0, 0)`) to the next normalised observation, as a residual scaled per entry by
//! the spread of one-step changes: `ô_{t+1} = o_t + σ_Δ ⊙ E([o_t | u_t])` (linear output).
//!
//! Controller objective (eq 21, generalised to a horizon H; H = 1 is the paper's one-step
//! rule): from observed states `o_0`, roll the frozen emulator with the controller's actions
//! and minimise
//!
//! ```text
//! J = (1/H) Σ_{h=1..H} [ Σ_k w_k ô_{h,k}² + λ Σ_i u_{h−1,i}² ]      (ô in raw observation units)
//! ```
//!
//! The emulator supplies ∂ô/∂u — the paper's "Jacobian of the system"; its own parameters are
//! frozen (`no_grad`), so only the controller learns.
use burn::module::Module;
use burn::tensor::{Device, Gradients, Tensor, TensorData};

use crate::adam::{gradient_values, values};
use crate::quaternion::QuaternionMlp;

/// Observation normalisation and one-step spread, as constants of the graphs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scales {
    /// Observation mean (raw units).
    pub obs_mean: Vec<f32>,
    /// Observation standard deviation (raw units).
    pub obs_std: Vec<f32>,
    /// Standard deviation of the normalised one-step change per entry.
    pub delta_std: Vec<f32>,
}

fn row(v: &[f32], device: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(v.to_vec(), [1, v.len()]), device)
}

fn matrix(v: &[f32], rows: usize, device: &Device) -> Tensor<2> {
    let cols = v.len() / rows.max(1);
    Tensor::from_data(TensorData::new(v.to_vec(), [rows, cols]), device)
}

/// `[o | u | 0…]`: the action as one more quaternion group.
fn emulator_input(obs: Tensor<2>, action: Tensor<2>) -> Tensor<2> {
    let [b, a] = action.dims();
    let pad = 4 * a.div_ceil(4) - a;
    let device = obs.device();
    if pad == 0 {
        Tensor::cat(vec![obs, action], 1)
    } else {
        Tensor::cat(vec![obs, action, Tensor::zeros([b, pad], &device)], 1)
    }
}

/// One prediction step: next normalised observations `[B, d]`.
fn predict(
    emulator: &QuaternionMlp,
    obs: Tensor<2>,
    action: Tensor<2>,
    delta_std: Tensor<2>,
) -> Tensor<2> {
    let out = emulator.forward_linear_output(emulator_input(obs.clone(), action));
    obs + out * delta_std
}

/// Replaces the exogenous entries of `predicted` (mask 1: road heights and rates, which no
/// action changes) by the recorded `observed` ones: `p ⊙ (1 − m) + o ⊙ m`.
fn force_exogenous(predicted: Tensor<2>, observed: Tensor<2>, mask: &Tensor<2>) -> Tensor<2> {
    let keep = mask.clone().neg().add_scalar(1.0);
    predicted * keep + observed * mask.clone()
}

/// Recorded windows of `H` steps, `batch` samples each, normalised observations.
#[derive(Clone, Copy, Debug)]
pub struct Windows<'a> {
    /// `obs[h]`, `[batch × d]`, for h = 0..=H.
    pub obs: &'a [Vec<f32>],
    /// The recorded actions `actions[h]`, `[batch × a]`, for h = 0..H.
    pub actions: &'a [Vec<f32>],
    /// Samples per step.
    pub batch: usize,
}

/// Mean squared error of the emulator's scaled residual over recorded windows, and its
/// gradients: from `obs[0]`, `H` predictions driven by the recorded actions, each compared
/// with `obs[h]` in units of the one-step spread `σ_Δ`, the exogenous entries (`exogenous`
/// mask) replaced by the recorded ones between steps. `H = 1` is the one-step fit.
pub fn emulator_loss_and_grad(
    emulator: &QuaternionMlp,
    w: Windows<'_>,
    exogenous: &[f32],
    scales: &Scales,
    device: &Device,
) -> (f32, Gradients) {
    let (obs, actions, batch) = (w.obs, w.actions, w.batch);
    let delta = row(&scales.delta_std, device);
    let mask = row(exogenous, device);
    let mut o = matrix(&obs[0], batch, device);
    let mut loss: Option<Tensor<1>> = None;
    for (h, u) in actions.iter().enumerate() {
        let target = matrix(&obs[h + 1], batch, device);
        let pred = predict(emulator, o, matrix(u, batch, device), delta.clone());
        let step = ((pred.clone() - target.clone()) / delta.clone())
            .powi_scalar(2)
            .mean()
            .reshape([1]);
        loss = Some(match loss {
            Some(l) => l + step,
            None => step,
        });
        o = force_exogenous(pred, target, &mask);
    }
    let loss = loss
        .unwrap_or_else(|| Tensor::zeros([1], device))
        .div_scalar(actions.len().max(1) as f32);
    let value = values(loss.clone().detach())
        .first()
        .copied()
        .unwrap_or(f32::NAN);
    (value, loss.backward())
}

/// Next normalised observations predicted for `[B, d]` normalised observations and actions
/// (no gradient; accuracy reports).
pub fn emulator_predict(
    emulator: &QuaternionMlp,
    obs: &[f32],
    actions: &[f32],
    scales: &Scales,
    batch: usize,
    device: &Device,
) -> Vec<f32> {
    values(predict(
        &emulator.valid(),
        matrix(obs, batch, device),
        matrix(actions, batch, device),
        row(&scales.delta_std, device),
    ))
}

/// Rolls the emulator from `obs[0]` over `actions` (no gradient), the exogenous entries forced
/// to the recorded `obs[h]` between steps; the last prediction `[B, d]`.
pub fn emulator_rollout(
    emulator: &QuaternionMlp,
    w: Windows<'_>,
    exogenous: &[f32],
    scales: &Scales,
    device: &Device,
) -> Vec<f32> {
    let (obs, actions, batch) = (w.obs, w.actions, w.batch);
    let emu = emulator.valid();
    let delta = row(&scales.delta_std, device);
    let mask = row(exogenous, device);
    let mut o = matrix(&obs[0], batch, device);
    for (h, u) in actions.iter().enumerate() {
        let pred = predict(&emu, o, matrix(u, batch, device), delta.clone());
        o = force_exogenous(pred, matrix(&obs[h + 1], batch, device), &mask);
    }
    values(o)
}

/// The controller objective's constants.
#[derive(Clone, Debug)]
pub struct ControllerObjective<'a> {
    /// The frozen emulator.
    pub emulator: &'a QuaternionMlp,
    /// Normalisation.
    pub scales: &'a Scales,
    /// `w_k` per observation entry (raw units).
    pub weights: &'a [f32],
    /// `λ`.
    pub action_penalty: f32,
    /// `H`.
    pub horizon: usize,
    /// Actions the controller drives.
    pub act_dim: usize,
    /// 1 for the exogenous observation entries (forced to the recorded ones), else 0.
    pub exogenous: &'a [f32],
}

impl ControllerObjective<'_> {
    /// `J` on a minibatch of recorded windows of normalised observations (`obs[0]` the
    /// starts, `obs[1..=H]` supplying the exogenous entries), and its gradients (the
    /// controller's: the emulator takes none).
    pub fn loss_and_grad(
        &self,
        ctl: &QuaternionMlp,
        obs: &[Vec<f32>],
        batch: usize,
        device: &Device,
    ) -> (f32, Gradients) {
        let emu = self.emulator.clone().no_grad();
        let (mean, std) = (
            row(&self.scales.obs_mean, device),
            row(&self.scales.obs_std, device),
        );
        let delta = row(&self.scales.delta_std, device);
        let w = row(self.weights, device);
        let mask = row(self.exogenous, device);
        let mut o = matrix(&obs[0], batch, device);
        let mut cost: Option<Tensor<1>> = None;
        for h in 0..self.horizon {
            let u = ctl.forward(o.clone()).slice([0..batch, 0..self.act_dim]);
            o = predict(&emu, o, u.clone(), delta.clone());
            o = force_exogenous(o, matrix(&obs[h + 1], batch, device), &mask);
            let raw = o.clone() * std.clone() + mean.clone();
            let step = (raw.powi_scalar(2) * w.clone()).sum_dim(1).mean()
                + u.powi_scalar(2)
                    .sum_dim(1)
                    .mean()
                    .mul_scalar(self.action_penalty);
            let step = step.reshape([1]);
            cost = Some(match cost {
                Some(c) => c + step,
                None => step,
            });
        }
        let j = cost
            .unwrap_or_else(|| Tensor::zeros([1], device))
            .div_scalar(self.horizon.max(1) as f32);
        let value = values(j.clone().detach())
            .first()
            .copied()
            .unwrap_or(f32::NAN);
        (value, j.backward())
    }
}

/// The emulator's gradient on the controller objective (all zeros: it is frozen) and the
/// controller's; for tests.
pub fn grads_on_objective(
    obj: &ControllerObjective<'_>,
    ctl: &QuaternionMlp,
    obs0: &[f32],
    batch: usize,
    device: &Device,
) -> (Vec<f32>, Vec<f32>) {
    let emu = obj.emulator.clone().no_grad();
    let o = matrix(obs0, batch, device);
    let u = ctl.forward(o.clone()).slice([0..batch, 0..obj.act_dim]);
    let next = predict(&emu, o, u, row(&obj.scales.delta_std, device));
    let grads = next.powi_scalar(2).sum().backward();
    (gradient_values(&emu, &grads), gradient_values(ctl, &grads))
}
