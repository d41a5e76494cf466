//! The PPO training loop, in the order of CleanRL's `ppo_continuous_action.py`: per update,
//! anneal the learning rate, collect a rollout from the `VecEnv` with the frozen actor
//! (`trainer/collect.rs`, `acting.rs`), compute GAE (`gae.rs`), then epochs × minibatches of the
//! clipped objective (`trainer/update.rs`, `minibatch.rs`, `loss.rs`) on burn autodiff with Adam
//! (`adam.rs`); log, evaluate on validation roads, checkpoint.
//!
//! Reproducibility: every random number comes from the config seed (network init, the
//! trainer's ChaCha8 stream for action noise and minibatch order, the training roads, one
//! stream per minibatch for the spatial-smoothness noise, `stream_seeds::spatial_noise`), and the
//! environments restart their episodes at every checkpoint boundary from a seed derived from
//! the update index. A run resumed from a checkpoint therefore continues exactly as the
//! uninterrupted run would (same bits), on any thread count.
use std::path::PathBuf;
use std::time::Instant;

use burn::tensor::Device;
use hisrl_envs::env::{env_config, Env, Mirror, PinnedEnv, RunningMeanVar, SuspensionEnv, VecEnv};
use hisrl_envs::policy::PolicyFile;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub use update::{MinibatchRecord, UpdateReport};

use super::episodes::EpisodeStats;
use super::normalize::{ObservationNormalizer, RewardScaler};
use super::profile::{Phase, PhaseTimes};
use super::rollout::Rollout;
use crate::adam::Adam;
use crate::agent::{Agent, AgentConfig};
use crate::checkpoint::{invalid, Checkpoint, RngState, TrainerState, STATE_FORMAT, STATE_VERSION};
use crate::config::{PpoSection, TrainConfig};
use crate::export::{export_policy, Provenance};
use crate::logging::ScalarLog;
use crate::progress::Progress;
use crate::stream_seeds;
use crate::validation::{EvalResult, Evaluator};
use crate::TrainError;
use hisrl_envs::ConfigError;

mod collect;
mod update;

/// Where a run writes.
#[derive(Clone, Debug)]
pub struct RunPaths {
    /// TensorBoard event files and `scalars.csv`.
    pub log_dir: PathBuf,
    /// `step_<N>/` checkpoints and `latest`.
    pub checkpoint_dir: PathBuf,
}

/// What a finished (or stopped) run leaves.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// The frozen actor at the end.
    pub policy: PolicyFile,
    /// The last checkpoint written.
    pub checkpoint: Option<PathBuf>,
    /// The last evaluation (validation roads).
    pub eval: Option<EvalResult>,
    /// Environment steps taken.
    pub global_step: u64,
    /// Training wall time [s].
    pub wall_seconds: f64,
}

/// Counters of a run.
#[derive(Clone, Copy, Debug, Default)]
struct Counters {
    global_step: u64,
    update: u64,
    wall_seconds: f64,
}

/// A PPO run.
pub struct PpoTrainer {
    cfg: TrainConfig,
    ppo: PpoSection,
    env: PinnedEnv,
    paths: RunPaths,
    git_commit: Option<String>,
    envs: VecEnv<SuspensionEnv>,
    /// The agent: the run's parameters, on the autodiff device.
    agent: Agent,
    adam: Adam,
    obs_norm: ObservationNormalizer,
    /// The env's mirror image, for a mirror-symmetric actor (`network.mirror`).
    mirror: Option<Mirror>,
    /// The env's rest observation, for an actor with no force at rest
    /// (`network.zero_at_rest`), and its normalisation at the last rollout's freeze.
    rest: Option<Vec<f32>>,
    rest_normalised: Option<Vec<f32>>,
    reward_scale: RewardScaler,
    rng: ChaCha8Rng,
    counters: Counters,
    /// Environments whose last step ended an episode: their next step is a reset step.
    resetting: Vec<bool>,
    /// Whether the environments still need their first reset in this process.
    fresh_process: bool,
    rollout: Rollout,
    episodes: EpisodeStats,
    evaluator: Evaluator,
    last_eval: Option<EvalResult>,
    /// The updates this process ran, in order.
    reports: Vec<UpdateReport>,
    /// Where this process's time went, by phase.
    times: PhaseTimes,
}

/// The training device (burn's Flex CPU backend with autodiff).
pub(super) fn device() -> Device {
    Device::flex().autodiff()
}

fn ppo_section(cfg: &TrainConfig) -> Result<PpoSection, TrainError> {
    cfg.ppo().cloned().ok_or_else(|| {
        TrainError::Config(ConfigError::Override {
            entry: format!("algorithm={:?}", cfg.algorithm.name()),
            reason: "the PPO trainer needs algorithm = \"ppo\"".into(),
        })
    })
}

