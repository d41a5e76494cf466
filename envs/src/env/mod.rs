//! The Gymnasium-shaped environment: the [`Env`] contract, box spaces, the suspension
//! environment (half car or full car) and its observation layout, the registry of ids, the
//! vectorised environment, wrappers and the environment checker.
pub use check::{check_env, CheckError};
pub use config::{
    ActionConfig, ActionMode, EnvConfig, EpisodeConfig, ObservationConfig, ObservationMode,
    ObservationNoise, RandomBumps, RewardConfig, RoadKind, RoadSpec, ACCEL_BANDWIDTH,
    GYRO_BANDWIDTH, GYRO_DENSITY, PRESSURE_BANDWIDTH, TRAVEL_BANDWIDTH, TRAVEL_RESOLUTION,
};
pub use episode_draw::{EpisodeSpec, TRAINING_SEED_BIT};
pub use mirror::{mirror_of, Mirror, SignedPermutation};
pub use observation::OBS_BOUND;
pub use observation_layout::{
    GroupKind, ObservationEntry, ObservationGroup, ObservationLayout, Quantity, MPA_PER_PA,
};
pub use pinned::PinnedEnv;
pub use plant::{CarKind, Plant, PlantConfig, K_RY};
pub use randomize::{
    is_vg15_at_40c, vg15_at, EpisodeDraw, Randomization, PAYLOAD_MASS, PAYLOAD_ROLL_INERTIA,
    VG15_AT_40C,
};
pub use registry::{env_config, env_ids, make, parse_with_overrides};
pub use spaces::BoxSpace;
#[allow(deprecated)]
pub use suspension_env::HalfCarEnv;
pub use suspension_env::SuspensionEnv;
pub use vector::VecEnv;
pub use wrappers::{ClipAction, RunningMeanVar, TimeLimit};

mod actuator;
mod check;
mod config;
mod episode;
mod episode_draw;
mod frame_history;
mod mirror;
mod observation;
mod observation_layout;
mod pinned;
mod plant;
mod randomize;
mod registry;
mod reward;
mod sensor_filters;
mod spaces;
mod suspension_env;
mod vector;
mod wrappers;

use crate::corners::PerCorner;
use crate::metrics::Metrics;

/// The environment contract (Gymnasium's `Env`, allocation-free at its core).
///
/// `reset_into(Some(seed))` reseeds everything random; `reset_into(None)` continues the
/// stream. The same seed and actions give bit-identical trajectories.
pub trait Env {
    /// Observation bounds and shape.
    fn observation_space(&self) -> &BoxSpace;
    /// Action bounds: always `[-1, 1]^n`, scaled inside.
    fn action_space(&self) -> &BoxSpace;
    /// Starts an episode and writes its first observation into `obs`.
    fn reset_into(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Info;
    /// Advances one control step and writes the next observation into `obs`. NaN/inf or a
    /// wrong length is an error with the state untouched.
    fn step_into(&mut self, action: &[f32], obs: &mut [f32]) -> Result<Transition, EnvError>;

    /// The error [`Env::step_into`] would return for `action` now, without stepping
    /// (`Ok`: it would step): by default a wrong length, then the first NaN/inf entry. A
    /// batch is checked with it before any of its environments steps.
    fn check_action(&self, action: &[f32]) -> Result<(), EnvError> {
        let expected = self.action_space().dim();
        if action.len() != expected {
            return Err(EnvError::ActionLength {
                got: action.len(),
                expected,
            });
        }
        match action.iter().enumerate().find(|(_, a)| !a.is_finite()) {
            Some((index, &value)) => Err(EnvError::InvalidAction { index, value }),
            None => Ok(()),
        }
    }

    /// [`Env::reset_into`] returning a fresh observation vector.
    fn reset(&mut self, seed: Option<u64>) -> (Vec<f32>, Info) {
        let mut obs = vec![0.0; self.observation_space().dim()];
        let info = self.reset_into(seed, &mut obs);
        (obs, info)
    }

    /// [`Env::step_into`] returning a fresh observation vector.
    fn step(&mut self, action: &[f32]) -> Result<Step, EnvError> {
        let mut obs = vec![0.0; self.observation_space().dim()];
        let t = self.step_into(action, &mut obs)?;
        Ok(Step {
            obs,
            reward: t.reward,
            terminated: t.terminated,
            truncated: t.truncated,
            info: t.info,
        })
    }
}

/// What one step returns besides the observation.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    /// Reward of the step.
    pub reward: f64,
    /// The physical episode ended (travel limit, numerical failure: `info.reason`).
    pub terminated: bool,
    /// The time limit ended the episode.
    pub truncated: bool,
    /// Per-step signals and, at the end, the episode summary.
    pub info: Info,
}

/// One step with its observation.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Next observation.
    pub obs: Vec<f32>,
    /// Reward.
    pub reward: f64,
    /// Physical end.
    pub terminated: bool,
    /// Time limit.
    pub truncated: bool,
    /// Signals.
    pub info: Info,
}

/// Per-step physics signals and the end-of-episode summary.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Info {
    /// The step's rms Wk-weighted body heave acceleration [m/s²] (over the step, the square
    /// root of the mean of its square: what the reward squares).
    pub acc_w: f64,
    /// The step's rms We-weighted roll acceleration [rad/s²].
    pub roll_acc_w: f64,
    /// The step's rms We-weighted pitch acceleration [rad/s²] (0 on the half car).
    pub pitch_acc_w: f64,
    /// Strut travels [m], per corner (half car `[l, r]`, full car `[fl, fr, rl, rr]`).
    pub travel: PerCorner<f64>,
    /// Tyre loads [N], per corner.
    pub tyre_load: PerCorner<f64>,
    /// Whether each tyre touches the road.
    pub contact: PerCorner<bool>,
    /// Number of cavitated fluid nodes.
    pub cavitated_nodes: usize,
    /// Strut-cylinder chamber pressures relative to equilibrium [MPa], `[lower, upper]` per
    /// corner.
    pub corner_pressure: PerCorner<f64, 8>,
    /// Active forces applied [N], per corner.
    pub force: PerCorner<f64>,
    /// The action was outside `[-1, 1]` and was clipped.
    pub action_clipped: bool,
    /// Why the episode terminated, if it did.
    pub reason: Option<&'static str>,
    /// At the episode's end: return, length and metrics.
    pub episode: Option<EpisodeSummary>,
}

/// Summary of a finished episode.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeSummary {
    /// Sum of rewards.
    pub episode_return: f64,
    /// Steps taken.
    pub length: usize,
    /// The metrics of `docs/evaluation.md#metrics`.
    pub metrics: Metrics,
}

/// A rejected step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    /// An action entry that is NaN or infinite.
    #[error("action[{index}] is not finite: {value}")]
    InvalidAction {
        /// Entry index.
        index: usize,
        /// Its value.
        value: f32,
    },
    /// An action of the wrong length.
    #[error("action has length {got}, the action space has {expected}")]
    ActionLength {
        /// Received length.
        got: usize,
        /// Expected length.
        expected: usize,
    },
    /// A reset mask whose length is not the number of environments.
    #[error("reset_mask has length {got}, the vector env has {expected} environments")]
    MaskLength {
        /// Received length.
        got: usize,
        /// Number of environments.
        expected: usize,
    },
    /// A step after the episode ended, before a reset.
    #[error("the episode is over: call reset")]
    EpisodeOver,
}
