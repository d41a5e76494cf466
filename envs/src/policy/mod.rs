//! Frozen quaternion policies: the versioned policy file the trainers export, the plain-Rust
//! `QnnPolicy` that runs it in the step loop (f32, no allocation per action), the
//! mirror-symmetric, rest-offset mean action both it and the PPO loss evaluate, and its export
//! as an ONNX graph.
pub use error::PolicyError;
pub(crate) use file::fnv1a;
pub use file::{
    InitScheme, LayerFile, NormalizerFile, PolicyFile, PolicyMetadata, FORMAT, VERSION,
};
pub use init::{initial_layers, parcollet};
pub use onnx::{
    hamilton_matrix, ForceOutput, OnnxPolicy, ACTION, BATCH, FORCE, IR_VERSION, OBS, OPSET,
};
pub use qnn::QnnPolicy;
pub use symmetry::{image_matrix, network_rows, symmetrize};

mod error;
mod file;
mod init;
pub mod onnx;
mod qnn;
mod symmetry;
mod validate;
