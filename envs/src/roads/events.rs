//! Deterministic road events: half-sine (half-cosine) bumps `h(x) = H/2 (1 − cos(2π (x − x₀)/L))`
//! for `x₀ ≤ x ≤ x₀ + L` on the left, right or both tracks of an otherwise flat road.
use std::f64::consts::PI;

use super::{Road, TrackSample};

/// Which track(s) an event is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Track {
    /// Left wheel path only.
    Left,
    /// Right wheel path only.
    Right,
    /// Both wheel paths (identical inputs).
    Both,
}

impl Track {
    fn hits(self, side: usize) -> bool {
        matches!(
            (self, side),
            (Track::Both, _) | (Track::Left, 0) | (Track::Right, 1)
        )
    }
}

/// The shape of a road event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EventShape {
    /// Half-sine bump of height `height` [m] (negative for a dip) over `length` [m].
    HalfSine {
        /// Peak height [m].
        height: f64,
        /// Length along the road [m].
        length: f64,
    },
}

/// One event at a longitudinal position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadEvent {
    /// Where the event starts [m].
    pub start: f64,
    /// Its shape.
    pub shape: EventShape,
    /// The track(s) it is on.
    pub track: Track,
}

impl RoadEvent {
    /// Height [m] and slope [m/m] of the event at `x`.
    fn at(&self, x: f64) -> (f64, f64) {
        match self.shape {
            EventShape::HalfSine { height, length } => {
                let u = x - self.start;
                if (0.0..=length).contains(&u) {
                    let w = 2.0 * PI / length;
                    (
                        0.5 * height * (1.0 - (w * u).cos()),
                        0.5 * height * w * (w * u).sin(),
                    )
                } else {
                    (0.0, 0.0)
                }
            }
        }
    }
}

/// A flat road carrying a list of events (none = flat).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventRoad {
    /// The events, summed where they overlap.
    pub events: Vec<RoadEvent>,
}

impl Road for EventRoad {
    fn sample(&mut self, x: f64) -> TrackSample {
        let mut s = TrackSample::default();
        for e in &self.events {
            let (h, slope) = e.at(x);
            for side in 0..2 {
                if e.track.hits(side) {
                    s.height[side] += h;
                    s.slope[side] += slope;
                }
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_sine_bump_peaks_mid_length_on_its_track_only() {
        let mut road = EventRoad {
            events: vec![RoadEvent {
                start: 10.0,
                shape: EventShape::HalfSine {
                    height: 0.1,
                    length: 1.0,
                },
                track: Track::Right,
            }],
        };
        let mid = road.sample(10.5);
        assert!((mid.height[1] - 0.1).abs() < 1e-15);
        assert_eq!(mid.height[0], 0.0);
        assert_eq!(road.sample(9.99).height, [0.0, 0.0]);
        assert_eq!(road.sample(11.01).height, [0.0, 0.0]);
    }

    #[test]
    fn slope_is_the_derivative_of_height() {
        let mut road = EventRoad {
            events: vec![RoadEvent {
                start: 0.0,
                shape: EventShape::HalfSine {
                    height: 0.1,
                    length: 1.0,
                },
                track: Track::Both,
            }],
        };
        for x in [0.1, 0.3, 0.77] {
            let h = 1e-6;
            let d = (road.sample(x + h).height[0] - road.sample(x - h).height[0]) / (2.0 * h);
            // central difference error ~ h² |h'''| ≈ 1e-12·25: 1e-8 is ample
            assert!((d - road.sample(x).slope[0]).abs() < 1e-8);
        }
    }
}
