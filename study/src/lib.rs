//! hisrl-study: the studies behind `hisrl compare`, `eval` and `grid` (on the half car and the
//! full car), the trainer's validation and the Python package's `hisrl.evaluate` /
//! `hisrl.compare` — one held-out episode runner, one bootstrap, one scenario catalogue and one
//! controller factory. No burn: the Python binding links it, and the command line only parses,
//! calls one of these and renders the result.
pub mod compare;
pub mod error;
pub mod eval;
pub mod factory;
pub mod fixed_scenarios;
pub mod grid;
pub mod held_out;
pub mod paper;
pub mod pareto;
pub mod score;
pub mod shipped;
pub mod simulate;
pub mod soak;
pub mod spectra;
pub mod stats;

pub use error::StudyError;
