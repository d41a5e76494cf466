//! hisrl-train: quaternion neural networks on burn (Flex CPU backend), their export to the
//! frozen policy files that `hisrl-envs` runs in the step loop, and the trainers (PPO and the
//! emulator trainer) with their logs and checkpoints, on any registered env, half car or full
//! car. This crate owns autodiff.
pub mod adam;
pub mod agent;
pub mod checkpoint;
pub mod config;
pub mod emulator;
mod error;
pub mod export;
pub mod logging;
pub mod ppo;
pub mod progress;
pub mod quaternion;
pub mod run;
pub mod run_lock;
pub mod stream_seeds;
pub mod validation;

pub use error::TrainError;
