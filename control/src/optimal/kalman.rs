//! The steady-state Kalman filter of a sampled model, in the current-estimate form the
//! controllers need: the measurement `y_k = C ξ_k + D u_{k−1} + v` taken after the step that
//! held `u_{k−1}` corrects the prediction `ξ⁻_k = Φ ξ̂_{k−1} + Γ u_{k−1}` at once, so the
//! force of step `k` uses it.
//!
//! `ξ̂_k = ξ⁻_k + L (y_k − C ξ⁻_k − D u_{k−1})`, `L = P Cᵀ (C P Cᵀ + V)⁻¹`, with `P` the a
//! priori error covariance of the filter Riccati equation
//! `P = Φ P Φᵀ − Φ P Cᵀ (C P Cᵀ + V)⁻¹ C P Φᵀ + W`.
use nalgebra::{DMatrix, DVector};

use hisrl_linalg::{dare, RiccatiError};

/// A steady-state Kalman filter with its estimate.
#[derive(Clone, Debug)]
pub(crate) struct SteadyKalman {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    gain: DMatrix<f64>,
    estimate: DVector<f64>,
    /// Scratch of the prediction and the innovation (no allocation per step).
    predicted: DVector<f64>,
    innovation: DVector<f64>,
    primed: bool,
}

impl SteadyKalman {
    /// The filter of `ξ' = a ξ + b u + w`, `y = c ξ + d u + v` with `cov w = w`, `cov v = v`.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        w: &DMatrix<f64>,
        v: &DMatrix<f64>,
    ) -> Result<Self, RiccatiError> {
        let (m, p) = (a.nrows(), c.nrows());
        let prior = dare(&a.transpose(), &c.transpose(), w, v, &DMatrix::zeros(m, p))?;
        let s = &c * &prior * c.transpose() + v;
        let gain = s
            .lu()
            .solve(&(&c * &prior))
            .ok_or(RiccatiError::NoConvergence {
                residual: f64::INFINITY,
            })?
            .transpose();
        Ok(Self {
            estimate: DVector::zeros(m),
            predicted: DVector::zeros(m),
            innovation: DVector::zeros(p),
            a,
            b,
            c,
            d,
            gain,
            primed: false,
        })
    }

    /// The filter gain `L` and measurement rows `C`.
    pub fn gain_and_rows(&self) -> (&DMatrix<f64>, &DMatrix<f64>) {
        (&self.gain, &self.c)
    }

    /// Back to the prior of an episode start: equilibrium, no prediction pending.
    pub fn reset(&mut self) {
        self.estimate.fill(0.0);
        self.primed = false;
    }

    /// Predicts over the step that held `u_prev` (not at the first call of an episode) and
    /// corrects with `y`; returns the estimate.
    pub fn update(&mut self, y: &DVector<f64>, u_prev: &DVector<f64>) -> &DVector<f64> {
        if self.primed {
            self.predicted.gemv(1.0, &self.a, &self.estimate, 0.0);
            self.predicted.gemv(1.0, &self.b, u_prev, 1.0);
            std::mem::swap(&mut self.predicted, &mut self.estimate);
        }
        self.innovation.copy_from(y);
        self.innovation.gemv(-1.0, &self.c, &self.estimate, 1.0);
        self.innovation.gemv(-1.0, &self.d, u_prev, 1.0);
        self.estimate.gemv(1.0, &self.gain, &self.innovation, 1.0);
        self.primed = true;
        &self.estimate
    }
}
