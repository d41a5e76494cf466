//! The environment's configuration, as stored in `envs/presets/envs/<id>.toml`: suspension,
//! road and its per-episode randomisation, observations, actions, reward weights, episode end.
//!
//! One file per section: `road`, `observation`, `action`, `reward`, `episode`; this file holds
//! the whole and its validation, which checks the sections in that order.
pub use action::{ActionConfig, ActionMode};
pub use episode::EpisodeConfig;
pub use observation::{
    ObservationConfig, ObservationMode, ObservationNoise, ACCEL_BANDWIDTH, GYRO_BANDWIDTH,
    GYRO_DENSITY, PRESSURE_BANDWIDTH, TRAVEL_BANDWIDTH, TRAVEL_RESOLUTION,
};
pub use reward::RewardConfig;
pub use road::{RandomBumps, RoadKind, RoadSpec};

mod action;
mod episode;
mod observation;
mod reward;
mod road;

use serde::{Deserialize, Serialize};

use super::plant::CarKind;
use crate::error::ConfigError;

/// One registered environment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvConfig {
    /// The id, e.g. `HisPaper-Active-v0`.
    pub id: String,
    /// One sentence on the task.
    #[serde(default)]
    pub description: String,
    /// Suspension preset name.
    pub suspension: String,
    /// Physics model: `nonlinear` (default) or `linear`.
    #[serde(default = "nonlinear")]
    pub physics: crate::physics::PhysicsMode,
    /// The road of every episode.
    #[serde(default)]
    pub road: RoadSpec,
    /// Observations.
    #[serde(default)]
    pub observation: ObservationConfig,
    /// Actions.
    #[serde(default)]
    pub action: ActionConfig,
    /// Reward weights.
    #[serde(default)]
    pub reward: RewardConfig,
    /// Episode length and termination.
    #[serde(default)]
    pub episode: EpisodeConfig,
    /// Domain randomisation of training episodes (`None`: every episode at the nominal
    /// operating point; held-out episodes always are).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomize: Option<super::Randomization>,
}

fn nonlinear() -> crate::physics::PhysicsMode {
    crate::physics::PhysicsMode::Nonlinear
}

impl EnvConfig {
    /// [`EnvConfig::validate`], then what the car `car` does not have, refused by name: the
    /// full car has no full-state observation, sensor noise or randomised plant yet.
    pub fn validate_for(&self, car: CarKind) -> Result<(), ConfigError> {
        self.validate()?;
        if car != CarKind::FullCar {
            return Ok(());
        }
        let refuse = |field: &str, needs: &'static str| ConfigError::Needs {
            field: field.into(),
            needs,
        };
        if self.observation.mode != ObservationMode::Sensors {
            return Err(refuse(
                "observation.mode = \"full_state\"",
                "the half car (the full car has the sensors observation only)",
            ));
        }
        if self.observation.noise.is_some() {
            return Err(refuse(
                "observation.noise",
                "the half car (the full car has no sensor-noise model yet)",
            ));
        }
        if self.randomize.as_ref().is_some_and(|d| d.changes_plant()) {
            return Err(super::randomize::full_car_plant_randomization());
        }
        Ok(())
    }

    /// Checks every field whatever the car; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.road.validate(self.episode.seconds)?;
        self.observation.validate()?;
        if self.observation.actuator && self.action.mode != ActionMode::Active {
            return Err(ConfigError::Needs {
                field: "observation.actuator".into(),
                needs: "action.mode = \"active\" (the group holds strut forces)",
            });
        }
        self.action.validate()?;
        if let Some(r) = &self.randomize {
            r.validate(self)?;
        }
        self.reward.validate()?;
        self.episode.validate()?;
        Ok(())
    }
}
