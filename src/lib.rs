//! hisrl: the command-line tool's library side. Re-exports the environment, control, study and
//! training crates and owns the PNG plotting and the rendering of study reports.
pub use hisrl_control as control;
pub use hisrl_envs as envs;
pub use hisrl_study as study;
pub use hisrl_train as train;

pub mod plot;
pub mod render;
