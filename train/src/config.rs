//! Training configuration: one TOML file (`train/configs/ppo.toml` is the default run),
//! `key=value` overrides on any field (`ppo.learning_rate=1e-3`), validated with errors that
//! name the field and what is accepted.
use std::path::Path;

use hisrl_envs::env::parse_with_overrides;
use hisrl_envs::evaluate::SeedSet;
use hisrl_envs::policy::InitScheme;
use hisrl_envs::ConfigError;
use serde::{Deserialize, Serialize};

/// The default configuration (`train/configs/ppo.toml`), embedded.
pub const DEFAULT_PPO: &str = include_str!("../configs/ppo.toml");
/// The passive-car recipe (`train/configs/ppo-passive.toml`), embedded.
pub const PASSIVE_PPO: &str = include_str!("../configs/ppo-passive.toml");
/// The paper's specialized learning (`train/configs/emulator.toml`), embedded.
pub const DEFAULT_EMULATOR: &str = include_str!("../configs/emulator.toml");
/// The paper's method on `his-paper` (`train/configs/emulator-paper.toml`), embedded.
pub const PAPER_EMULATOR: &str = include_str!("../configs/emulator-paper.toml");
/// The paper's method on `his-classic` (`train/configs/emulator-classic.toml`), embedded.
pub const CLASSIC_EMULATOR: &str = include_str!("../configs/emulator-classic.toml");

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

/// Which environment, how many copies, on how many threads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvSection {
    /// Registered environment id.
    pub id: String,
    /// Overrides of the environment preset, `key=value`.
    #[serde(default)]
    pub set: Vec<String>,
    /// Environments stepped together.
    pub num_envs: usize,
    /// Threads stepping them.
    pub threads: usize,
}

/// The actor's (controller's) widths and initialisation, shared by both trainers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkSection {
    /// Actor hidden widths (multiples of 4).
    pub actor_hidden: Vec<usize>,
    /// He instead of Glorot initialisation.
    pub he_init: bool,
    /// Factor on the actor's initial output-layer weights (small: start near zero force).
    pub actor_output_gain: f32,
    /// A mirror-symmetric actor (PPO): the mean action is `½ (μ(x) + P_a μ(P_o x))` with the
    /// env's left–right mirror `P` and a symmetric normaliser, so the mirrored car gets the
    /// mirrored action and a symmetric state (the car at rest) no roll moment.
    #[serde(default)]
    pub mirror: bool,
    /// An actor that applies no force at rest (PPO): its mean at the env's rest observation
    /// (static equilibrium, flat road) is subtracted from every action, so a car at rest
    /// stays at its passive equilibrium.
    #[serde(default)]
    pub zero_at_rest: bool,
}

/// PPO hyperparameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PpoSection {
    /// Environment steps to train for (summed over the vector of environments; whole
    /// rollouts: the run ends at the first multiple of the rollout size ≥ this).
    pub total_steps: u64,
    /// Evaluate every this many environment steps (absent: only at the end).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eval_every_steps: Option<u64>,
    /// Write a checkpoint every this many environment steps (absent: only at the end).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every_steps: Option<u64>,
    /// Critic hidden widths (multiples of 4).
    pub critic_hidden: Vec<usize>,
    /// Initial log standard deviation of the actions (in action units, [-1, 1] = ±max force).
    pub init_log_std: f32,
    /// Steps per environment per rollout.
    pub rollout_steps: usize,
    /// Adam learning rate.
    pub learning_rate: f32,
    /// Anneal the learning rate linearly to zero over the run.
    pub anneal_lr: bool,
    /// Discount factor per control step.
    pub gamma: f64,
    /// GAE λ.
    pub gae_lambda: f64,
    /// Clipping range of the probability ratio.
    pub clip_coef: f32,
    /// Clip the value loss around the old values as well.
    pub clip_value_loss: bool,
    /// Passes over each rollout.
    pub epochs: usize,
    /// Samples per gradient step.
    pub minibatch_size: usize,
    /// Entropy bonus weight.
    pub ent_coef: f32,
    /// Value-loss weight.
    pub vf_coef: f32,
    /// Global L2 norm the gradient is clipped to.
    pub max_grad_norm: f32,
    /// Stop a rollout's epochs once the mean approximate KL of an epoch exceeds this
    /// (absent: never).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_kl: Option<f32>,
    /// Normalise advantages per minibatch.
    pub normalize_advantages: bool,
    /// Scale rewards by the running standard deviation of the discounted return.
    pub normalize_rewards: bool,
    /// CAPS temporal smoothness weight λ_T (Mysore et al. 2021): adds
    /// `λ_T · mean ‖μ(s_t) − μ(s_{t+1})‖²` of the mean action over consecutive steps of one
    /// episode to the loss (0: off).
    #[serde(default)]
    pub smooth_temporal: f32,
    /// CAPS spatial smoothness weight λ_S: adds `λ_S · mean ‖μ(s) − μ(s + ε)‖²`,
    /// `ε ~ N(0, σ_S² I)` in normalised observations, to the loss (0: off).
    #[serde(default)]
    pub smooth_spatial: f32,
    /// σ_S of the spatial term's perturbation [normalised observation units: running
    /// standard deviations].
    #[serde(default)]
    pub smooth_spatial_std: f32,
}

