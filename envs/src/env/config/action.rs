//! What the actions drive (active forces or valve openings) and the actuator between command and
//! force: its lag, rate limit and latency.
use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
use crate::limits::{positive_at_most, FORCE_RANGE, MAX_FORCE};

/// What the actions drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionMode {
    /// One force per strut, ±`max_force`, in parallel with spring and HIS.
    Active,
    /// The valve openings of the suspension's drivable valves (dissipative only).
    SemiActive,
}

/// Action settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActionConfig {
    /// Mode.
    pub mode: ActionMode,
    /// Largest active force per strut [N].
    pub max_force: f64,
    /// First-order actuator lag time constant [s] (`None`: instantaneous): per control step
    /// the acting force moves `1 − e^{−Δt/τ}` of the way to its command and is held over the
    /// step.
    pub lag: Option<f64>,
    /// Largest change of an active strut force [N/s] (`None`: unlimited): per control step the
    /// force moves at most `rate_limit · Δt`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_limit: Option<f64>,
    /// Control steps between an action and the actuator's seeing it (0 or 1): with 1 the
    /// command of step `t` acts from step `t + 1` on, as in a controller that computes during
    /// one control cycle and applies at the next.
    #[serde(skip_serializing_if = "is_zero")]
    pub latency_steps: u32,
}

fn is_zero(v: &u32) -> bool {
    *v == 0
}

impl Default for ActionConfig {
    fn default() -> Self {
        Self {
            mode: ActionMode::Active,
            max_force: 2000.0,
            lag: None,
            rate_limit: None,
            latency_steps: 0,
        }
    }
}

impl ActionConfig {
    /// Checks the force bound and the actuator model.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        positive_at_most("action.max_force", self.max_force, MAX_FORCE, FORCE_RANGE)?;
        if let Some(lag) = self.lag {
            positive_at_most("action.lag", lag, 1.0, "(0, 1] s")?;
        }
        if let Some(rate) = self.rate_limit {
            if self.mode != ActionMode::Active {
                return Err(ConfigError::Needs {
                    field: "action.rate_limit".into(),
                    needs: "action.mode = \"active\" (a force rate, N/s)",
                });
            }
            positive_at_most("action.rate_limit", rate, 1e8, "(0, 1e8] N/s")?;
        }
        if self.latency_steps > 0 && self.mode != ActionMode::Active {
            return Err(ConfigError::Needs {
                field: "action.latency_steps".into(),
                needs: "action.mode = \"active\" (latency delays active forces)",
            });
        }
        if self.latency_steps > 1 {
            return Err(ConfigError::OutOfRange {
                field: "action.latency_steps".into(),
                value: f64::from(self.latency_steps),
                accepted: "0 or 1 control steps",
            });
        }
        Ok(())
    }
}
