//! Controllers: classical baselines (uncontrolled, skyhook, groundhook), the LQR oracle, the
//! optimal ISO-weighted references (`h2`, `lqg`), and the
//! trait every controller, learned or not, implements.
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

use crate::corners::PerCorner;
use crate::env::{HalfCarEnv, ObservationMode};
use crate::physics::Simulator;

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

/// What a controller may read besides the observation: the true plant (oracles only).
#[derive(Clone, Copy, Debug)]
pub struct PlantView<'a> {
    /// The simulator state (layout of `HalfCarModel::layout`).
    pub state: &'a [f64],
    /// Road heights under the wheels [m], per corner (half car `[l, r]`, full car
    /// `[fl, fr, rl, rr]`); empty when not given (learned controllers do not read it; an
    /// oracle then takes the road as level).
    pub road: PerCorner<f64>,
}

/// A controller: observation (and, for oracles, the plant) in, action in `[-1, 1]^n` out.
pub trait Controller: Send {
    /// Name in reports (`uncontrolled`, `skyhook`, …).
    fn name(&self) -> String;
    /// Clears internal state at the start of an episode.
    fn reset(&mut self);
    /// Writes the action for observation `obs`.
    fn act(&mut self, obs: &[f32], plant: &PlantView, action: &mut [f32]);
    /// Whether it reads the true state (reports label oracles).
    fn is_oracle(&self) -> bool {
        false
    }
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
