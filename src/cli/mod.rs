//! Command-line interface: argument parsing (clap) and dispatch to one module per subcommand.
use std::path::PathBuf;

use clap::{Parser, Subcommand};
use hisrl::envs::{ConfigError, SimError};
use hisrl::plot::PlotError;

mod bench;
mod compare;
mod controllers;
mod envs;
mod eval;
mod frf;
mod modes;
mod output;
mod paper;
mod paper_sensitivity;
mod road;
mod simulate;
mod soak;
mod stats;
mod train;

/// hisrl: roll-plane half car with a hydraulically interconnected suspension (HIS).
#[derive(Debug, Parser)]
#[command(name = "hisrl", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// One run of a suspension over a road scenario: trajectory.csv, summary.json, PNG plots.
    Simulate(simulate::SimulateArgs),
    /// Modes of the linear model: natural frequency, damping ratio, dominant DOF.
    Modes(modes::ModesArgs),
    /// Frequency responses of body heave, roll and wheel heave to road input: frf.csv, PNGs.
    Frf(frf::FrfArgs),
    /// Generate and verify a two-track ISO 8608 road: profile.csv, psd.csv, PNGs.
    Road(road::RoadArgs),
    /// List the registered environments, or describe one.
    Envs(envs::EnvsArgs),
    /// Controllers on the same held-out roads and bump scenarios: compare.json, .md, PNGs.
    Compare(compare::CompareArgs),
    /// Train a controller (PPO by default): TensorBoard logs, checkpoints, final comparison.
    Train(train::TrainArgs),
    /// Evaluate a checkpoint or policy file against passive on held-out roads: eval.json.
    Eval(eval::EvalArgs),
    /// The paper's study: passive vs HIS vs HIS + QNN (the paper's objective) vs HIS + PPO on its bumps and a random road, beside its numbers.
    Paper(paper::PaperArgs),
    /// Throughput figures of the environment, the policy and training on this machine.
    Bench(bench::BenchArgs),
    /// Every env stepped for a bounded number of steps over classes A–H, 0–40 m/s, manoeuvres
    /// and random/extreme actions: panics, non-finite values, episode ends by reason.
    Soak(soak::SoakArgs),
}

/// Dispatches the parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Frf(a) => frf::run(a),
        Command::Road(a) => road::run(a),
        Command::Envs(a) => envs::run(a),
        Command::Compare(a) => compare::run(a).map(|_| ()),
        Command::Train(a) => train::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Paper(a) => paper::run_paper(a),
        Command::Bench(a) => bench::run(a),
        Command::Soak(a) => soak::run(a),
    }
}

/// Everything a subcommand can fail with.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// An invalid preset, config or argument value (exit code 2).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The simulation failed.
    #[error("simulation failed")]
    Sim(#[from] SimError),
    /// A file or directory could not be written.
    #[error("cannot write {path:?}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O cause.
        #[source]
        source: std::io::Error,
    },
    /// A CSV file could not be written.
    #[error("cannot write {path:?}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// The CSV cause.
        #[source]
        source: csv::Error,
    },
    /// A fresh run whose name is taken (exit code 2).
    #[error(
        "run {name:?} already exists in {dir:?}: continue it with `--resume {checkpoints:?}`, \
         replace it with `--force`, or name a new one with `--set name=<other>`"
    )]
    RunExists {
        /// The run name.
        name: String,
        /// Its existing directory.
        dir: PathBuf,
        /// Its checkpoint directory (what `--resume` takes).
        checkpoints: PathBuf,
    },
    /// An env asked for that is not the one a policy was trained on (exit code 2).
    #[error(
        "{policy:?} was trained on {trained}; the env asked for differs at {difference}. Drop \
         --env/--set to evaluate on its own env, or pass --allow-env-mismatch"
    )]
    EnvMismatch {
        /// The policy file.
        policy: PathBuf,
        /// Its pinned env id and overrides.
        trained: String,
        /// The first difference.
        difference: String,
    },
    /// A policy file that cannot be used (exit code 2).
    #[error(transparent)]
    Policy(hisrl::envs::policy::PolicyError),
    /// A controller could not be run.
    #[error(transparent)]
    Evaluate(hisrl::envs::evaluate::EvaluateError),
    /// A checkpoint that cannot be read (exit code 2).
    #[error(transparent)]
    Checkpoint(hisrl::train::checkpoint::CheckpointError),
    /// Training failed.
    #[error(transparent)]
    Train(Box<hisrl::train::TrainError>),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// Another process trains this run, or its lock cannot be taken (exit code 2 when busy).
    #[error(transparent)]
    Lock(#[from] hisrl::train::run_lock::LockError),
    /// A soak saw panics or non-finite values (exit code 1).
    #[error("the soak saw {failures} panics or non-finite values")]
    SoakFailed {
        /// Panics plus non-finite steps, over all environments.
        failures: usize,
    },
    /// JSON could not be produced.
    #[error("cannot serialise {what} as JSON")]
    Json {
        /// What was being written.
        what: &'static str,
        /// The serde cause.
        #[source]
        source: serde_json::Error,
    },
}

impl From<hisrl::envs::evaluate::EvaluateError> for CliError {
    /// A bad road configuration is bad input; a refused action is the controller's failure.
    fn from(e: hisrl::envs::evaluate::EvaluateError) -> Self {
        match e {
            hisrl::envs::evaluate::EvaluateError::Config(c) => Self::Config(c),
            other => Self::Evaluate(other),
        }
    }
}

impl From<hisrl::train::TrainError> for CliError {
    fn from(e: hisrl::train::TrainError) -> Self {
        Self::Train(Box::new(e))
    }
}

impl CliError {
    /// Process exit code: 2 for bad input, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Config(_)
            | Self::Policy(_)
            | Self::Checkpoint(_)
            | Self::RunExists { .. }
            | Self::EnvMismatch { .. }
            | Self::Lock(hisrl::train::run_lock::LockError::Busy { .. }) => 2,
            Self::Train(e)
                if matches!(
                    **e,
                    hisrl::train::TrainError::Config(_)
                        | hisrl::train::TrainError::Checkpoint(
                            hisrl::train::checkpoint::CheckpointError::Invalid { .. },
                        )
                ) =>
            {
                2
            }
            Self::Sim(SimError::NonFiniteInput { .. } | SimError::WrongLength { .. }) => 2,
            _ => 1,
        }
    }
}
