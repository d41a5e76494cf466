//! Optimal linear controllers on the ISO-weighted design model: `h2`, the full-state
//! H2-optimal feedback (an oracle), and `lqg`, the same gain on a Kalman estimate from the
//! policy's own observation.
pub use design::{DesignError, DesignModel, Penalties, Predicted};
pub use envelope::{Envelope, EnvelopePoint, FORCE_PENALTY, TYRE_CAP, TYRE_PENALTIES};
pub use h2::H2;
pub use lqg::{Lqg, SensorNoise};

mod design;
mod envelope;
mod feedback;
mod h2;
mod kalman;
mod lqg;
