//! Training configuration: one TOML file (`train/configs/ppo.toml` is the default run),
//! `key=value` overrides on any field (`ppo.learning_rate=1e-3`), validated with errors that
//! name the field and what is accepted.
use std::path::Path;

use hisrl_envs::env::parse_with_overrides;
use hisrl_envs::seed_sets::SeedSet;
use hisrl_envs::ConfigError;
use serde::{Deserialize, Serialize};

pub use emulator::{EmulatorSection, EnsembleCost};
pub use ppo::PpoSection;
pub use sections::{CheckpointSection, EnvSection, EvalSection, NetworkSection};
pub use shipped::{default_config, shipped_config, DEFAULT_CONFIG, SHIPPED_CONFIGS};

use emulator::{validate_emulator, validate_emulator_for};
use ppo::{validate_ppo, MAX_ROLLOUT_TRANSITIONS};
use ranges::{positive, widths};

mod emulator;
mod ppo;
mod ranges;
mod sections;
mod shipped;

/// A complete, resolved training configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ConfigFile", into = "ConfigFile")]
pub struct TrainConfig {
    /// Run name: directories `runs/<name>/` and `checkpoints/<name>/`.
    pub name: String,
    /// Master seed: network initialisation, action noise, minibatch order, training roads.
    pub seed: u64,
    /// The environments trained on.
    pub env: EnvSection,
    /// Network widths and initialisation.
    pub network: NetworkSection,
    /// The trainer and its hyperparameters.
    pub algorithm: Algorithm,
    /// Evaluation on validation roads.
    pub eval: EvalSection,
    /// Checkpointing.
    pub checkpoint: CheckpointSection,
}

/// The training algorithm with its own section (`algorithm = "ppo"` and `[ppo]` in the file).
#[derive(Clone, Debug, PartialEq)]
pub enum Algorithm {
    /// PPO (`[ppo]`).
    Ppo(PpoSection),
    /// The paper's specialized learning through a plant emulator (`[emulator]`).
    Emulator(EmulatorSection),
}

impl Algorithm {
    /// The name in the file: `ppo` or `emulator`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Ppo(_) => "ppo",
            Self::Emulator(_) => "emulator",
        }
    }
}

/// The file's layout: `algorithm` names which one of the sections is present.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConfigFile {
    algorithm: String,
    name: String,
    seed: u64,
    env: EnvSection,
    network: NetworkSection,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ppo: Option<PpoSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    emulator: Option<EmulatorSection>,
    eval: EvalSection,
    checkpoint: CheckpointSection,
}

impl TryFrom<ConfigFile> for TrainConfig {
    type Error = String;
    fn try_from(f: ConfigFile) -> Result<Self, String> {
        let algorithm = match (f.algorithm.as_str(), f.ppo, f.emulator) {
            ("ppo", Some(p), None) => Algorithm::Ppo(p),
            ("emulator", None, Some(e)) => Algorithm::Emulator(e),
            ("ppo" | "emulator", _, _) => {
                return Err(format!(
                    "algorithm = {:?} takes exactly its own [{}] section (and not the other's)",
                    f.algorithm, f.algorithm
                ))
            }
            (other, _, _) => {
                return Err(format!(
                    "algorithm = {other:?} is unknown; accepted: \"ppo\", \"emulator\""
                ))
            }
        };
        Ok(Self {
            name: f.name,
            seed: f.seed,
            env: f.env,
            network: f.network,
            algorithm,
            eval: f.eval,
            checkpoint: f.checkpoint,
        })
    }
}

impl From<TrainConfig> for ConfigFile {
    fn from(c: TrainConfig) -> Self {
        let (ppo, emulator) = match c.algorithm.clone() {
            Algorithm::Ppo(p) => (Some(p), None),
            Algorithm::Emulator(e) => (None, Some(e)),
        };
        Self {
            algorithm: c.algorithm.name().into(),
            name: c.name,
            seed: c.seed,
            env: c.env,
            network: c.network,
            ppo,
            emulator,
            eval: c.eval,
            checkpoint: c.checkpoint,
        }
    }
}

impl TrainConfig {
    /// The configuration in `text` (TOML) with `overrides` applied; `what` names the source
    /// in errors.
    pub fn parse(text: &str, what: &str, overrides: &[String]) -> Result<Self, ConfigError> {
        parse_with_overrides(text, what, overrides, Self::validate)
    }

    /// The configuration in the file `path` (or the embedded default when `None`; the
    /// shipped configs by their repository path also when run elsewhere).
    pub fn load(path: Option<&Path>, overrides: &[String]) -> Result<Self, ConfigError> {
        let Some(p) = path else {
            return Self::parse(default_config(), DEFAULT_CONFIG, overrides);
        };
        match p.to_str().and_then(shipped_config) {
            Some(text) if !p.exists() => Self::parse(text, &p.display().to_string(), overrides),
            _ => {
                let text = std::fs::read_to_string(p).map_err(|source| ConfigError::Read {
                    path: p.to_path_buf(),
                    source,
                })?;
                Self::parse(&text, &p.display().to_string(), overrides)
            }
        }
    }

