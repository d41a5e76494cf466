//! hisrl-envs: the suspension-control environments and everything they step — the roll-plane
//! half car and the 7-DOF full car with passive, anti-roll-bar and hydraulically interconnected
//! suspensions (`physics`), ISO 8608 roads, bumps and manoeuvres, the ISO 2631 metrics, the
//! Gymnasium-shaped env with its vector env and wrappers (`env`), the controller contract and
//! the frozen policies that run in the step loop (`policy`, with their ONNX export). No burn:
//! users step it from their own code; the designed controllers are in hisrl-control, the linear
//! algebra in hisrl-linalg.
// numeric kernels index several arrays in lockstep; iterator zips would obscure them
#![allow(clippy::needless_range_loop)]

pub mod controller;
pub mod corners;
pub mod env;
pub mod error;
pub mod iso2631;
pub mod limits;
pub mod manoeuvre;
pub mod metrics;
pub mod physics;
pub mod policy;
pub mod presets;
pub mod roads;
pub mod runner;
pub mod scenario;
pub mod seed_sets;

pub use error::{ConfigError, SimError};