impl PpoTrainer {
    /// A fresh run of `cfg`.
    pub fn new(
        cfg: TrainConfig,
        paths: RunPaths,
        git_commit: Option<String>,
    ) -> Result<Self, TrainError> {
        let ppo = ppo_section(&cfg)?;
        let probe = SuspensionEnv::new(env_config(&cfg.env.id, &cfg.env.set)?)?;
        let (d, a) = (probe.observation_space().dim(), probe.action_space().dim());
        let agent = AgentConfig::for_run(&cfg, &ppo, d, a).init(&device());
        let rng = ChaCha8Rng::seed_from_u64(stream_seeds::derive(cfg.seed, stream_seeds::TRAINER));
        let state = TrainerState {
            format: STATE_FORMAT.into(),
            version: STATE_VERSION,
            global_step: 0,
            update: 0,
            obs_rms: RunningMeanVar::new(d),
            ret_rms: RunningMeanVar::new(1),
            rng: RngState::of(&rng),
            wall_seconds: 0.0,
        };
        Self::assemble(cfg, paths, git_commit, agent, Adam::new(), state)
    }

    /// Continues the run saved in `ckpt`, writing to `paths`.
    pub fn resume(
        ckpt: Checkpoint,
        paths: RunPaths,
        git_commit: Option<String>,
    ) -> Result<Self, TrainError> {
        let env_cfg = env_config(&ckpt.config.env.id, &ckpt.config.env.set)?;
        let today = SuspensionEnv::new(env_cfg.clone())?.pinned(&ckpt.config.env.set);
        let difference = match &ckpt.policy.env {
            Some(pinned) => pinned.first_difference(&today),
            None => Some("the checkpoint predates env pinning".into()),
        };
        if let Some(difference) = difference {
            return Err(TrainError::Checkpoint(invalid(
                &ckpt.dir.join("policy.json"),
                format!(
                    "trained on another {} than today's ({difference}: the preset or the env \
                     changed since); start a new run",
                    env_cfg.id
                ),
            )));
        }
        Self::assemble(
            ckpt.config,
            paths,
            git_commit,
            ckpt.agent,
            ckpt.adam,
            ckpt.state,
        )
    }

    fn assemble(
        cfg: TrainConfig,
        paths: RunPaths,
        git_commit: Option<String>,
        agent: Agent,
        adam: Adam,
        state: TrainerState,
    ) -> Result<Self, TrainError> {
        let ppo = ppo_section(&cfg)?;
        let rng = state.rng.restore().ok_or_else(|| {
            TrainError::Checkpoint(invalid(
                &paths.checkpoint_dir.join("state.json"),
                "rng state is not a ChaCha8 position",
            ))
        })?;
        let env_cfg = env_config(&cfg.env.id, &cfg.env.set)?;
        let envs = (0..cfg.env.num_envs)
            .map(|_| SuspensionEnv::new(env_cfg.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let env = envs[0].pinned(&cfg.env.set);
        let mirror = cfg.network.mirror.then(|| envs[0].mirror()).transpose()?;
        let rest = cfg
            .network
            .zero_at_rest
            .then(|| envs[0].rest_observation())
            .transpose()?;
        let envs = VecEnv::new(envs, cfg.env.threads)?;
        let n = cfg.env.num_envs;
        Ok(Self {
            rollout: Rollout::new(n, ppo.rollout_steps, envs.obs_dim(), envs.act_dim()),
            evaluator: Evaluator::new(&env_cfg, cfg.eval.episodes, cfg.eval.seed)?,
            reward_scale: RewardScaler::new(state.ret_rms, ppo.gamma, n),
            obs_norm: ObservationNormalizer {
                rms: state.obs_rms,
                mirror: mirror.as_ref().map(|m| m.observation.clone()),
            },
            mirror,
            rest,
            rest_normalised: None,
            counters: Counters {
                global_step: state.global_step,
                update: state.update,
                wall_seconds: state.wall_seconds,
            },
            resetting: vec![false; n],
            fresh_process: true,
            episodes: EpisodeStats::default(),
            last_eval: None,
            reports: Vec::new(),
            times: PhaseTimes::default(),
            env,
            paths,
            git_commit,
            envs,
            agent,
            adam,
            rng,
            ppo,
            cfg,
        })
    }

    /// The resolved configuration.
    pub fn config(&self) -> &TrainConfig {
        &self.cfg
    }

    /// Where this process's time went so far, by phase [s].
    pub fn phase_times(&self) -> PhaseTimes {
        self.times
    }

    /// What each update this process ran did, in order (a resumed run's start after its
    /// checkpoint's).
    pub fn updates(&self) -> &[UpdateReport] {
        &self.reports
    }

    /// Steps of one rollout over all environments.
    fn batch_size(&self) -> u64 {
        self.ppo.batch_size(self.cfg.env.num_envs) as u64
    }

    /// Updates between two events every `steps` environment steps (`None`: never).
    fn interval(&self, steps: Option<u64>) -> u64 {
        steps.map_or(u64::MAX, |s| s.div_ceil(self.batch_size()).max(1))
    }

    /// The frozen actor with the current normaliser and metadata.
    pub fn policy_file(&self) -> PolicyFile {
        let mut file = export_policy(
            &self.agent.actor_layers(),
            self.envs.act_dim(),
            &self.env,
            self.evaluator.observation_names(),
            &self.obs_norm.rms,
            &self.cfg,
            Provenance {
                algorithm: "ppo",
                steps: self.counters.global_step,
                git_commit: self.git_commit.clone(),
            },
        );
        file.mirror = self.mirror.clone();
        file.rest_observation = self.rest.clone();
        file
    }

    fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            dir: self.paths.checkpoint_dir.clone(),
            config: self.cfg.clone(),
            agent: self.agent.clone(),
            adam: self.adam.clone(),
            state: TrainerState {
                format: STATE_FORMAT.into(),
                version: STATE_VERSION,
                global_step: self.counters.global_step,
                update: self.counters.update,
                obs_rms: self.obs_norm.rms.clone(),
                ret_rms: self.reward_scale.rms.clone(),
                rng: RngState::of(&self.rng),
                wall_seconds: self.counters.wall_seconds,
            },
            policy: self.policy_file(),
        }
    }

