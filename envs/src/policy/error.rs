//! [`PolicyError`]: why a policy file cannot be read, used or written.
use std::path::PathBuf;

use super::{FORMAT, VERSION};

/// A policy file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    /// The file cannot be read.
    #[error("cannot read policy {path:?}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O cause.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid policy JSON (corrupt, truncated, wrong fields).
    #[error("policy {path:?} is not a valid policy file")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The JSON cause.
        #[source]
        source: serde_json::Error,
    },
    /// Another format or a newer version.
    #[error("policy {path:?}: format {format:?} version {version} (this build reads {FORMAT:?} version {VERSION})")]
    Version {
        /// The file.
        path: PathBuf,
        /// Its format tag.
        format: String,
        /// Its version.
        version: u32,
    },
    /// A tensor of the wrong shape, or inconsistent layer widths.
    #[error("policy {path:?}: {what}")]
    Shape {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the layer and tensor.
        what: String,
    },
    /// NaN or infinite weights.
    #[error("policy {path:?}: layer {layer} tensor `{tensor}` holds a non-finite value")]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// Layer index.
        layer: usize,
        /// Tensor name.
        tensor: &'static str,
    },
    /// The policy was trained for another environment layout.
    #[error(
        "policy {path:?} was trained on {policy_env}; this environment is {env}: {difference}"
    )]
    EnvMismatch {
        /// The file.
        path: PathBuf,
        /// Env id in the file.
        policy_env: String,
        /// The environment's id.
        env: String,
        /// The first difference, in words: the observation or action sizes, or the first
        /// observation entry that differs.
        difference: String,
    },
    /// The file cannot be written.
    #[error("cannot write policy {path:?}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O cause.
        #[source]
        source: std::io::Error,
    },
}
