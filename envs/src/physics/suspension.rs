//! A suspension preset: the vehicle, its struts and (for HIS layouts) the hydraulic network.
use serde::{Deserialize, Serialize};

use super::hydraulic_network::HydraulicConfig;
use super::vehicle::{StrutConfig, VehicleConfig};
use crate::error::ConfigError;

/// One suspension layout as stored in `envs/presets/suspensions/<name>.toml`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuspensionConfig {
    /// Preset name (`passive`, `his-paper`, …).
    pub name: String,
    /// One sentence on what the layout is.
    #[serde(default)]
    pub description: String,
    /// Body, wheels and tyres (Table 1 by default).
    #[serde(default)]
    pub vehicle: VehicleConfig,
    /// Springs, dampers and stops, the same on both sides.
    #[serde(default)]
    pub strut: StrutConfig,
    /// The hydraulic network, absent for the passive car.
    #[serde(default)]
    pub hydraulics: Option<HydraulicConfig>,
}

impl SuspensionConfig {
    /// Parses a preset from TOML text; `what` names the source in errors.
    pub fn from_toml(text: &str, what: &str) -> Result<Self, ConfigError> {
        toml::from_str(text).map_err(|source| ConfigError::Parse {
            what: what.to_string(),
            source,
        })
    }

    /// Checks the vehicle and the struts (the network is checked when the model is built).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.vehicle.validate()?;
        self.strut.validate()
    }
}
