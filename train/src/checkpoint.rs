//! Checkpoints: `checkpoints/<run>/step_<N>/` holding the agent (`agent.bpk`, burn), the
//! optimiser (`optimizer.json`: Adam's moments keyed by parameter path), the trainer state (`state.json`: counters, observation and
//! return normalisers, RNG position), the resolved config (`config.toml`) and the frozen
//! actor (`policy.json`); plus `latest` naming the newest complete one.
//!
//! Each is written into a hidden temporary directory and renamed into place, then `latest`
//! is replaced the same way, so a process killed at any moment leaves the last complete
//! checkpoint loadable; leftover temporaries are ignored and cleaned up. Loading checks every
//! file and names the one (and the tensor) that is missing, corrupt or does not fit.
use std::path::{Path, PathBuf};

use burn::module::Module;
use burn::tensor::Device;
use hisrl_envs::env::RunningMeanVar;
use hisrl_envs::policy::PolicyFile;
use hisrl_study::factory::checkpoint_step;
use hisrl_study::StudyError;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::adam::Adam;
use crate::agent::{Agent, AgentConfig};
use crate::config::TrainConfig;

/// Format tag of `state.json`.
pub const STATE_FORMAT: &str = "hisrl-checkpoint";
/// Version of the checkpoint layout.
pub const STATE_VERSION: u32 = 1;

/// Why a checkpoint could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// A file or directory could not be read or written.
    #[error("checkpoint file {path:?}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A burn record (`.bpk`) that cannot be written or read.
    #[error("checkpoint file {path:?}: {what}")]
    Record {
        /// The file.
        path: PathBuf,
        /// What was being done.
        what: &'static str,
        /// burn's cause.
        #[source]
        source: burn::store::RecordError,
    },
    /// A file that is corrupt, truncated or does not fit the run.
    #[error("checkpoint file {path:?}: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// Position of a ChaCha8 stream (seed, stream, word position), restorable exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RngState {
    /// Seed, 64 hex digits.
    pub seed: String,
    /// Stream number.
    pub stream: u64,
    /// Word position (decimal string: a u128).
    pub word_pos: String,
}

impl RngState {
    /// The position of `rng`.
    pub fn of(rng: &ChaCha8Rng) -> Self {
        Self {
            seed: rng.get_seed().iter().map(|b| format!("{b:02x}")).collect(),
            stream: rng.get_stream(),
            word_pos: rng.get_word_pos().to_string(),
        }
    }

    /// The stream at this position (`None`: not a ChaCha8 position).
    pub fn restore(&self) -> Option<ChaCha8Rng> {
        if self.seed.len() != 64 {
            return None;
        }
        let mut seed = [0u8; 32];
        for (i, b) in seed.iter_mut().enumerate() {
            *b = u8::from_str_radix(self.seed.get(2 * i..2 * i + 2)?, 16).ok()?;
        }
        let mut rng = ChaCha8Rng::from_seed(seed);
        rng.set_stream(self.stream);
        rng.set_word_pos(self.word_pos.parse().ok()?);
        Some(rng)
    }
}

/// Counters and statistics of a run between two updates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainerState {
    /// `hisrl-checkpoint`.
    pub format: String,
    /// Layout version.
    pub version: u32,
    /// Environment steps taken.
    pub global_step: u64,
    /// Updates (rollouts) done.
    pub update: u64,
    /// Observation normaliser.
    pub obs_rms: RunningMeanVar,
    /// Running variance of the discounted return (reward scaling).
    pub ret_rms: RunningMeanVar,
    /// The trainer's random stream (action noise, minibatch order).
    pub rng: RngState,
    /// Training wall time so far [s].
    pub wall_seconds: f64,
}

/// Everything a run resumes from.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// The directory it was read from or written to.
    pub dir: PathBuf,
    /// Resolved config.
    pub config: TrainConfig,
    /// The agent (on the training device).
    pub agent: Agent,
    /// Optimiser.
    pub adam: Adam,
    /// Counters and statistics.
    pub state: TrainerState,
    /// The frozen actor.
    pub policy: PolicyFile,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CheckpointError + '_ {
    move |source| CheckpointError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A [`CheckpointError::Invalid`] for `path`.
