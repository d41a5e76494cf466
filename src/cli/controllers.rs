//! Controller names on the command line (`passive`, `skyhook`, `groundhook`, `lqr`) and the
//! environments the CLI builds for them.
use hisrl::envs::controllers::{Controller, Groundhook, Lqr, Passive, Skyhook};
use hisrl::envs::env::HisEnv;
use hisrl::envs::ConfigError;

use super::CliError;

/// The accepted controller names.
pub const NAMES: &str = "passive, skyhook, groundhook, lqr";

/// Builds the controller `name` for `env`.
pub fn build(name: &str, env: &HisEnv) -> Result<Box<dyn Controller>, CliError> {
    Ok(match name {
        "passive" => Box::new(Passive::new(env)),
        "skyhook" => Box::new(Skyhook::new(env, 3000.0)),
        "groundhook" => Box::new(Groundhook::new(env, 1500.0)),
        "lqr" => Box::new(Lqr::new(env).map_err(|e| ConfigError::Override {
            entry: "controller=lqr".into(),
            reason: e.to_string(),
        })?),
        other => {
            return Err(ConfigError::UnknownName {
                field: "controller".into(),
                value: other.into(),
                accepted: NAMES.into(),
            }
            .into())
        }
    })
}
