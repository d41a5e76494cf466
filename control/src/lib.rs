//! hisrl-control: the controllers designed rather than learned, on the environments of
//! hisrl-envs: the classical baselines (uncontrolled, skyhook, groundhook), the LQR oracles of
//! the half and the full car, and the optimal ISO-weighted references of the half car (`h2`,
//! `lqg`: design model, Kalman filter, the LQ performance envelope). They implement
//! [`hisrl_envs::controller::Controller`]; the linear algebra is hisrl-linalg's.
// numeric kernels index several arrays in lockstep; iterator zips would obscure them
#![allow(clippy::needless_range_loop)]

pub use hisrl_envs::controller::{Controller, PlantView};

pub use baselines::{Groundhook, Skyhook, Uncontrolled};
pub use lqr::{Lqr, LqrError};
pub use optimal::{
    DesignError, DesignModel, Envelope, EnvelopePoint, Lqg, Penalties, Predicted, SensorNoise,
    FORCE_PENALTY, H2, TYRE_CAP, TYRE_PENALTIES,
};

mod baselines;
mod lqr;
mod lqr_full_car;
mod optimal;

use hisrl_envs::corners::PerCorner;
use hisrl_envs::env::{HalfCarEnv, ObservationMode};
use hisrl_envs::physics::Simulator;

/// A controller or study built on the roll-plane half car, asked of an environment running the
/// full car.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{controller} is built for the roll-plane half car; {env} runs the full car")]
pub struct HalfCarOnly {
    /// The controller or study.
    pub controller: &'static str,
    /// The environment id.
    pub env: String,
}

/// The half car's simulator of `env`, or the error that `controller` needs one.
pub(crate) fn half_car<'a>(
    env: &'a HalfCarEnv,
    controller: &'static str,
) -> Result<&'a Simulator, HalfCarOnly> {
    env.simulator().ok_or_else(|| HalfCarOnly {
        controller,
        env: env.config().id.clone(),
    })
}

/// Body-corner and wheel absolute vertical velocities `(ż_i, ẋ_ui)` [m/s] from an
/// observation of `env`'s layout, per corner.
#[derive(Clone, Copy, Debug)]
pub(crate) enum CornerVelocities {
    /// The half car: its observation mode and half tracks `[left, right]` [m].
    Half {
        mode: ObservationMode,
        half_track: [f64; 2],
    },
    /// The full car (sensors observation): corner positions `(x_i, y_i)` [m] from the centre
    /// of gravity, x forward, y right.
    Full { positions: [(f64, f64); 4] },
}

impl CornerVelocities {
    pub fn new(env: &HalfCarEnv) -> Self {
        if let Some(full) = env.plant().full_car() {
            return Self::Full {
                positions: full.model().vehicle().corner_positions(),
            };
        }
        let [ll, lr] = env.plant().half_tracks();
        Self::Half {
            mode: env.config().observation.mode,
            half_track: [ll, lr],
        }
    }

    /// `(body, wheel)`: half car `[l, r]`, full car `[fl, fr, rl, rr]`.
    pub fn read(&self, obs: &[f32]) -> (PerCorner<f64>, PerCorner<f64>) {
        let o = |i: usize| f64::from(obs[i]);
        match *self {
            Self::Half { mode, half_track } => {
                let [ll, lr] = half_track;
                let (body, wheel) = match mode {
                    ObservationMode::Sensors => {
                        let body = [o(2) - ll * o(3), o(2) + lr * o(3)];
                        (body, [body[0] + o(5), body[1] + o(9)])
                    }
                    ObservationMode::FullState => {
                        ([o(4) - ll * o(5), o(4) + lr * o(5)], [o(6), o(7)])
                    }
                };
                (PerCorner::from_slice(&body), PerCorner::from_slice(&wheel))
            }
            Self::Full { positions } => {
                // ż_i = ż + y_i θ̇ + x_i φ̇ (roll + right side up, pitch + nose up); the wheel's
                // is the corner's plus the strut's compression rate
                let (mut body, mut wheel) = (PerCorner::zeros(4), PerCorner::zeros(4));
                for (i, (x, y)) in positions.iter().enumerate() {
                    body[i] = o(3) + y * o(4) + x * o(5);
                    wheel[i] = body[i] + o(8 + 4 * i + 1);
                }
                (body, wheel)
            }
        }
    }
}
