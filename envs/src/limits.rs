//! The accepted ranges of the inputs whose physics or cost has a limit: run lengths, speeds,
//! bump geometry, forces, control rates and counts. Each is checked when a run, env or config
//! is validated, before the memory or time it implies is spent; out of range is a
//! [`ConfigError::OutOfRange`] naming the field, the value and the range.
//!
//! The bounds are judgements, each with its reason, wide enough for any study of a passenger
//! car's ride and narrow enough that no accepted input exhausts memory or runs for hours
//! unannounced.
use crate::error::ConfigError;

/// Longest simulated run or episode [s]: an hour of driving. At the fastest accepted control
/// rate that is 3.6 M recorded steps (≈ 1 GB of trajectory rows); at the default 200 Hz 720 k.
pub const MAX_DURATION: f64 = 3600.0;
/// Accepted range of [`MAX_DURATION`] as text.
pub const DURATION_RANGE: &str = "(0, 3600] s";

/// Highest vehicle speed [m/s] (216 km/h: beyond any ride-comfort study; the ISO 8608 road
/// model is a function of distance, and a 2 cm grid at 60 m/s is sampled every 0.33 ms).
pub const MAX_SPEED: f64 = 60.0;
/// Accepted range of speeds as text.
pub const SPEED_RANGE: &str = "[0, 60] m/s";

/// Largest bump height (or dip depth) [m]: the tyre is a point contact, which stops meaning
/// anything as an obstacle approaches the wheel radius (0.2 m); speed humps are 50–100 mm and
/// kerbs 100–200 mm.
pub const MAX_BUMP_HEIGHT: f64 = 0.25;
/// Accepted range of bump heights as text.
pub const BUMP_HEIGHT_RANGE: &str = "[-0.25, 0.25] m";

/// Bump lengths [m]: from a tyre contact patch (≈ 0.1 m; half of it is accepted) to a gentle
/// 50 m crest.
pub const BUMP_LENGTH: (f64, f64) = (0.05, 50.0);
/// Accepted range of bump lengths as text.
pub const BUMP_LENGTH_RANGE: &str = "[0.05, 50] m";

/// Control intervals [s]: 1 kHz to 10 Hz. Faster control steps cost memory per recorded second
/// without a physical reason (the fastest suspension actuators have ~100 Hz bandwidth).
pub const CONTROL_DT: (f64, f64) = (1e-3, 0.1);
/// Accepted range of control intervals as text.
pub const CONTROL_DT_RANGE: &str = "[0.001, 0.1] s";

/// Largest active strut force [N]: 10× the default 2 kN, above any automotive active
/// suspension actuator (≈ 5–10 kN); larger forces only drive the integrator to tiny steps.
pub const MAX_FORCE: f64 = 20_000.0;
/// Accepted range of the actuator force limit as text.
pub const FORCE_RANGE: &str = "(0, 20000] N";

/// Most held-out episodes of one evaluation (10 000 episodes of 10 s per controller is hours).
pub const MAX_EPISODES: usize = 10_000;
/// Accepted range of episode counts as text.
pub const EPISODES_RANGE: &str = "1 to 10000";

/// Most environments of one vector env.
pub const MAX_NUM_ENVS: usize = 4096;
/// Most threads of one vector env or benchmark.
pub const MAX_THREADS: usize = 256;

/// `Ok` when `ok`, else [`ConfigError::OutOfRange`] naming `field`, `value` and `accepted`.
fn check(
    ok: bool,
    field: impl Into<String>,
    value: f64,
    accepted: &'static str,
) -> Result<(), ConfigError> {
    if ok {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            field: field.into(),
            value,
            accepted,
        })
    }
}

/// `lo <= value <= hi` and finite, else [`ConfigError::OutOfRange`] with `accepted`.
pub fn within(
    field: impl Into<String>,
    value: f64,
    lo: f64,
    hi: f64,
    accepted: &'static str,
) -> Result<(), ConfigError> {
    let ok = value.is_finite() && (lo..=hi).contains(&value);
    check(ok, field, value, accepted)
}

/// `0 < value <= hi` and finite, else [`ConfigError::OutOfRange`] with `accepted`.
pub fn positive_at_most(
    field: impl Into<String>,
    value: f64,
    hi: f64,
    accepted: &'static str,
) -> Result<(), ConfigError> {
    let ok = value.is_finite() && value > 0.0 && value <= hi;
    check(ok, field, value, accepted)
}

/// A count in `1..=max`, else [`ConfigError::OutOfRange`] with `accepted`.
pub fn count(
    field: impl Into<String>,
    value: usize,
    max: usize,
    accepted: &'static str,
) -> Result<(), ConfigError> {
    check((1..=max).contains(&value), field, value as f64, accepted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_inclusive_and_refuse_nan() {
        assert!(within("x", 1.0, 1.0, 2.0, "[1, 2]").is_ok());
        assert!(within("x", 2.0, 1.0, 2.0, "[1, 2]").is_ok());
        assert!(within("x", f64::NAN, 1.0, 2.0, "[1, 2]").is_err());
        assert!(positive_at_most("x", 0.0, 2.0, "(0, 2]").is_err());
        assert!(positive_at_most("x", f64::INFINITY, f64::INFINITY, "(0, inf)").is_err());
        let e = count("episodes", 0, 10, "1 to 10").unwrap_err().to_string();
        assert_eq!(e, "`episodes` must be in 1 to 10, got 0");
    }
}
