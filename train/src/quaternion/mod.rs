//! Quaternion layers: the Hamilton block weight, `QuaternionLinear`, the `QuaternionMlp` with
//! split activations, their Parcollet initialisation (`hisrl_envs::policy::initial_layers`), and export to / import from policy files.
pub use hamilton::{hamilton_weight, hamilton_weight_cat, selection_matrix};
pub use linear::QuaternionLinear;
pub use mlp::{QuaternionMlp, QuaternionMlpConfig};

mod hamilton;
mod linear;
mod mlp;
