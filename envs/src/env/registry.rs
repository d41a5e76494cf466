//! The registry: environment ids, each a TOML preset under `envs/presets/envs/` embedded in
//! the binary, and `make(id, overrides)` with `key=value` overrides on the preset's fields;
//! the parse-override-validate pipeline they go through, shared with training configs.
use super::config::EnvConfig;
use super::suspension_env::SuspensionEnv;
use crate::error::ConfigError;

/// The registered environments: id and TOML source.
const ENVS: &[(&str, &str)] = &[
    (
        "HisPaper-Active-v0",
        include_str!("../../presets/envs/HisPaper-Active-v0.toml"),
    ),
    (
        "HisPaper-SemiActive-v0",
        include_str!("../../presets/envs/HisPaper-SemiActive-v0.toml"),
    ),
    (
        "HisPaper-BumpRight-v0",
        include_str!("../../presets/envs/HisPaper-BumpRight-v0.toml"),
    ),
    (
        "HisPaper-BumpBoth-v0",
        include_str!("../../presets/envs/HisPaper-BumpBoth-v0.toml"),
    ),
    (
        "HisClassic-Active-v0",
        include_str!("../../presets/envs/HisClassic-Active-v0.toml"),
    ),
    (
        "HisClassic-Realistic-v0",
        include_str!("../../presets/envs/HisClassic-Realistic-v0.toml"),
    ),
    (
        "Passive-Active-v0",
        include_str!("../../presets/envs/Passive-Active-v0.toml"),
    ),
    (
        "FullCar-Passive-Active-v0",
        include_str!("../../presets/envs/FullCar-Passive-Active-v0.toml"),
    ),
    (
        "FullCar-HisClassic-Active-v0",
        include_str!("../../presets/envs/FullCar-HisClassic-Active-v0.toml"),
    ),
];

/// The registered ids.
pub fn env_ids() -> Vec<&'static str> {
    ENVS.iter().map(|(id, _)| *id).collect()
}

/// The configuration of `id` with `overrides` (`"reward.w_acc=2"`, `"road.classes=['C','D']"`,
/// values in TOML syntax; a bare word is taken as a string) applied.
pub fn env_config(id: &str, overrides: &[String]) -> Result<EnvConfig, ConfigError> {
    let Some((_, text)) = ENVS.iter().find(|(i, _)| *i == id) else {
        return Err(ConfigError::UnknownName {
            field: "env id".into(),
            value: id.into(),
            accepted: env_ids().join(", "),
        });
    };
    parse_with_overrides(
        text,
        &format!("env preset {id:?}"),
        overrides,
        EnvConfig::validate,
    )
}

/// The configuration `T` in `text` (TOML) with `overrides` applied (`key=value`: a dotted key,
/// a TOML value, a bare word taken as a string), then checked by `validate`; `what` names the
/// source in errors. The one parse-override-validate pipeline of environment presets and
/// training configs.
pub fn parse_with_overrides<T: serde::de::DeserializeOwned>(
    text: &str,
    what: &str,
    overrides: &[String],
    validate: impl FnOnce(&T) -> Result<(), ConfigError>,
) -> Result<T, ConfigError> {
    let mut table: toml::Table = toml::from_str(text).map_err(|source| ConfigError::Parse {
        what: what.into(),
        source,
    })?;
    for entry in overrides {
        apply_override(&mut table, entry)?;
    }
    let cfg: T = toml::Value::Table(table)
        .try_into()
        .map_err(|source| ConfigError::Parse {
            what: format!("{what} with overrides {overrides:?}"),
            source,
        })?;
    validate(&cfg)?;
    Ok(cfg)
}

/// Applies one `key=value` override (dotted key, TOML value; a bare word is a string) to a
/// parsed TOML table.
fn apply_override(table: &mut toml::Table, entry: &str) -> Result<(), ConfigError> {
    let err = |reason: &str| ConfigError::Override {
        entry: entry.to_string(),
        reason: reason.to_string(),
    };
    let (key, raw) = entry
        .split_once('=')
        .ok_or_else(|| err("expected key=value, e.g. reward.w_acc=2"))?;
    let value: toml::Value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.trim().to_string()));
    let parts: Vec<&str> = key.trim().split('.').collect();
    let mut here = table;
    for part in &parts[..parts.len() - 1] {
        here = here
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .ok_or_else(|| err("a key on the path is not a table"))?;
    }
    here.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

/// Builds the environment `id` with `overrides`.
pub fn make(id: &str, overrides: &[String]) -> Result<SuspensionEnv, ConfigError> {
    SuspensionEnv::new(env_config(id, overrides)?)
}
