//! The plant emulator and the controller objective through it (`docs/learning.md`, Trainer 2).
//!
//! Emulator: an ensemble of QNNs `E_m` (one member is the paper's single emulator) from the
//! normalised observation and the action (one more quaternion, `(u_l, u_r, 0, 0)`) to the next
//! normalised observation, as a residual scaled per entry by the spread of one-step changes;
//! the ensemble predicts with its members' mean:
//! `ô_{t+1} = o_t + σ_Δ ⊙ (1/M) Σ_m E_m([o_t | u_t])` (linear outputs). Each member is fitted
//! alone; the ensemble's mean and its members' disagreement are what the accuracy reports.
//!
//! Controller objective (eq 21, generalised to a horizon H; H = 1 is the paper's one-step
//! rule): from observed states `o_0`, roll the frozen emulator with the controller's actions
//! and minimise
//!
//! ```text
//! J = (1/H) Σ_{h=1..H} [ Σ_k w_k ô_{h,k}² + Σ_k c_k ((ô_{h,k} − ô_{h−1,k}) / Δt)²
//!                        + λ Σ_i u_{h−1,i}² + μ Σ_i (u_{h−1,i} − u_{h−2,i})² ]
//! ```
//!
//! (ô in raw observation units, Δt the control step [s]; the last term from h = 2): the
//! position cost `w`, a cost `c` on each entry's rate of change — on the body's heave and roll
//! rates, the body's heave and roll accelerations, the comfort term — the action cost `λ` and
//! the action-rate cost `μ`, which keeps the controller from chattering on the emulator's
//! errors at the control rate.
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

/// One prediction step of the ensemble `emulators` (their mean): next normalised observations
/// `[B, d]`.
fn predict(
    emulators: &[QuaternionMlp],
    obs: Tensor<2>,
    action: Tensor<2>,
    delta_std: Tensor<2>,
) -> Tensor<2> {
    let input = emulator_input(obs.clone(), action);
    let mut sum: Option<Tensor<2>> = None;
    for e in emulators {
        let out = e.forward_linear_output(input.clone());
        sum = Some(match sum {
            Some(s) => s + out,
            None => out,
        });
    }
    match sum {
        Some(s) => obs + s.div_scalar(emulators.len() as f32) * delta_std,
        None => obs,
    }
}