/// The paper's specialized learning (`docs/learning.md`, Trainer 2): exploratory data, a QNN plant
/// emulator, a QNN controller trained through it, in collect–refit–retrain rounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmulatorSection {
    /// Collect–refit–retrain rounds (1 = the paper's single pass).
    pub rounds: usize,
    /// Environment steps collected per round (over all environments).
    pub collect_steps: u64,
    /// Exploration: Gaussian action noise std added to the controller [action units].
    pub explore_std: f32,
    /// Steps each noise sample is held (low-frequency excitation) [control steps].
    pub explore_hold: usize,
    /// Fraction of each round's transitions held out for the emulator's accuracy.
    pub holdout_fraction: f64,
    /// Emulator hidden widths (multiples of 4).
    pub emulator_hidden: Vec<usize>,
    /// Members of the emulator ensemble (1: the paper's single emulator; PETS uses 5), each
    /// initialised and shuffled from its own seed and fitted alone; the ensemble predicts with
    /// their mean.
    #[serde(default = "one_member")]
    pub ensemble: usize,
    /// How the controller's cost rolls the ensemble: `mean` (every step the members' mean) or
    /// `sample` (one member drawn per gradient step, the others' cost saved).
    #[serde(default)]
    pub ensemble_cost: EnsembleCost,
    /// Emulator passes over the data per round.
    pub emulator_epochs: usize,
    /// Emulator Adam learning rate.
    pub emulator_lr: f32,
    /// Samples per gradient step (emulator and controller).
    pub minibatch_size: usize,
    /// Horizon H of the controller cost through the emulator (1 = eq 21's one-step rule); with
    /// `auto_horizon`, the longest it may be.
    pub horizon: usize,
    /// Choose H after every refit: the longest of the accuracy report's horizons (1, 2, 5, 10,
    /// 20, 40, …, at most `horizon`) up to which the ensemble's held-out error stays below
    /// persistence's ("no change") at every reported horizon.
    #[serde(default)]
    pub auto_horizon: bool,
    /// Steps of the emulator's fit: each recorded window is rolled out this far by the
    /// recorded actions and every prediction scored (1 = the one-step fit; more teaches the
    /// emulator not to drift over the controller's horizon).
    #[serde(default = "one_step")]
    pub fit_horizon: usize,
    /// Observation entries that no action changes (the road under the wheels): in every
    /// emulator rollout (fit, accuracy, controller cost) they are set to the recorded values
    /// instead of predicted. Indices into the observation; empty = none.
    #[serde(default)]
    pub exogenous: Vec<usize>,
    /// Controller gradient steps per round.
    pub controller_steps: usize,
    /// Controller Adam learning rate.
    pub controller_lr: f32,
    /// Cost weight per observation entry (raw units), `J = Σ_h Σ_k w_k ô_k² + λ Σ u²`.
    pub cost_weights: Vec<f32>,
    /// Cost weight per observation entry on its squared rate of change (raw units per second;
    /// on the body's heave and roll rates, its accelerations: the comfort term), one per entry
    /// or empty for none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub change_weights: Vec<f32>,
    /// λ: weight of the squared actions.
    pub action_penalty: f32,
    /// μ: weight of the squared change of the actions between steps (0: none).
    #[serde(default)]
    pub rate_penalty: f32,
    /// Global L2 norm gradients are clipped to.
    pub max_grad_norm: f32,
}

/// How the controller's cost rolls an emulator ensemble.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnsembleCost {
    /// The members' mean at every step.
    #[default]
    Mean,
    /// One member, drawn per gradient step.
    Sample,
}

/// Evaluation of the deterministic policy on validation roads (PPO: every
/// `ppo.eval_every_steps`; the emulator trainer: after every round).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalSection {
    /// Validation episodes per evaluation.
    pub episodes: usize,
    /// First road seed: the validation set, 2·10⁹…3·10⁹ (`hisrl_envs::evaluate::SeedSet`);
    /// the test set is kept for `compare`/`eval`.
    pub seed: u64,
}

