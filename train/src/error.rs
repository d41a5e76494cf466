//! Why a training run stopped.
use std::path::PathBuf;

use hisrl_envs::env::EnvError;
use hisrl_envs::policy::PolicyError;
use hisrl_envs::runner::EvaluateError;
use hisrl_envs::ConfigError;

use crate::checkpoint::CheckpointError;
use crate::logging::LogError;
use crate::run_lock::LockError;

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
    /// The checkpoint to resume from cannot be read (missing, damaged, not a run).
    #[error("cannot resume")]
    Resume(#[source] CheckpointError),
    /// A fresh run whose name is taken.
    #[error(
        "run {name:?} already exists in {dir:?}: continue it with `--resume {checkpoints:?}`, \
         replace it with `--force`, or name a new one with `--set name=<other>`"
    )]
    RunExists {
        /// The run name.
        name: String,
        /// Its existing directory.
        dir: PathBuf,
        /// Its checkpoint directory (what `--resume` takes).
        checkpoints: PathBuf,
    },
    /// Another process trains this run, or its lock cannot be taken.
    #[error(transparent)]
    Lock(#[from] LockError),
    /// The final policy could not be written.
    #[error(transparent)]
    Policy(#[from] PolicyError),
    /// A previous run could not be deleted.
    #[error("cannot delete {path:?}")]
    Io {
        /// The directory.
        path: PathBuf,
        /// The I/O cause.
        #[source]
        source: std::io::Error,
    },
}

impl TrainError {
    /// Whether the caller's input is at fault (exit code 2 on the command line): a bad
    /// config, a checkpoint to resume that cannot be read, a checkpoint that does not fit the
    /// run, a taken run name, a run in use.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            Self::Config(_)
                | Self::Resume(_)
                | Self::Checkpoint(CheckpointError::Invalid { .. })
                | Self::RunExists { .. }
                | Self::Lock(LockError::Busy { .. })
        )
    }
}
