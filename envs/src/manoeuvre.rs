//! Driver manoeuvres as a lateral-acceleration history `a_y(t)` on a flat road: a steady
//! `cornering` turn and the NHTSA `fishhook`. The roll-plane model has no yaw or lateral
//! dynamics, so the steering history is applied as lateral acceleration directly (the linear
//! range of the tyres, lag ignored: a judgement that makes peaks slightly sharper than on a
//! real vehicle).
use serde::{Deserialize, Serialize};

use crate::error::{non_negative, ConfigError};

/// Standard gravity [m/s²], the unit in which manoeuvres are stated.
pub const G: f64 = 9.80665;

/// Which manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ManoeuvreKind {
    /// A ramp to a steady right-hand turn (`a_y > 0`), then held.
    Cornering,
    /// NHTSA fishhook (Fishhook Maneuver Test Procedure, NCAP): steer left at 720 °/s to 6.5×
    /// the 0.3 g angle, dwell 250 ms, steer right at 720 °/s to the opposite angle, hold 3 s,
    /// return. With a 0.3 g handwheel angle of ~25° the ramps take 0.23 s (one side) and 0.45 s
    /// (reversal).
    Fishhook,
}

impl ManoeuvreKind {
    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cornering => "cornering",
            Self::Fishhook => "fishhook",
        }
    }

    /// Default peak |a_y| [g]: 0.4 g for the steady turn (the cornering test point), 0.6 g for
    /// the fishhook (judgement: NHTSA runs it up to two-wheel lift, ~0.7-0.9 g for cars; 0.6 g
    /// keeps this tyre model, which has no grip limit, in its linear range).
    pub const fn default_peak_g(self) -> f64 {
        match self {
            Self::Cornering => 0.4,
            Self::Fishhook => 0.6,
        }
    }

    /// Default run length [s] from a start at 0.5 s: 3 s held after the 1 s ramp; the whole
    /// fishhook (4.16 s) and 1.3 s after it.
    pub const fn default_duration(self) -> f64 {
        match self {
            Self::Cornering => 4.0,
            Self::Fishhook => 6.0,
        }
    }
}

/// One manoeuvre: its kind, peak lateral acceleration and start.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manoeuvre {
    /// Kind.
    pub kind: ManoeuvreKind,
    /// Peak |a_y| [m/s²] (cornering default 0.4 g).
    pub peak: f64,
    /// Start of the first ramp [s].
    pub start_time: f64,
    /// The mirror image: every `a_y` negated (a turn the other way).
    #[serde(default)]
    pub mirrored: bool,
}

/// Cornering entry: 1 s from straight to the steady turn (judgement, 0.5–2 s).
const CORNERING_RAMP: f64 = 1.0;
/// Fishhook timing [s]: first ramp, dwell, reversal, hold, return (see [`ManoeuvreKind`]).
const FISHHOOK: [f64; 5] = [0.23, 0.25, 0.45, 3.0, 0.23];

impl Manoeuvre {
    /// A manoeuvre of `kind` with peak `peak_g` [g] starting at `start_time` [s].
    pub fn new(kind: ManoeuvreKind, peak_g: f64, start_time: f64) -> Self {
        Self {
            kind,
            peak: peak_g * G,
            start_time,
            mirrored: false,
        }
    }

    /// The same manoeuvre the other way round (left for right).
    pub fn mirror(self) -> Self {
        Self {
            mirrored: !self.mirrored,
            ..self
        }
    }

    /// Checks the fields (peaks up to 1.5 g: beyond tyre grip).
    pub fn validate(&self) -> Result<(), ConfigError> {
        non_negative("start_time", self.start_time)?;
        if !(0.0..=1.5 * G).contains(&self.peak) {
            return Err(ConfigError::OutOfRange {
                field: "lateral_g".into(),
                value: self.peak / G,
                accepted: "0 to 1.5 g",
            });
        }
        Ok(())
    }

    /// Time at which the manoeuvre is over and held (cornering) or back to straight [s].
    pub fn end_time(&self) -> f64 {
        self.start_time
            + match self.kind {
                ManoeuvreKind::Cornering => CORNERING_RAMP,
                ManoeuvreKind::Fishhook => FISHHOOK.iter().sum(),
            }
    }

    /// Lateral acceleration `a_y` [m/s²] at time `t` [s], + towards the right (negated when
    /// mirrored).
    pub fn lateral_acc(&self, t: f64) -> f64 {
        let tau = t - self.start_time;
        if tau <= 0.0 {
            return 0.0;
        }
        let a = if self.mirrored { -self.peak } else { self.peak };
        match self.kind {
            ManoeuvreKind::Cornering => a * (tau / CORNERING_RAMP).min(1.0),
            ManoeuvreKind::Fishhook => {
                let [up, dwell, reverse, hold, back] = FISHHOOK;
                // breakpoints (time since start, a_y): left first, then right
                let points = [
                    (0.0, 0.0),
                    (up, -a),
                    (up + dwell, -a),
                    (up + dwell + reverse, a),
                    (up + dwell + reverse + hold, a),
                    (up + dwell + reverse + hold + back, 0.0),
                ];
                for w in points.windows(2) {
                    let ((t0, a0), (t1, a1)) = (w[0], w[1]);
                    if tau <= t1 {
                        return a0 + (a1 - a0) * (tau - t0) / (t1 - t0);
                    }
                }
                0.0
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cornering_ramps_to_its_peak_and_holds() {
        let m = Manoeuvre::new(ManoeuvreKind::Cornering, 0.4, 0.5);
        assert_eq!(m.lateral_acc(0.4), 0.0);
        assert!((m.lateral_acc(1.0) - 0.2 * G).abs() < 1e-12);
        assert_eq!(m.lateral_acc(1.5), 0.4 * G);
        assert_eq!(m.lateral_acc(10.0), 0.4 * G);
    }

    #[test]
    fn the_fishhook_goes_left_then_right_and_returns_to_straight() {
        let m = Manoeuvre::new(ManoeuvreKind::Fishhook, 0.6, 0.5);
        assert_eq!(m.lateral_acc(0.5 + 0.23 + 0.1), -0.6 * G);
        assert_eq!(m.lateral_acc(0.5 + 0.23 + 0.25 + 0.45 + 1.0), 0.6 * G);
        assert_eq!(m.lateral_acc(m.end_time() + 0.1), 0.0);
        // continuous at every breakpoint
        for k in 0..10_000 {
            let t = 0.5 + 5.0 * f64::from(k) / 1e4;
            let d = (m.lateral_acc(t + 1e-7) - m.lateral_acc(t)).abs();
            assert!(d < 1e-4, "jump at t = {t}");
        }
    }

    #[test]
    fn the_mirror_image_negates_every_lateral_acceleration() {
        for kind in [ManoeuvreKind::Cornering, ManoeuvreKind::Fishhook] {
            let m = Manoeuvre::new(kind, 0.5, 0.2);
            for k in 0..600 {
                let t = 0.01 * k as f64;
                assert_eq!(m.mirror().lateral_acc(t), -m.lateral_acc(t));
            }
            assert_eq!(m.mirror().mirror(), m);
        }
    }
}
