//! `h2`: the H2-optimal state feedback for the ISO-weighted comfort cost under travel, tyre and
//! force penalties (Hrovat 1997, Automatica 33(10): the LQ "performance envelope"), run
//! saturated on the plant. An oracle: it reads the true mechanical state (positions and
//! velocities) and the road heights under the wheels; the fluid contents and flows, the road's
//! hidden processes and the weighting filters' states are estimated from them by a Kalman
//! filter. Reading the fluid too fails on the nonlinear HIS: its modes ring at 185–710 Hz, far
//! above the 100 Hz Nyquist rate, and the gas laws depart from the linear map. On
//! `HisClassic-Active-v0`, 8 roads of seeds 9000–9007 (class C, 15 m/s; in no seed set) and the
//! reward's penalties, `rms_acc_w` was 0.84 m/s² reading the exact contents, 0.49 reading every
//! node's pressure (with exact mechanics) and 0.39 reading the mechanical state alone at
//! [`PLANT_NOISE`]. The choice was then confirmed on the test roads of `compare` (0.33), so for
//! this design decision they are not fully held out.
use nalgebra::{DMatrix, DVector};

use super::design::{DesignError, DesignModel, Penalties, Predicted};
use super::feedback::{Feedback, Measurement};
use super::lqg::model_error;
use crate::{Controller, PlantView};
use hisrl_envs::env::SuspensionEnv;

/// Mechanical-state measurement noise of the oracle, per natural state scale (1 mm, 1 cm/s)
/// [–]: 0.1 mm and 1 mm/s, a precise sensor (a judgement). Near-exact (1e-3), with every node's
/// pressure read, it chased the aliased fluid ringing: 0.49 against 0.39 m/s² on the seeds of
/// the module documentation.
const PLANT_NOISE: f64 = 0.1;

/// Road-height measurement noise of the oracle [m].
const HEIGHT_NOISE: f64 = 1e-5;

/// The H2 oracle.
#[derive(Clone, Debug)]
pub struct H2 {
    feedback: Feedback,
    x_eq: Vec<f64>,
    /// Scratch: the state about equilibrium.
    delta: DVector<f64>,
    n_q: usize,
    penalties: Penalties,
}

impl H2 {
    /// Designs `h2` for `env` with `penalties`.
    pub fn new(env: &SuspensionEnv, penalties: Penalties) -> Result<Self, DesignError> {
        let design = DesignModel::new(env)?;
        let gain = design.gain(&penalties)?;
        Self::from_design(env, &design, gain, penalties)
    }

    /// `h2` with a gain already designed on `design` (a sweep designs many on one model).
    pub fn from_design(
        env: &SuspensionEnv,
        design: &DesignModel,
        gain: DMatrix<f64>,
        penalties: Penalties,
    ) -> Result<Self, DesignError> {
        let (n, m) = (design.blocks.n, design.blocks.m);
        let model = crate::half_car(env, "h2")?.model();
        let nq = model.layout().n_q;
        let scales = model.error_scales();
        let rows = 2 * nq + 2;
        let mut c = DMatrix::<f64>::zeros(rows, m);
        let mut sigma = Vec::with_capacity(rows);
        for (i, s) in scales.iter().take(2 * nq).enumerate() {
            c[(i, i)] = 1.0;
            sigma.push(PLANT_NOISE * s);
        }
        for t in 0..2 {
            c.view_mut((rows - 2 + t, n), (1, design.blocks.nr))
                .copy_from(&design.road.height.row(t));
            sigma.push(HEIGHT_NOISE);
        }
        let measurement = Measurement {
            c,
            d: DMatrix::zeros(rows, 2),
            sigma,
        };
        Ok(Self {
            feedback: Feedback::new(design, gain, &measurement, &model_error(env)?)?,
            x_eq: model.equilibrium(),
            delta: DVector::zeros(n),
            n_q: nq,
            penalties,
        })
    }

    /// The same oracle (its estimator) with another gain, designed for `penalties`.
    pub fn with_gain(&self, gain: DMatrix<f64>, penalties: Penalties) -> Self {
        let mut out = self.clone();
        out.feedback.set_gain(gain);
        out.penalties = penalties;
        out
    }

    /// The penalties it was designed with.
    pub fn penalties(&self) -> Penalties {
        self.penalties
    }
}

impl H2 {
    /// The stationary response `design` (the model it was built on) predicts for it, its
    /// estimator included.
    pub fn predict(&self, design: &DesignModel) -> Result<Predicted, DesignError> {
        self.feedback.predict(design)
    }

    /// The prediction for another gain on the same estimator (the filter does not depend on
    /// the gain).
    pub fn predict_with(
        &self,
        design: &DesignModel,
        gain: &DMatrix<f64>,
    ) -> Result<Predicted, DesignError> {
        self.feedback.predict_with(design, gain)
    }
}

impl Controller for H2 {
    fn name(&self) -> String {
        "h2".into()
    }
    fn reset(&mut self) {
        self.feedback.reset();
    }
    fn act(&mut self, _obs: &[f32], plant: &PlantView, action: &mut [f32]) {
        let n = self.x_eq.len();
        for (i, x) in plant.state.iter().enumerate().take(n) {
            self.delta[i] = x - self.x_eq[i];
        }
        let (delta, road, nq2) = (&self.delta, plant.road, 2 * self.n_q);
        self.feedback
            .act(|r| if r < nq2 { delta[r] } else { road[r - nq2] }, action);
    }
    fn is_oracle(&self) -> bool {
        true
    }
}
