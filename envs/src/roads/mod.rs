//! Road excitation seen by the two contact points: the [`Road`] interface, streaming ISO 8608
//! random profiles, deterministic events, their sum, and the spectral estimates that verify
//! generated profiles.
pub use events::{EventRoad, EventShape, RoadEvent, Track};
pub use iso8608::{Coherence, Iso8608Class, Iso8608Config, Iso8608Road, RoadShaping, N0};

mod events;
mod iso8608;
pub mod spectrum;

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
    /// Heights and slopes of both tracks at position `x` [m] (`x` ≥ 0). Positions are not
    /// monotonic: within one step the full car samples its front axle, then its rear axle a
    /// wheelbase behind, and the observation samples the preview points ahead, so a
    /// streaming road keeps a window behind its furthest sample (and regenerates from its seed
    /// for anything older) and gives the same answer for a position whatever came before.
    fn sample(&mut self, x: f64) -> TrackSample;
}

/// A random profile (optional) with events added on top.
#[derive(Clone, Debug)]
pub struct CombinedRoad {
    /// The random part, `None` for a flat road.
    pub random: Option<Iso8608Road>,
    /// The events.
    pub events: EventRoad,
}

impl Road for CombinedRoad {
    fn sample(&mut self, x: f64) -> TrackSample {
        let mut s = self.events.sample(x);
        if let Some(r) = &mut self.random {
            let t = r.sample(x);
            for i in 0..2 {
                s.height[i] += t.height[i];
                s.slope[i] += t.slope[i];
            }
        }
        s
    }
}
