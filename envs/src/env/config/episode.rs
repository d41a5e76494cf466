//! An episode's length, control interval, termination and initial displacement.
use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
use crate::limits::{
    positive_at_most, within, CONTROL_DT, CONTROL_DT_RANGE, DURATION_RANGE, MAX_DURATION,
};

/// Episode length and termination.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EpisodeConfig {
    /// Episode length [s] (truncation).
    pub seconds: f64,
    /// Control interval [s].
    pub control_dt: f64,
    /// Strut travel beyond which the episode terminates [m] (beyond the stops).
    pub travel_limit: f64,
    /// Standard deviation of the initial body heave and wheel displacements [m] (roll: this
    /// over the half track), drawn from the episode's road seed: a car never starts exactly at
    /// rest, and bump episodes differ by seed.
    pub initial_noise: f64,
}

impl Default for EpisodeConfig {
    fn default() -> Self {
        Self {
            seconds: 10.0,
            control_dt: 0.005,
            travel_limit: 0.15,
            initial_noise: 0.002,
        }
    }
}

impl EpisodeConfig {
    /// Checks the length, the control interval, the travel limit and the initial noise.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        positive_at_most(
            "episode.seconds",
            self.seconds,
            MAX_DURATION,
            DURATION_RANGE,
        )?;
        within(
            "episode.control_dt",
            self.control_dt,
            CONTROL_DT.0,
            CONTROL_DT.1,
            CONTROL_DT_RANGE,
        )?;
        positive_at_most("episode.travel_limit", self.travel_limit, 1.0, "(0, 1] m")?;
        if !(0.0..=0.02).contains(&self.initial_noise) {
            return Err(ConfigError::OutOfRange {
                field: "episode.initial_noise".into(),
                value: self.initial_noise,
                accepted: "0 to 0.02 m",
            });
        }
        Ok(())
    }
}
