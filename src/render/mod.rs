//! Rendering study reports for people: markdown tables and PNG charts. The studies themselves
//! live in `hisrl-study`; these functions only format what they return.
pub mod compare;
pub mod eval;
pub mod grid;
pub mod paper;
pub mod pareto;
pub mod road;
pub mod simulate;
