//! Command-line interface: argument parsing (clap) and dispatch to one module per subcommand.
use std::path::PathBuf;

use clap::{Parser, Subcommand};
use hisrl::envs::{ConfigError, SimError};
use hisrl::plot::PlotError;

mod bench;
mod compare;
mod envs;
mod eval;
mod export;
mod frf;
mod full_car;
mod grid;
mod modes;
mod output;
mod paper;
mod road;
mod simulate;
mod soak;
mod train;

/// hisrl: roll-plane half car (and a 7-DOF full car) with a hydraulically interconnected
/// suspension (HIS).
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
    /// One scenario (diagonal articulation, bump, turn, fishhook, braking) on the full cars
    /// (7 DOF): a CSV per car, summary.json, PNGs of the lightest tyre, roll and pitch.
    FullCar(full_car::FullCarArgs),
    /// Generate and verify a two-track ISO 8608 road: profile.csv, psd.csv, PNGs.
    Road(road::RoadArgs),
    /// List the registered environments, or describe one.
    Envs(envs::EnvsArgs),
    /// Controllers on the same held-out roads and bump scenarios: compare.json, .md, PNGs.
    Compare(compare::CompareArgs),
    /// Every controller, designed at nominal, over speed × class and one-at-a-time off-nominal
    /// plants (payload, fluid temperature, actuator lag, sensor noise): grid.json, heat maps.
    Grid(grid::GridArgs),
    /// Train a controller (PPO by default): TensorBoard logs, checkpoints, final comparison.
    Train(train::TrainArgs),
    /// Evaluate a checkpoint or policy file against the uncontrolled suspension on held-out
    /// roads: eval.json.
    Eval(eval::EvalArgs),
    /// Export a policy file or checkpoint for deployment: an ONNX graph of its observation →
    /// action (and force) computation.
    Export(export::ExportArgs),
    /// The paper's study on his-paper and his-classic: passive vs HIS vs HIS + QNN (the paper's method) vs HIS + PPO, skyhook and H2 on its bumps and a random road, beside its numbers; which claims hold.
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
        Command::FullCar(a) => full_car::run(a),
        Command::Road(a) => road::run(a),
        Command::Envs(a) => envs::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Grid(a) => grid::run(a),
        Command::Train(a) => train::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Export(a) => export::run(a),
        Command::Paper(a) => paper::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Soak(a) => soak::run(a),
    }
}

impl From<hisrl::envs::physics::full_car::RunError> for CliError {
    fn from(e: hisrl::envs::physics::full_car::RunError) -> Self {
        use hisrl::envs::physics::full_car::RunError;
        match e {
            RunError::Config(e) => Self::Config(e),
            RunError::Sim(e) => Self::Sim(e),
        }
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
    /// A study could not be run (exit code 2 when the input is at fault).
    #[error(transparent)]
    Study(Box<hisrl::study::StudyError>),
    /// A policy file that cannot be used (exit code 2).
    #[error(transparent)]
    Policy(hisrl::envs::policy::PolicyError),
    /// A controller could not be run.
    #[error(transparent)]
    Evaluate(hisrl::envs::runner::EvaluateError),
    /// Training failed.
    #[error(transparent)]
    Train(Box<hisrl::train::TrainError>),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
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

impl From<hisrl::envs::runner::EvaluateError> for CliError {
    /// A bad road configuration is bad input; a refused action is the controller's failure.
    fn from(e: hisrl::envs::runner::EvaluateError) -> Self {
        match e {
            hisrl::envs::runner::EvaluateError::Config(c) => Self::Config(c),
            other => Self::Evaluate(other),
        }
    }
}

impl From<hisrl::study::StudyError> for CliError {
    /// Bad config and policy files keep their own variants (and messages).
    fn from(e: hisrl::study::StudyError) -> Self {
        match e {
            hisrl::study::StudyError::Config(c) => Self::Config(c),
            hisrl::study::StudyError::Policy(p) => Self::Policy(p),
            other => Self::Study(Box::new(other)),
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
            Self::Config(_) | Self::Policy(_) => 2,
            Self::Train(e) if e.is_bad_input() => 2,
            Self::Study(e) if e.is_bad_input() => 2,
            Self::Sim(SimError::NonFiniteInput { .. } | SimError::WrongLength { .. }) => 2,
            _ => 1,
        }
    }
}
