//! What a study can fail with.
use std::path::PathBuf;

use hisrl_envs::policy::PolicyError;
use hisrl_envs::runner::EvaluateError;
use hisrl_envs::ConfigError;

/// Why a study could not be run.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// An invalid env, override, controller name or road set (bad input).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A controller or study of the half car asked of a full car.
    #[error(transparent)]
    HalfCarOnly(#[from] hisrl_control::HalfCarOnly),
    /// A policy file that cannot be used (bad input).
    #[error(transparent)]
    Policy(#[from] PolicyError),
    /// A directory that holds no checkpoint (bad input).
    #[error("{path:?} is not a checkpoint: {reason}")]
    Checkpoint {
        /// The directory.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// An env asked for that is not the one a policy was trained on (bad input).
    #[error(
        "{policy:?} was trained on {trained}; the env asked for differs at {difference}. Drop \
         --env/--set to evaluate on its own env, or pass --allow-env-mismatch"
    )]
    EnvMismatch {
        /// The policy file.
        policy: PathBuf,
        /// Its pinned env id and overrides.
        trained: String,
        /// The first difference.
        difference: String,
    },
    /// A grid asked for on another env than its policies' own (bad input).
    #[error(
        "{policy:?} was trained on {trained}; the grid runs every controller on the env pinned \
         in the first policy, and {difference}: drop --env, or give policies of one env"
    )]
    GridEnv {
        /// The policy file.
        policy: PathBuf,
        /// Its pinned env id and overrides.
        trained: String,
        /// What differs.
        difference: String,
    },
    /// A controller that cannot run here (bad input).
    #[error("controller {name}: {reason}")]
    Controller {
        /// Its name as given.
        name: String,
        /// Why not.
        reason: String,
    },
    /// Two controllers of one study with the same report label (bad input).
    #[error(
        "two controllers are both reported as {label:?}: give the policy files different names"
    )]
    DuplicateLabel {
        /// The label.
        label: String,
    },
    /// The worker threads of a study could not be started.
    #[error("cannot start {threads} worker threads")]
    Threads {
        /// How many were asked for.
        threads: usize,
        /// The cause.
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
    /// A controller produced an action the environment refused.
    #[error(transparent)]
    Evaluate(EvaluateError),
}

impl From<EvaluateError> for StudyError {
    /// A bad road configuration is bad input; a refused action is the controller's failure.
    fn from(e: EvaluateError) -> Self {
        match e {
            EvaluateError::Config(c) => Self::Config(c),
            other => Self::Evaluate(other),
        }
    }
}

impl StudyError {
    /// Whether the caller's input is at fault (exit code 2 on the command line).
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, Self::Evaluate(_) | Self::Threads { .. })
    }
}
