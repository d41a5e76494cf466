//! Frozen quaternion policies: the versioned policy file the trainers export, and the
//! plain-Rust `QnnPolicy` that runs it in the step loop (f32, no allocation per action), and
//! the mirror-symmetric, rest-offset mean action both it and the PPO loss evaluate.
pub(crate) use file::fnv1a;
pub use file::{
    InitScheme, LayerFile, NormalizerFile, PolicyError, PolicyFile, PolicyMetadata, FORMAT, VERSION,
};
pub use init::{initial_layers, parcollet};
pub use qnn::QnnPolicy;
pub use symmetry::{image_matrix, network_rows, symmetrize};

mod file;
mod init;
mod qnn;
mod symmetry;
