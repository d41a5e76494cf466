//! hisrl-linalg: the linear-system base that the physics and the controllers share: state-space
//! models and their series connection, zero-order-hold sampling with Van Loan's noise integral,
//! the discrete Riccati and Lyapunov equations and the LQ gain, eigenvalues and the spectral
//! radius. It depends on nalgebra only.
// numeric kernels index several arrays in lockstep; iterator zips would obscure them
#![allow(clippy::needless_range_loop)]

pub use eigen::{eigenvalues, spectral_radius};
pub use riccati::{dare, dlyap, lq_gain, RiccatiError};
pub use sampling::{sample, Sampled};
pub use state_space::StateSpace;

mod eigen;
mod riccati;
mod sampling;
mod state_space;
