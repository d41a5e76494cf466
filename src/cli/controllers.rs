//! Controller names on the command line: `passive`, `skyhook`, `groundhook`, `lqr`,
//! `untrained` (the default QNN architecture 12/16 → 64 → 64 → 4 at its seed-0 initialisation)
//! and `policy:FILE` (a frozen policy file).
use std::path::Path;

use hisrl::envs::controllers::{Controller, Groundhook, Lqr, Passive, Skyhook};
use hisrl::envs::env::{Env, HisEnv};
use hisrl::envs::policy::{PolicyFile, QnnPolicy};
use hisrl::envs::ConfigError;

use super::CliError;

/// The accepted controller names.
pub const NAMES: &str = "passive, skyhook, groundhook, lqr, untrained, policy:FILE";

/// Hidden widths of the default quaternion policy.
pub const DEFAULT_HIDDEN: [usize; 2] = [64, 64];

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
        "untrained" => {
            let cfg = env.config();
            let mut file = PolicyFile::initialise(
                &cfg.id,
                &cfg.config_hash(),
                env.observation_space().dim(),
                env.action_space().dim(),
                &DEFAULT_HIDDEN,
                0,
            );
            file.observation = env.observation_names().to_vec();
            Box::new(QnnPolicy::from_file(file, "untrained"))
        }
        other if other.starts_with("policy:") => {
            let path = Path::new(&other["policy:".len()..]);
            Box::new(QnnPolicy::load_for(path, env).map_err(CliError::Policy)?)
        }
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
