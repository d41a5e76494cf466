//! hisrl-envs: the roll-plane half car with passive and hydraulically interconnected
//! suspensions, its road inputs and metrics. No burn dependency: this crate is the fast,
//! dependency-light part that users step from their own code.
// numeric kernels index several arrays in lockstep; iterator zips would obscure them
#![allow(clippy::needless_range_loop)]

pub mod controllers;
pub mod corners;
pub mod env;
pub mod error;
pub mod evaluate;
pub mod iso2631;
pub mod limits;
pub mod linear_system;
pub mod manoeuvre;
pub mod metrics;
pub mod physics;
pub mod policy;
pub mod presets;
pub mod roads;
pub mod scenario;

pub use error::{ConfigError, SimError};
