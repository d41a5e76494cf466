//! hisrl: the command-line tool's library side. Re-exports the environment crate and owns the
//! output writers (CSV, JSON) and PNG plotting shared by the subcommands.
pub use hisrl_envs as envs;
pub use hisrl_train as train;

pub mod plot;