/// Every member on the inference device (no autodiff).
fn valid(emulators: &[QuaternionMlp]) -> Vec<QuaternionMlp> {
    emulators.iter().map(Module::valid).collect()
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

/// Mean squared error of one emulator member's scaled residual over recorded windows, and its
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
        let pred = predict(
            std::slice::from_ref(emulator),
            o,
            matrix(u, batch, device),
            delta.clone(),
        );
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

/// Rolls the ensemble from `obs[0]` over `actions` (no gradient), the exogenous entries forced
/// to the recorded `obs[h]` between steps; the prediction `[B, d]` after each of `at` steps, in
/// that order (`at` non-decreasing, each at most `actions.len()`; 0 is `obs[0]` itself; an
/// entry past the recording ends the list there).
pub fn emulator_rollout_at(
    emulators: &[QuaternionMlp],
    w: Windows<'_>,
    exogenous: &[f32],
    scales: &Scales,
    at: &[usize],
    device: &Device,
) -> Vec<Vec<f32>> {
    let (obs, actions, batch) = (w.obs, w.actions, w.batch);
    let emu = valid(emulators);
    let delta = row(&scales.delta_std, device);
    let mask = row(exogenous, device);
    debug_assert!(at.windows(2).all(|p| p[0] <= p[1]), "{at:?} not ascending");
    let mut o = matrix(&obs[0], batch, device);
    let mut out = Vec::with_capacity(at.len());
    while at.get(out.len()) == Some(&0) {
        out.push(obs[0].clone());
    }
    for (h, u) in actions.iter().enumerate() {
        if out.len() == at.len() {
            break;
        }
        let pred = predict(&emu, o, matrix(u, batch, device), delta.clone());
        o = force_exogenous(pred, matrix(&obs[h + 1], batch, device), &mask);
        while at.get(out.len()) == Some(&(h + 1)) {
            out.push(values(o.clone()));
        }
    }
    out
}

/// The controller objective's constants.
#[derive(Clone, Debug)]
pub struct ControllerObjective<'a> {
    /// The frozen emulator: the ensemble's members whose mean the rollout follows (all of them,
    /// or the one sampled for this minibatch).
    pub emulators: &'a [QuaternionMlp],
    /// Normalisation.
    pub scales: &'a Scales,
    /// `w_k` per observation entry (raw units).
    pub weights: &'a [f32],
    /// `c_k` per observation entry on its squared rate of change (raw units per second); empty:
    /// none.
    pub change_weights: &'a [f32],
    /// The control step `Δt` [s].
    pub dt: f32,
    /// `λ`.
    pub action_penalty: f32,
    /// `μ`: on the squared change of the actions between steps.
    pub rate_penalty: f32,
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
        let emu: Vec<QuaternionMlp> = self.emulators.iter().map(|e| e.clone().no_grad()).collect();
        let (mean, std) = (
            row(&self.scales.obs_mean, device),
            row(&self.scales.obs_std, device),
        );
        let delta = row(&self.scales.delta_std, device);
        let w = row(self.weights, device);
        let c = (!self.change_weights.is_empty()).then(|| row(self.change_weights, device));
        let mask = row(self.exogenous, device);
        let mut o = matrix(&obs[0], batch, device);
        let mut raw_before = o.clone() * std.clone() + mean.clone();
        let mut u_before: Option<Tensor<2>> = None;
        let mut cost: Option<Tensor<1>> = None;
        for h in 0..self.horizon {
            let u = ctl.forward(o.clone()).slice([0..batch, 0..self.act_dim]);
            let rate = match u_before.replace(u.clone()) {
                Some(before) if self.rate_penalty > 0.0 => Some(
                    (u.clone() - before)
                        .powi_scalar(2)
                        .sum_dim(1)
                        .mean()
                        .mul_scalar(self.rate_penalty),
                ),
                _ => None,
            };
            o = predict(&emu, o, u.clone(), delta.clone());
            o = force_exogenous(o, matrix(&obs[h + 1], batch, device), &mask);
            let raw = o.clone() * std.clone() + mean.clone();
            let mut step = (raw.clone().powi_scalar(2) * w.clone()).sum_dim(1).mean()
                + u.powi_scalar(2)
                    .sum_dim(1)
                    .mean()
                    .mul_scalar(self.action_penalty);
            if let Some(c) = &c {
                let change = (raw.clone() - raw_before).div_scalar(self.dt);
                step = step + (change.powi_scalar(2) * c.clone()).sum_dim(1).mean();
            }
            if let Some(rate) = rate {
                step = step + rate;
            }
            raw_before = raw;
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

/// The emulator members' gradients on the controller objective (all zeros: they are frozen) and
/// the controller's; for tests.
pub fn grads_on_objective(
    obj: &ControllerObjective<'_>,
    ctl: &QuaternionMlp,
    obs0: &[f32],
    batch: usize,
    device: &Device,
) -> (Vec<f32>, Vec<f32>) {
    let emu: Vec<QuaternionMlp> = obj.emulators.iter().map(|e| e.clone().no_grad()).collect();
    let o = matrix(obs0, batch, device);
    let u = ctl.forward(o.clone()).slice([0..batch, 0..obj.act_dim]);
    let next = predict(&emu, o, u, row(&obj.scales.delta_std, device));
    let grads = next.powi_scalar(2).sum().backward();
    let frozen = emu
        .iter()
        .flat_map(|e| gradient_values(e, &grads))
        .collect();
    (frozen, gradient_values(ctl, &grads))
}
