//! The law both optimal controllers run: a steady-state Kalman estimate of the design state from
//! a measurement, then `u = −K ξ̂`, saturated to the force bounds; the force actually commanded
//! feeds the next prediction.
use nalgebra::{DMatrix, DVector};

use super::design::{DesignError, DesignModel, Predicted};
use super::kalman::SteadyKalman;

/// What a controller measures, in physical units over the design state `ξ_phys` and the force
/// of the previous step: `y = C ξ + D u + v`, `v` of standard deviations `sigma`.
#[derive(Clone, Debug)]
pub(crate) struct Measurement {
    /// `C` [p × m].
    pub c: DMatrix<f64>,
    /// `D` [p × 2] (per N of force).
    pub d: DMatrix<f64>,
    /// Noise standard deviation of each row (physical units, > 0).
    pub sigma: Vec<f64>,
}

/// A gain on a Kalman estimate.
#[derive(Clone, Debug)]
pub(crate) struct Feedback {
    gain: DMatrix<f64>,
    kalman: SteadyKalman,
    sigma: Vec<f64>,
    y: DVector<f64>,
    u_prev: DVector<f64>,
    /// Scratch of the unsaturated force [N].
    u: DVector<f64>,
    max_force: f64,
}

impl Feedback {
    /// `gain` (balanced coordinates of `design`) on the estimate from `measurement`;
    /// `model_error` adds white process noise of these standard deviations per step to plant
    /// states `(index, σ)` in physical units (the nonlinear plant is not the design model).
    pub fn new(
        design: &DesignModel,
        gain: DMatrix<f64>,
        measurement: &Measurement,
        model_error: &[(usize, f64)],
    ) -> Result<Self, DesignError> {
        let m = design.blocks.m;
        let p = measurement.c.nrows();
        let t = &design.t;
        // with an actuator state the measured accelerations see the force that acted over the
        // last step, a state: `D` moves onto it
        let (mut c_phys, mut d_phys) = (measurement.c.clone(), measurement.d.clone());
        if let Some(off) = design.blocks.actuator {
            for r in 0..p {
                for k in 0..2 {
                    c_phys[(r, off + k)] += d_phys[(r, k)];
                    d_phys[(r, k)] = 0.0;
                }
            }
        }
        let c = DMatrix::from_fn(p, m, |r, k| c_phys[(r, k)] * t[k] / measurement.sigma[r]);
        let d = DMatrix::from_fn(p, 2, |r, k| d_phys[(r, k)] / measurement.sigma[r]);
        let mut w = design.noise.clone();
        for &(i, s) in model_error {
            w[(i, i)] += (s / t[i]).powi(2);
        }
        let kalman = SteadyKalman::new(
            design.a.clone(),
            design.b.clone(),
            c,
            d,
            &w,
            &DMatrix::identity(p, p),
        )?;
        Ok(Self {
            gain,
            kalman,
            sigma: measurement.sigma.clone(),
            y: DVector::zeros(p),
            u_prev: DVector::zeros(2),
            u: DVector::zeros(2),
            max_force: design.max_force,
        })
    }

    /// The stationary response `design` predicts for this law on the linear plant.
    pub fn predict(&self, design: &DesignModel) -> Result<Predicted, DesignError> {
        self.predict_with(design, &self.gain)
    }

    /// The same with another `gain` on this estimator.
    pub fn predict_with(
        &self,
        design: &DesignModel,
        gain: &DMatrix<f64>,
    ) -> Result<Predicted, DesignError> {
        design.predict_estimated(gain, Some(self.kalman.gain_and_rows()))
    }

    /// Replaces the gain (the estimator does not depend on it).
    pub fn set_gain(&mut self, gain: DMatrix<f64>) {
        self.gain = gain;
    }

    /// Clears the estimate and the remembered force.
    pub fn reset(&mut self) {
        self.kalman.reset();
        self.u_prev.fill(0.0);
    }

    /// Writes the action for the measurement `y(r)` of each row `r` (physical units).
    pub fn act(&mut self, y: impl Fn(usize) -> f64, action: &mut [f32]) {
        for (r, s) in self.sigma.iter().enumerate() {
            self.y[r] = y(r) / s;
        }
        let estimate = self.kalman.update(&self.y, &self.u_prev);
        self.u.gemv(-1.0, &self.gain, estimate, 0.0);
        for i in 0..2 {
            let a = (self.u[i] / self.max_force).clamp(-1.0, 1.0);
            let a = if a.is_finite() { a } else { 0.0 };
            action[i] = a as f32;
            self.u_prev[i] = a * self.max_force;
        }
    }
}