    /// Trains to `ppo.total_steps` (or stops after update `stop_after`, as a kill between
    /// checkpoints would), logging to `paths.log_dir` and checkpointing on the way.
    pub fn run(&mut self, stop_after: Option<u64>) -> Result<RunOutcome, TrainError> {
        let mut log = ScalarLog::open(&self.paths.log_dir, self.counters.global_step)?;
        let updates = self.ppo.total_steps.div_ceil(self.batch_size());
        let mut progress = Progress::new(updates * self.batch_size(), self.counters.global_step);
        let mut last_checkpoint = None;
        let ckpt_every = self.interval(self.ppo.checkpoint_every_steps);
        let eval_every = self.interval(self.ppo.eval_every_steps);
        while self.counters.update < updates {
            if stop_after.is_some_and(|s| self.counters.update >= s) {
                break;
            }
            let started = Instant::now();
            let lr = self.learning_rate(updates);
            self.collect()?;
            let lap = Instant::now();
            self.rollout
                .compute_advantages(self.ppo.gamma, self.ppo.gae_lambda);
            self.times.lap(Phase::Gae, lap);
            let stats = self.learn(lr);
            self.counters.update += 1;
            let elapsed = started.elapsed().as_secs_f64();
            self.counters.wall_seconds += elapsed;
            let sps = self.batch_size() as f64 / elapsed.max(1e-9);
            let lap = Instant::now();
            self.log_update(&mut log, &stats, sps)?;
            self.times.lap(Phase::Logging, lap);
            self.reports.push(stats);
            let (update, last) = (self.counters.update, self.counters.update == updates);
            if update % eval_every == 0 || last {
                let lap = Instant::now();
                let e = self.evaluate()?;
                self.times.lap(Phase::Evaluation, lap);
                let step = self.counters.global_step;
                e.log(&mut log, step)?;
                self.last_eval = Some(e);
                progress.note(&format!("step {step}: {}", e.summary()));
            }
            if update % ckpt_every == 0 || last {
                let lap = Instant::now();
                let dir = self
                    .checkpoint()
                    .save(&self.paths.checkpoint_dir, self.cfg.checkpoint.keep_last)?;
                self.times.lap(Phase::Checkpoint, lap);
                progress.note(&format!("checkpoint {}", dir.display()));
                last_checkpoint = Some(dir);
            }
            let lap = Instant::now();
            log.flush()?;
            self.times.lap(Phase::Logging, lap);
            progress.set(
                self.counters.global_step,
                sps,
                self.episodes.mean().map(|m| m.0),
            );
        }
        progress.finish();
        Ok(RunOutcome {
            policy: self.policy_file(),
            checkpoint: last_checkpoint,
            eval: self.last_eval,
            global_step: self.counters.global_step,
            wall_seconds: self.counters.wall_seconds,
        })
    }

    /// The learning rate of the coming update: linearly annealed to 0 over the run, or fixed.
    fn learning_rate(&self, updates: u64) -> f32 {
        let frac = if self.ppo.anneal_lr {
            1.0 - self.counters.update as f32 / updates as f32
        } else {
            1.0
        };
        self.ppo.learning_rate * frac
    }

    /// The deterministic policy and the uncontrolled suspension (zero force on this env's) on
    /// the validation roads.
    pub fn evaluate(&mut self) -> Result<EvalResult, TrainError> {
        let policy = self.policy_file();
        Ok(self.evaluator.evaluate(policy)?)
    }
}
