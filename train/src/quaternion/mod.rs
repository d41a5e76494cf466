//! Quaternion layers: the Hamilton block weight, `QuaternionLinear`, the `QuaternionMlp` with
//! split activations, their Parcollet initialisation, and export to / import from policy files.
pub use hamilton::{hamilton_weight, hamilton_weight_cat, selection_matrix};
pub use linear::{QuaternionLinear, QuaternionLinearConfig};
pub use mlp::{QuaternionMlp, QuaternionMlpConfig};

mod hamilton;
mod init;
mod linear;
mod mlp;
