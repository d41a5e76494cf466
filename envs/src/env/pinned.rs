//! The environment a policy was trained on, pinned completely: the resolved env config, the
//! suspension's full contents (not just its preset name: presets change between versions) and
//! the overrides that produced it. Two are compared field by field ([`PinnedEnv::first_difference`]:
//! a field added to the config since, at its default, is no difference); the hash identifies one
//! as written.
use serde::{Deserialize, Serialize};

use super::config::EnvConfig;
use super::plant::PlantConfig;

/// A complete, rebuildable environment description.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinnedEnv {
    /// The resolved environment configuration.
    pub config: EnvConfig,
    /// The suspension's contents at training time (a half car's, or a full car's).
    pub suspension: PlantConfig,
    /// The `key=value` overrides on the registered id that gave `config` (a record only).
    #[serde(default)]
    pub overrides: Vec<String>,
}

impl PinnedEnv {
    /// FNV-1a hash (16 hex digits) of the config and suspension as JSON; the overrides are
    /// not hashed (two ways to one environment are the same environment).
    pub fn hash(&self) -> String {
        let text = serde_json::to_string(&(&self.config, &self.suspension)).unwrap_or_default();
        crate::policy::fnv1a(&text)
    }

    /// The first place where `other` differs from `self`, as a dotted path with both values
    /// (`None` when they are equal), e.g. `config.action.max_force: 2000.0 vs 3000.0`.
    pub fn first_difference(&self, other: &Self) -> Option<String> {
        let as_value = |p: &Self| {
            Some(serde_json::json!({
                "config": serde_json::to_value(&p.config).ok()?,
                "suspension": serde_json::to_value(&p.suspension).ok()?,
            }))
        };
        difference(&as_value(self)?, &as_value(other)?, "")
    }
}

fn difference(a: &serde_json::Value, b: &serde_json::Value, at: &str) -> Option<String> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            keys.into_iter().find_map(|k| {
                let (u, v) = (
                    x.get(k).unwrap_or(&Value::Null),
                    y.get(k).unwrap_or(&Value::Null),
                );
                difference(u, v, &format!("{at}.{k}"))
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (u, v))| difference(u, v, &format!("{at}[{i}]"))),
        _ if a == b => None,
        _ => Some(format!("{}: {a} vs {b}", at.trim_start_matches('.'))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::make;

    #[test]
    fn both_cars_read_back_and_a_bad_field_is_named() {
        for id in ["HisClassic-Active-v0", "FullCar-HisClassic-Active-v0"] {
            let pinned = make(id, &[]).unwrap().pinned(&[]);
            let json = serde_json::to_string(&pinned).unwrap();
            let back: PinnedEnv = serde_json::from_str(&json).unwrap();
            assert_eq!(back, pinned, "{id}");
            // a field the car does not have is that car's own error, naming it
            let mut value = serde_json::to_value(&pinned).unwrap();
            value["suspension"]["vehicle"]["wheel_count"] = 4.into();
            let e = serde_json::from_value::<PinnedEnv>(value)
                .unwrap_err()
                .to_string();
            assert!(e.contains("unknown field `wheel_count`"), "{id}: {e}");
        }
    }
}