/// Checkpointing (PPO: every `ppo.checkpoint_every_steps`; the emulator trainer: after every
/// round).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointSection {
    /// Checkpoints kept (older ones are deleted; ≥ 1).
    pub keep_last: usize,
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
        let embedded = |p: &Path| match p.to_str() {
            Some("train/configs/ppo.toml") => Some(DEFAULT_PPO),
            Some("train/configs/ppo-passive.toml") => Some(PASSIVE_PPO),
            Some("train/configs/emulator.toml") => Some(DEFAULT_EMULATOR),
            Some("train/configs/emulator-paper.toml") => Some(PAPER_EMULATOR),
            Some("train/configs/emulator-classic.toml") => Some(CLASSIC_EMULATOR),
            _ => None,
        };
        match path {
            None => Self::parse(DEFAULT_PPO, "train/configs/ppo.toml", overrides),
            Some(p) if !p.exists() && embedded(p).is_some() => Self::parse(
                embedded(p).unwrap_or_default(),
                &p.display().to_string(),
                overrides,
            ),
            Some(p) => {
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
        let env = hisrl_envs::env::HalfCarEnv::new(hisrl_envs::env::env_config(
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

/// Most transitions of one PPO rollout (`env.num_envs × ppo.rollout_steps`): ~120 bytes each
/// with a 24-entry observation, so ≈ 0.5 GB.
const MAX_ROLLOUT_TRANSITIONS: f64 = 4_194_304.0;

/// Most PPO steps of one run (about a week at 16 k steps/s).
const MAX_TOTAL_STEPS: u64 = 10_000_000_000;

/// Largest CAPS smoothness weight: past it the smoothness terms drown the PPO objective.
const MAX_SMOOTHING_WEIGHT: f32 = 1000.0;

/// Largest σ_S of the spatial perturbation [normalised observation units]: normalised
/// observations are clipped to ±10.
const MAX_SMOOTHING_STD: f32 = 10.0;

fn validate_ppo(p: &PpoSection) -> Result<(), ConfigError> {
    widths("ppo.critic_hidden", &p.critic_hidden)?;
    if !p.init_log_std.is_finite() || p.init_log_std.abs() > 5.0 {
        return Err(ConfigError::OutOfRange {
            field: "ppo.init_log_std".into(),
            value: f64::from(p.init_log_std),
            accepted: "[-5, 5]",
        });
    }
    if !(1..=MAX_TOTAL_STEPS).contains(&p.total_steps) {
        return Err(ConfigError::OutOfRange {
            field: "ppo.total_steps".into(),
            value: p.total_steps as f64,
            accepted: "1 to 10^10 (about a week at 16 k steps/s)",
        });
    }
    positive(&[
        ("ppo.rollout_steps", p.rollout_steps as f64),
        ("ppo.learning_rate", f64::from(p.learning_rate)),
        ("ppo.clip_coef", f64::from(p.clip_coef)),
        ("ppo.epochs", p.epochs as f64),
        ("ppo.minibatch_size", p.minibatch_size as f64),
        ("ppo.max_grad_norm", f64::from(p.max_grad_norm)),
    ])?;
    non_negative(&[("ppo.ent_coef", p.ent_coef), ("ppo.vf_coef", p.vf_coef)])?;
    for (field, every) in [
        ("ppo.eval_every_steps", p.eval_every_steps),
        ("ppo.checkpoint_every_steps", p.checkpoint_every_steps),
    ] {
        if every == Some(0) {
            return Err(ConfigError::NotPositive {
                field: field.into(),
                value: 0.0,
            });
        }
    }
    if let Some(kl) = p.target_kl {
        positive(&[("ppo.target_kl", f64::from(kl))])?;
    }
    for (field, value) in [
        ("ppo.smooth_temporal", p.smooth_temporal),
        ("ppo.smooth_spatial", p.smooth_spatial),
    ] {
        if !(0.0..=MAX_SMOOTHING_WEIGHT).contains(&value) {
            return Err(ConfigError::OutOfRange {
                field: field.into(),
                value: f64::from(value),
                accepted: "[0, 1000] (0: off)",
            });
        }
    }
    let std = p.smooth_spatial_std;
    let (above_low, accepted) = if p.smooth_spatial > 0.0 {
        (std > 0.0, "(0, 10] when ppo.smooth_spatial > 0")
    } else {
        (std >= 0.0, "[0, 10]")
    };
    if !(above_low && std <= MAX_SMOOTHING_STD) {
        return Err(ConfigError::OutOfRange {
            field: "ppo.smooth_spatial_std".into(),
            value: f64::from(std),
            accepted,
        });
    }
    for (field, value) in [("ppo.gamma", p.gamma), ("ppo.gae_lambda", p.gae_lambda)] {
        if !(0.0..=1.0).contains(&value) {
            return Err(ConfigError::OutOfRange {
                field: field.into(),
                value,
                accepted: "[0, 1]",
            });
        }
    }
    Ok(())
}

fn one_step() -> usize {
    1
}

fn one_member() -> usize {
    1
}

/// The emulator section's per-observation entries against the env's observation.
fn validate_emulator_for(
    e: &EmulatorSection,
    env: &hisrl_envs::env::HalfCarEnv,
) -> Result<(), ConfigError> {
    let obs_dim = hisrl_envs::env::Env::observation_space(env).dim();
    // (field, weights, what else is accepted)
    for (field, weights, or) in [
        ("emulator.cost_weights", &e.cost_weights, ""),
        (
            "emulator.change_weights",
            &e.change_weights,
            "; empty for none",
        ),
    ] {
        let optional_and_empty = !or.is_empty() && weights.is_empty();
        if weights.len() != obs_dim && !optional_and_empty {
            return Err(ConfigError::Override {
                entry: field.into(),
                reason: format!(
                    "{} weights for {obs_dim} observation entries ({}){or}",
                    weights.len(),
                    env.observation_names().join(", ")
                ),
            });
        }
    }
    if let Some(&bad) = e.exogenous.iter().find(|&&i| i >= obs_dim) {
        return Err(ConfigError::OutOfRange {
            field: "emulator.exogenous".into(),
            value: bad as f64,
            accepted: "observation indices below the observation's length",
        });
    }
    Ok(())
}

fn validate_emulator(e: &EmulatorSection) -> Result<(), ConfigError> {
    positive(&[
        ("emulator.rounds", e.rounds as f64),
        ("emulator.collect_steps", e.collect_steps as f64),
        ("emulator.explore_hold", e.explore_hold as f64),
        ("emulator.emulator_epochs", e.emulator_epochs as f64),
        ("emulator.emulator_lr", f64::from(e.emulator_lr)),
        ("emulator.minibatch_size", e.minibatch_size as f64),
        ("emulator.horizon", e.horizon as f64),
        ("emulator.fit_horizon", e.fit_horizon as f64),
        ("emulator.controller_steps", e.controller_steps as f64),
        ("emulator.controller_lr", f64::from(e.controller_lr)),
        ("emulator.max_grad_norm", f64::from(e.max_grad_norm)),
    ])?;
    non_negative(&[
        ("emulator.explore_std", e.explore_std),
        ("emulator.action_penalty", e.action_penalty),
        ("emulator.rate_penalty", e.rate_penalty),
    ])?;
    for (field, weights) in [
        ("emulator.cost_weights", &e.cost_weights),
        ("emulator.change_weights", &e.change_weights),
    ] {
        if let Some(w) = weights.iter().find(|w| !(**w >= 0.0 && w.is_finite())) {
            return Err(ConfigError::Negative {
                field: field.into(),
                value: f64::from(*w),
            });
        }
    }
    if !(1..=16).contains(&e.ensemble) {
        return Err(ConfigError::OutOfRange {
            field: "emulator.ensemble".into(),
            value: e.ensemble as f64,
            accepted: "1 to 16 members",
        });
    }
    if !(0.0..0.9).contains(&e.holdout_fraction) {
        return Err(ConfigError::OutOfRange {
            field: "emulator.holdout_fraction".into(),
            value: e.holdout_fraction,
            accepted: "[0, 0.9)",
        });
    }
    if let Some(&w) = e.emulator_hidden.iter().find(|w| **w == 0 || **w % 4 != 0) {
        return Err(ConfigError::OutOfRange {
            field: "emulator.emulator_hidden".into(),
            value: w as f64,
            accepted: "positive multiples of 4",
        });
    }
    Ok(())
}

impl NetworkSection {
    /// The initialisation scheme (`he_init`: He, else Glorot).
    pub fn init_scheme(&self) -> InitScheme {
        if self.he_init {
            InitScheme::He
        } else {
            InitScheme::Glorot
        }
    }
}

impl PpoSection {
    /// Steps of one rollout over `num_envs` environments.
    pub fn batch_size(&self, num_envs: usize) -> usize {
        num_envs * self.rollout_steps
    }
}

/// Hidden widths: positive multiples of 4.
fn widths(field: &str, widths: &[usize]) -> Result<(), ConfigError> {
    match widths.iter().find(|w| **w == 0 || **w % 4 != 0) {
        Some(&w) => Err(ConfigError::OutOfRange {
            field: field.into(),
            value: w as f64,
            accepted: "positive multiples of 4",
        }),
        None => Ok(()),
    }
}

fn positive(fields: &[(&str, f64)]) -> Result<(), ConfigError> {
    for &(field, value) in fields {
        if !(value > 0.0 && value.is_finite()) {
            return Err(ConfigError::NotPositive {
                field: field.into(),
                value,
            });
        }
    }
    Ok(())
}

fn non_negative(fields: &[(&str, f32)]) -> Result<(), ConfigError> {
    for &(field, value) in fields {
        if !(value >= 0.0 && value.is_finite()) {
            return Err(ConfigError::Negative {
                field: field.into(),
                value: f64::from(value),
            });
        }
    }
    Ok(())
}
