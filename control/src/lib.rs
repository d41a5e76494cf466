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
use hisrl_envs::env::{CarKind, Quantity, SuspensionEnv};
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
    env: &'a SuspensionEnv,
    controller: &'static str,
) -> Result<&'a Simulator, HalfCarOnly> {
    env.simulator().ok_or_else(|| HalfCarOnly {
        controller,
        env: env.config().id.clone(),
    })
}

/// Body-corner and wheel absolute vertical velocities `(ż_i, ẋ_ui)` [m/s] from an
/// observation, per corner, read at the entries the env's [`ObservationLayout`] gives:
/// `ż_i = ż + y_i θ̇ [+ x_i φ̇]` (roll + right side up, the full car's pitch + nose up) and the
/// wheel's either observed (the full state) or the corner's plus the strut's compression
/// rate.
#[derive(Clone, Debug)]
pub(crate) struct CornerVelocities {
    /// Entries of ż and θ̇.
    heave_rate: usize,
    roll_rate: usize,
    /// Entry of φ̇ (the full car).
    pitch_rate: Option<usize>,
    /// Corner positions `(x_i, y_i)` [m] from the centre of gravity, x forward, y right.
    positions: PerCorner<(f64, f64)>,
    /// Entries of each wheel's velocity: the strut's compression rate ṡ_i, added to the
    /// body corner's (`relative`), or ẋ_ui itself.
    wheel: PerCorner<usize>,
    relative: bool,
}

impl CornerVelocities {
    /// The reader of `env`'s observation layout.
    pub fn new(env: &SuspensionEnv) -> Self {
        let layout = env.observation_layout();
        let at = |q: Quantity, corner: Option<usize>| {
            layout
                .find(q, corner)
                .map(|(i, _)| i)
                .unwrap_or_else(|| unreachable!("every layout observes {q:?} at {corner:?}"))
        };
        let positions: Vec<(f64, f64)> = match env.plant().full_car() {
            Some(full) => full.model().vehicle().corner_positions().to_vec(),
            None => {
                let [ll, lr] = env.plant().half_tracks();
                vec![(0.0, -ll), (0.0, lr)]
            }
        };
        // the full state observes the wheels, the sensors their struts
        let relative = layout.find(Quantity::WheelRate, Some(0)).is_none();
        let mut wheel = PerCorner::zeros(positions.len());
        for (c, w) in wheel.iter_mut().enumerate() {
            let q = if relative {
                Quantity::TravelRate
            } else {
                Quantity::WheelRate
            };
            *w = at(q, Some(c));
        }
        Self {
            heave_rate: at(Quantity::HeaveRate, None),
            roll_rate: at(Quantity::RollRate, None),
            pitch_rate: (env.kind() == CarKind::FullCar).then(|| at(Quantity::PitchRate, None)),
            positions: PerCorner::from_slice(&positions),
            wheel,
            relative,
        }
    }

    /// `(body, wheel)`: half car `[l, r]`, full car `[fl, fr, rl, rr]`.
    pub fn read(&self, obs: &[f32]) -> (PerCorner<f64>, PerCorner<f64>) {
        let o = |i: usize| f64::from(obs[i]);
        let n = self.positions.len();
        let (mut body, mut wheel) = (PerCorner::zeros(n), PerCorner::zeros(n));
        for (i, &(x, y)) in self.positions.iter().enumerate() {
            body[i] = o(self.heave_rate) + y * o(self.roll_rate);
            if let Some(p) = self.pitch_rate {
                body[i] += x * o(p);
            }
            wheel[i] = if self.relative {
                body[i] + o(self.wheel[i])
            } else {
                o(self.wheel[i])
            };
        }
        (body, wheel)
    }
}