pub fn invalid(path: &Path, reason: impl ToString) -> CheckpointError {
    CheckpointError::Invalid {
        path: path.to_path_buf(),
        reason: reason.to_string(),
    }
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, CheckpointError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    serde_json::from_str(&text).map_err(|e| invalid(path, e))
}

/// Name of the step directory of `global_step`.
pub fn step_dir_name(global_step: u64) -> String {
    format!("step_{global_step:010}")
}

impl Checkpoint {
    /// Writes the checkpoint as `run_dir/step_<N>/` atomically, points `latest` at it and
    /// deletes all but the newest `keep_last` step directories; returns the step directory.
    pub fn save(&self, run_dir: &Path, keep_last: usize) -> Result<PathBuf, CheckpointError> {
        write_step_dir(run_dir, self.state.global_step, keep_last, |tmp| {
            let bpk = tmp.join("agent.bpk");
            self.agent
                .clone()
                .save_file(&bpk)
                .map_err(|source| CheckpointError::Record {
                    path: bpk.clone(),
                    what: "cannot write the agent",
                    source,
                })?;
            write_json(&tmp.join("optimizer.json"), &self.adam)?;
            write_json(&tmp.join("state.json"), &self.state)?;
            write_config(&tmp.join("config.toml"), &self.config)?;
            write_policy(&tmp.join("policy.json"), &self.policy)
        })
    }

    /// Reads the checkpoint at `path`: a run directory (its `latest`) or a step directory.
    pub fn load(path: &Path) -> Result<Self, CheckpointError> {
        let dir = resolve(path)?;
        let cfg_path = dir.join("config.toml");
        let text = std::fs::read_to_string(&cfg_path).map_err(io(&cfg_path))?;
        let config = TrainConfig::parse(&text, &cfg_path.display().to_string(), &[])
            .map_err(|e| invalid(&cfg_path, e))?;
        let state_path = dir.join("state.json");
        let Some(ppo) = config.ppo() else {
            return Err(invalid(
                &state_path,
                format!(
                    "a checkpoint of an {:?} run: resuming is for PPO runs (its policy.json evaluates like any other)",
                    config.algorithm.name()
                ),
            ));
        };
        let state: TrainerState = read_json(&state_path)?;
        if state.format != STATE_FORMAT || state.version != STATE_VERSION {
            return Err(invalid(
                &state_path,
                format!(
                    "format {:?} v{} is not {STATE_FORMAT:?} v{STATE_VERSION}",
                    state.format, state.version
                ),
            ));
        }
        let policy_path = dir.join("policy.json");
        let policy = PolicyFile::load(&policy_path).map_err(|e| invalid(&policy_path, e))?;
        let template = AgentConfig::for_run(&config, ppo, policy.obs_dim, policy.act_dim);
        let bpk = dir.join("agent.bpk");
        let agent = template
            .init(&Device::flex().autodiff())
            .try_load_file(&bpk)
            .map_err(|source| CheckpointError::Record {
                path: bpk.clone(),
                what: "does not hold this run's agent",
                source,
            })?;
        if !agent.is_finite() {
            return Err(invalid(&bpk, "a parameter is not finite"));
        }
        let opt_path = dir.join("optimizer.json");
        let adam: Adam = read_json(&opt_path)?;
        adam.check_fits(&agent).map_err(|e| invalid(&opt_path, e))?;
        let d = policy.obs_dim;
        if state.obs_rms.mean.len() != d || state.obs_rms.var.len() != d {
            return Err(invalid(
                &state_path,
                format!(
                    "obs_rms has {} entries, observations {d}",
                    state.obs_rms.mean.len()
                ),
            ));
        }
        Ok(Self {
            dir,
            config,
            agent,
            adam,
            state,
            policy,
        })
    }
}

