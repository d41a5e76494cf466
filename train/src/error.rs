//! Why a training run stopped.
use hisrl_envs::env::EnvError;
use hisrl_envs::evaluate::EvaluateError;
use hisrl_envs::ConfigError;

use crate::checkpoint::CheckpointError;
use crate::logging::LogError;

/// Why a run stopped.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// Bad configuration.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A checkpoint could not be written or read.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    /// The scalar log could not be written.
    #[error(transparent)]
    Log(#[from] LogError),
    /// An environment refused an action (a trainer bug: actions are finite).
    #[error("environment {index} refused the action")]
    Env {
        /// Environment index.
        index: usize,
        /// Its complaint.
        #[source]
        source: EnvError,
    },
    /// Held-out evaluation failed.
    #[error(transparent)]
    Evaluate(#[from] EvaluateError),
}
