//! The metrics of `docs/evaluation.md#metrics`, accumulated step by step from
//! [`crate::physics::Signals`]: ISO 2631-1 weighted comfort figures (Wk, We, VDV, independent
//! of the control rate), peaks and RMS
//! values, dynamic tyre load, contact loss and cavitation shares, pressure extremes and actuator
//! energy; under lateral load the steady and peak roll, the peak roll rate and the load transfer
//! ratio; from the commanded actions, the CAPS smoothness score. [`Metric`] names each one.
pub use accumulator::{MetricsAccumulator, RideSample, StepSignals, CHATTER_HZ};
pub use metric::Metric;
pub use smoothness::smoothness;
pub use summary::Metrics;
pub use weighting::{BodyRates, BodyWeighting, Weighted, WEIGHTING_RATE_HZ};

mod accumulator;
mod metric;
mod smoothness;
mod summary;
mod weighting;