/// Writes the resolved config.
pub fn write_config(path: &Path, config: &TrainConfig) -> Result<(), CheckpointError> {
    std::fs::write(path, config.to_toml()).map_err(io(path))
}

/// Writes the frozen policy.
pub fn write_policy(path: &Path, policy: &PolicyFile) -> Result<(), CheckpointError> {
    policy.save(path).map_err(|e| invalid(path, e))
}

/// Writes `run_dir/step_<global_step>/` atomically: `write` fills a hidden temporary
/// directory, which is renamed into place; then `latest` is replaced the same way and all but
/// the newest `keep_last` step directories (and leftover temporaries) are deleted.
pub fn write_step_dir(
    run_dir: &Path,
    global_step: u64,
    keep_last: usize,
    write: impl FnOnce(&Path) -> Result<(), CheckpointError>,
) -> Result<PathBuf, CheckpointError> {
    std::fs::create_dir_all(run_dir).map_err(io(run_dir))?;
    let name = step_dir_name(global_step);
    let dest = run_dir.join(&name);
    let latest = run_dir.join("latest");
    let current = std::fs::read_to_string(&latest).unwrap_or_default();
    if current.trim() == name && dest.join("state.json").exists() {
        // this very step is the latest complete checkpoint already (saved twice in one run)
        return Ok(dest);
    }
    let tmp = run_dir.join(format!(".tmp-{name}"));
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp).map_err(io(&tmp))?;
    }
    std::fs::create_dir_all(&tmp).map_err(io(&tmp))?;
    write(&tmp)?;
    if dest.exists() {
        // a step written after `latest` by a run killed before it moved `latest` on: set it
        // aside (pruned below) rather than delete it in place, so that no moment leaves a
        // half-deleted step directory; `latest` names an older step all along
        let aside = run_dir.join(format!(".tmp-old-{name}"));
        if aside.exists() {
            std::fs::remove_dir_all(&aside).map_err(io(&aside))?;
        }
        std::fs::rename(&dest, &aside).map_err(io(&dest))?;
    }
    std::fs::rename(&tmp, &dest).map_err(io(&dest))?;
    let latest_tmp = run_dir.join(".latest.tmp");
    std::fs::write(&latest_tmp, format!("{name}\n")).map_err(io(&latest_tmp))?;
    std::fs::rename(&latest_tmp, &latest).map_err(io(&latest))?;
    prune(run_dir, keep_last)?;
    Ok(dest)
}

/// Writes `value` as pretty JSON.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), CheckpointError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| invalid(path, e))?;
    std::fs::write(path, text).map_err(io(path))
}

/// The step directory `path` denotes (following a run directory's `latest`).
pub fn resolve(path: &Path) -> Result<PathBuf, CheckpointError> {
    if !path.exists() {
        return Err(invalid(path, "does not exist"));
    }
    match checkpoint_step(path) {
        Ok(Some(step)) => Ok(step),
        Ok(None) => Err(invalid(path, "is a file, not a checkpoint directory")),
        Err(StudyError::Checkpoint { path, reason }) => Err(invalid(&path, reason)),
        Err(other) => Err(invalid(path, other)),
    }
}

/// Deletes all but the newest `keep` step directories and any leftover temporaries.
fn prune(run_dir: &Path, keep: usize) -> Result<(), CheckpointError> {
    let mut steps = Vec::new();
    for entry in std::fs::read_dir(run_dir).map_err(io(run_dir))? {
        let entry = entry.map_err(io(run_dir))?;
        let name = entry.file_name().to_string_lossy().to_string();
        if name.starts_with("step_") {
            steps.push(name);
        } else if name.starts_with(".tmp-") {
            std::fs::remove_dir_all(entry.path()).map_err(io(&entry.path()))?;
        }
    }
    steps.sort();
    let excess = steps.len().saturating_sub(keep.max(1));
    for name in &steps[..excess] {
        let p = run_dir.join(name);
        std::fs::remove_dir_all(&p).map_err(io(&p))?;
    }
    Ok(())
}