    /// The resolved configuration as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Checks that `self` (a checkpoint's config with `--set` applied) may continue the run
    /// saved with `saved`: the model, the rollout's shape and what seeds the run's streams stay
    /// as they were (anything else — length, learning rate, evaluation, checkpointing,
    /// threads — may change). The error names the first field that differs.
    pub fn check_resumable_from(&self, saved: &TrainConfig) -> Result<(), ConfigError> {
        let fixed: [(&str, bool); 9] = [
            ("algorithm", self.algorithm.name() == saved.algorithm.name()),
            ("name", self.name == saved.name),
            ("seed", self.seed == saved.seed),
            ("network", self.network == saved.network),
            ("env.id", self.env.id == saved.env.id),
            ("env.set", self.env.set == saved.env.set),
            ("env.num_envs", self.env.num_envs == saved.env.num_envs),
            (
                "ppo.critic_hidden",
                self.ppo().map(|p| &p.critic_hidden) == saved.ppo().map(|p| &p.critic_hidden),
            ),
            (
                "ppo.rollout_steps",
                self.ppo().map(|p| p.rollout_steps) == saved.ppo().map(|p| p.rollout_steps),
            ),
        ];
        match fixed.iter().find(|(_, same)| !same) {
            Some((field, _)) => Err(ConfigError::Override {
                entry: format!("--resume --set {field}=…"),
                reason: format!(
                    "`{field}` shapes the saved model, rollout or random streams and cannot change \
                     on resume; start a new run (another `name`) instead"
                ),
            }),
            None => Ok(()),
        }
    }

    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        match &self.algorithm {
            Algorithm::Ppo(p) => validate_ppo(p)?,
            Algorithm::Emulator(e) => validate_emulator(e)?,
        }
        if self.name.is_empty() || self.name.contains(['/', '\\']) || self.name.starts_with('.') {
            return Err(ConfigError::Override {
                entry: format!("name={:?}", self.name),
                reason: "a run name is one non-empty path component".into(),
            });
        }
        use hisrl_envs::limits::{count, EPISODES_RANGE, MAX_EPISODES, MAX_NUM_ENVS, MAX_THREADS};
        count("env.num_envs", self.env.num_envs, MAX_NUM_ENVS, "1 to 4096")?;
        count("env.threads", self.env.threads, MAX_THREADS, "1 to 256")?;
        count(
            "eval.episodes",
            self.eval.episodes,
            MAX_EPISODES,
            EPISODES_RANGE,
        )?;
        positive(&[("checkpoint.keep_last", self.checkpoint.keep_last as f64)])?;
        if let Algorithm::Ppo(p) = &self.algorithm {
            // the rollout buffer holds num_envs × rollout_steps transitions (obs, action, …)
            let transitions = self.env.num_envs as f64 * p.rollout_steps as f64;
            if transitions > MAX_ROLLOUT_TRANSITIONS {
                return Err(ConfigError::OutOfRange {
                    field: "env.num_envs × ppo.rollout_steps".into(),
                    value: transitions,
                    accepted: "[1, 4 194 304] transitions per rollout (≈ 0.5 GB)",
                });
            }
        }
        if !(self.network.actor_output_gain > 0.0 && self.network.actor_output_gain <= 1.0) {
            return Err(ConfigError::OutOfRange {
                field: "network.actor_output_gain".into(),
                value: f64::from(self.network.actor_output_gain),
                accepted: "(0, 1]",
            });
        }
        widths("network.actor_hidden", &self.network.actor_hidden)?;
        if SeedSet::of(self.eval.seed, self.eval.episodes as u64) != Some(SeedSet::Validation) {
            return Err(ConfigError::OutOfRange {
                field: "eval.seed".into(),
                value: self.eval.seed as f64,
                accepted: "a start whose eval.episodes roads lie in the validation set \
                           [2e9, 3e9) (test roads 1e9… are for compare/eval only)",
            });
        }
        // the environment it names, with its overrides, builds: a bad id or override is found
        // here, before a caller acts on the config (e.g. replaces a previous run)
        let env = hisrl_envs::env::SuspensionEnv::new(hisrl_envs::env::env_config(
            &self.env.id,
            &self.env.set,
        )?)?;
        for (on, entry) in [
            (self.network.mirror, "network.mirror=true"),
            (self.network.zero_at_rest, "network.zero_at_rest=true"),
        ] {
            if on && self.ppo().is_none() {
                return Err(ConfigError::Override {
                    entry: entry.into(),
                    reason: "this actor is trained by PPO only (accepted with algorithm = \
                             \"ppo\")"
                        .into(),
                });
            }
        }
        if self.network.mirror {
            env.mirror()?;
        }
        if let Algorithm::Emulator(e) = &self.algorithm {
            validate_emulator_for(e, &env)?;
        }
        Ok(())
    }

    /// The PPO section, for a PPO run.
    pub fn ppo(&self) -> Option<&PpoSection> {
        match &self.algorithm {
            Algorithm::Ppo(p) => Some(p),
            Algorithm::Emulator(_) => None,
        }
    }

    /// The emulator section, for a specialized-learning run.
    pub fn emulator(&self) -> Option<&EmulatorSection> {
        match &self.algorithm {
            Algorithm::Emulator(e) => Some(e),
            Algorithm::Ppo(_) => None,
        }
    }
}
