//! Road excitation seen by the two contact points: the [`Road`] interface and deterministic
//! event roads (flat, half-sine bumps on the left, right or both tracks).
pub use events::{EventRoad, EventShape, RoadEvent, Track};

mod events;

/// Heights and slopes of both tracks at one longitudinal position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackSample {
    /// Road heights (left, right) [m].
    pub height: [f64; 2],
    /// Spatial slopes `dz/dx` (left, right) [m/m].
    pub slope: [f64; 2],
}

/// A two-track road profile as a function of the longitudinal position `x` [m].
///
/// Implementations are deterministic in `x` (for a given seed): the same road for every speed,
/// time step and policy. `&mut self` lets streaming generators advance their buffers.
pub trait Road {
    /// Heights and slopes of both tracks at position `x` [m] (`x` ≥ 0, non-decreasing in
    /// normal use).
    fn sample(&mut self, x: f64) -> TrackSample;
}
