//! The stationary response the design model predicts for a gain: the closed loop's Lyapunov
//! covariance read through the output rows.
use nalgebra::DMatrix;

use super::rows::{ACC_W, CHATTER, FORCE, OUTPUTS, ROLL_ACC_W, TRAVEL, TYRE};
use super::{DesignError, DesignModel};
use hisrl_linalg::dlyap;

/// The stationary rms response the design model predicts for a gain (at the control
/// instants, as the metrics sample it).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Predicted {
    /// RMS of the Wk-weighted body heave acceleration [m/s²].
    pub rms_acc_w: f64,
    /// RMS of the We-weighted roll acceleration [rad/s²].
    pub rms_roll_acc_w: f64,
    /// RMS strut travel over both struts [m].
    pub rms_travel: f64,
    /// RMS relative dynamic tyre load over both tyres [–].
    pub rms_tyre_dyn: f64,
    /// RMS actuator force over both struts [N].
    pub rms_force: f64,
    /// RMS actuator force above 20 Hz over both struts [N] (design models with the chatter
    /// filter only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_force_hf: Option<f64>,
    /// The env reward's mean step cost, unscaled [–]: `Σ w_r E[y_r²]` over its terms with the
    /// reward's own weights (its chatter term only on the chatter filter's model).
    pub step_cost: f64,
}

impl DesignModel {
    /// The stationary response under `u = −K ξ` with the true state (`K = 0`: uncontrolled).
    pub fn predict(&self, gain: &DMatrix<f64>) -> Result<Predicted, DesignError> {
        self.predict_estimated(gain, None)
    }

    /// The stationary response under `u = −K ξ̂`, `ξ̂` the current estimate of a Kalman filter
    /// of gain `L` on measurement rows `C` (normalised to unit noise), or the true state. With
    /// the estimation error `e = ξ − ξ̂`:
    /// `ξ' = (A − BK) ξ + BK e + w`, `e' = (I − LC)(A e + w) − L v'`, and every output at
    /// `k+1` is `(O_x − O_u K) ξ + O_u K e` plus its part of the step's noise.
    pub(crate) fn predict_estimated(
        &self,
        gain: &DMatrix<f64>,
        filter: Option<(&DMatrix<f64>, &DMatrix<f64>)>,
    ) -> Result<Predicted, DesignError> {
        let m = self.blocks.m;
        let closed = &self.a - &self.b * gain;
        let (p, mm) = match filter {
            None => (dlyap(&closed, &self.noise)?, m),
            Some((l, c)) => {
                let eye = DMatrix::<f64>::identity(m, m);
                let ilc = &eye - l * c;
                let mut s = DMatrix::<f64>::zeros(2 * m, 2 * m);
                s.view_mut((0, 0), (m, m)).copy_from(&closed);
                s.view_mut((0, m), (m, m)).copy_from(&(&self.b * gain));
                s.view_mut((m, m), (m, m)).copy_from(&(&ilc * &self.a));
                let mut spread = DMatrix::<f64>::zeros(2 * m, m);
                spread.view_mut((0, 0), (m, m)).copy_from(&eye);
                spread.view_mut((m, 0), (m, m)).copy_from(&ilc);
                let noise = &spread * &self.noise * spread.transpose() + {
                    let mut lv = DMatrix::<f64>::zeros(2 * m, l.ncols());
                    lv.view_mut((m, 0), (m, l.ncols())).copy_from(l);
                    &lv * lv.transpose()
                };
                (dlyap(&s, &noise)?, 2 * m)
            }
        };
        let var = |row: usize| {
            let o = self.outputs.row(row);
            let ou_k = o.columns(m, 2) * gain;
            let mut eff = DMatrix::<f64>::zeros(1, mm);
            eff.view_mut((0, 0), (1, m))
                .copy_from(&(o.columns(0, m) - &ou_k));
            if mm > m {
                eff.view_mut((0, m), (1, m)).copy_from(&ou_k);
            }
            let ow = self.outputs_noise.row(row);
            ((&eff * &p * eff.transpose())[(0, 0)] + (ow * &self.noise0 * ow.transpose())[(0, 0)])
                .max(0.0)
        };
        let pair = |r: usize| (0.5 * (var(r) + var(r + 1))).sqrt();
        let step_cost = (0..OUTPUTS)
            .filter(|&r| self.reward_weights[r] > 0.0)
            .map(|r| self.reward_weights[r] * var(r))
            .sum();
        Ok(Predicted {
            rms_acc_w: var(ACC_W).sqrt(),
            rms_roll_acc_w: var(ROLL_ACC_W).sqrt(),
            rms_travel: pair(TRAVEL),
            rms_tyre_dyn: pair(TYRE),
            rms_force: pair(FORCE) * self.max_force,
            rms_force_hf: self.blocks.chatter.map(|_| pair(CHATTER) * self.max_force),
            step_cost,
        })
    }
}
