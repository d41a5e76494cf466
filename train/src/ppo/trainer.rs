//! The PPO training loop: rollouts from the `VecEnv` acted on by the frozen actor, GAE,
//! clipped-objective updates in minibatches × epochs on burn autodiff, Adam with global-norm
//! clipping and linear LR annealing; scalars, held-out evaluation and checkpoints on the way.
//!
//! Reproducibility: every random number comes from the config seed (network init, the
//! trainer's ChaCha8 stream for action noise and minibatch order, the training roads), and the
//! environments restart their episodes at every checkpoint boundary from a seed derived from
//! the update index. A run resumed from a checkpoint therefore continues exactly as the
//! uninterrupted run would (same bits), on any thread count.
use std::collections::VecDeque;
use std::path::PathBuf;
use std::time::Instant;

use burn::tensor::{Device, Tensor, TensorData};
use hisrl_envs::controllers::{Controller, PlantView};
use hisrl_envs::env::{env_config, EnvConfig, HisEnv, PinnedEnv, RunningMeanVar, VecEnv};
use hisrl_envs::policy::{PolicyFile, QnnPolicy};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::loss::{ppo_loss, LossCoefficients, LossStats, Minibatch};
use super::rollout::Rollout;
use crate::adam::Adam;
use crate::agent::{AgentParams, AgentShape};
use crate::checkpoint::{Checkpoint, RngState, TrainerState, STATE_FORMAT, STATE_VERSION};
use crate::config::{PpoSection, TrainConfig};
use crate::evaluation::{EvalResult, Evaluator};
use crate::export::{export_policy, Provenance};
use crate::flat::values;
use crate::logging::ScalarLog;
use crate::progress::Progress;
use crate::seeds;
use crate::TrainError;
use hisrl_envs::ConfigError;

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
    /// The last held-out evaluation.
    pub eval: Option<EvalResult>,
    /// Environment steps taken.
    pub global_step: u64,
    /// Training wall time [s].
    pub wall_seconds: f64,
}

/// A PPO run.
pub struct PpoTrainer {
    cfg: TrainConfig,
    ppo: PpoSection,
    env: PinnedEnv,
    paths: RunPaths,
    git_commit: Option<String>,
    envs: VecEnv<HisEnv>,
    params: AgentParams,
    flat: Vec<f32>,
    adam: Adam,
    obs_rms: RunningMeanVar,
    ret_rms: RunningMeanVar,
    rng: ChaCha8Rng,
    global_step: u64,
    update: u64,
    wall_seconds: f64,
    ret_acc: Vec<f64>,
    prev_done: Vec<bool>,
    fresh_process: bool,
    rollout: Rollout,
    episodes: VecDeque<(f64, usize)>,
    evaluator: Evaluator,
    last_eval: Option<EvalResult>,
}

fn rng_state(rng: &ChaCha8Rng) -> RngState {
    RngState {
        seed: rng.get_seed().iter().map(|b| format!("{b:02x}")).collect(),
        stream: rng.get_stream(),
        word_pos: rng.get_word_pos().to_string(),
    }
}

fn rng_from_state(s: &RngState) -> Option<ChaCha8Rng> {
    if s.seed.len() != 64 {
        return None;
    }
    let mut seed = [0u8; 32];
    for (i, b) in seed.iter_mut().enumerate() {
        *b = u8::from_str_radix(s.seed.get(2 * i..2 * i + 2)?, 16).ok()?;
    }
    let mut rng = ChaCha8Rng::from_seed(seed);
    rng.set_stream(s.stream);
    rng.set_word_pos(s.word_pos.parse().ok()?);
    Some(rng)
}

fn tensor2(v: &[f32], rows: usize, cols: usize, device: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(v.to_vec(), [rows, cols]), device)
}

impl PpoTrainer {
    /// A fresh run of `cfg`.
    pub fn new(
        cfg: TrainConfig,
        paths: RunPaths,
        git_commit: Option<String>,
    ) -> Result<Self, TrainError> {
        let env_cfg = env_config(&cfg.env.id, &cfg.env.set)?;
        let probe = HisEnv::new(env_cfg.clone())?;
        let shape = AgentShape {
            obs_dim: hisrl_envs::env::Env::observation_space(&probe).dim(),
            act_dim: hisrl_envs::env::Env::action_space(&probe).dim(),
            actor_hidden: cfg.network.actor_hidden.clone(),
            critic_hidden: cfg.network.critic_hidden.clone(),
        };
        let params = AgentParams::initialise(
            shape,
            cfg.seed,
            cfg.network.init_scheme(),
            cfg.network.actor_output_gain,
            cfg.network.init_log_std,
        );
        let rng = ChaCha8Rng::seed_from_u64(seeds::derive(cfg.seed, seeds::TRAINER));
        let adam = Adam::new(params.len());
        let obs_dim = params.shape.obs_dim;
        Self::assemble(
            cfg,
            env_cfg,
            paths,
            git_commit,
            params,
            adam,
            TrainerState {
                format: STATE_FORMAT.into(),
                version: STATE_VERSION,
                global_step: 0,
                update: 0,
                obs_rms: RunningMeanVar::new(obs_dim),
                ret_rms: RunningMeanVar::new(1),
                rng: rng_state(&rng),
                wall_seconds: 0.0,
            },
        )
    }

    /// Continues the run saved in `ckpt`, writing to `paths`.
    pub fn resume(
        ckpt: Checkpoint,
        paths: RunPaths,
        git_commit: Option<String>,
    ) -> Result<Self, TrainError> {
        let env_cfg = env_config(&ckpt.config.env.id, &ckpt.config.env.set)?;
        let hash = HisEnv::new(env_cfg.clone())?.config_hash();
        if ckpt.policy.env_config_hash != hash {
            return Err(TrainError::Checkpoint(
                crate::checkpoint::CheckpointError::Invalid {
                    path: ckpt.dir.join("policy.json"),
                    reason: format!(
                        "trained on another {} (env hash {} ≠ today's {}: the preset or the env \
                         changed since, or the checkpoint predates env pinning); start a new run",
                        env_cfg.id, ckpt.policy.env_config_hash, hash
                    ),
                },
            ));
        }
        Self::assemble(
            ckpt.config,
            env_cfg,
            paths,
            git_commit,
            ckpt.params,
            ckpt.adam,
            ckpt.state,
        )
    }

    fn assemble(
        cfg: TrainConfig,
        env_cfg: EnvConfig,
        paths: RunPaths,
        git_commit: Option<String>,
        params: AgentParams,
        adam: Adam,
        state: TrainerState,
    ) -> Result<Self, TrainError> {
        let rng = rng_from_state(&state.rng).ok_or_else(|| {
            TrainError::Checkpoint(crate::checkpoint::CheckpointError::Invalid {
                path: paths.checkpoint_dir.join("state.json"),
                reason: "rng state is not a ChaCha8 position".into(),
            })
        })?;
        let envs = (0..cfg.env.num_envs)
            .map(|_| HisEnv::new(env_cfg.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let env = envs[0].pinned(&cfg.env.set);
        let envs = VecEnv::new(envs, cfg.env.threads)?;
        let n = cfg.env.num_envs;
        let ppo = cfg.ppo.clone().ok_or_else(|| ConfigError::Override {
            entry: format!("algorithm={:?}", cfg.algorithm),
            reason: "the PPO trainer needs a [ppo] section".into(),
        })?;
        let rollout = Rollout::new(
            n,
            ppo.rollout_steps,
            params.shape.obs_dim,
            params.shape.act_dim,
        );
        Ok(Self {
            evaluator: Evaluator::new(&env_cfg, cfg.eval.episodes, cfg.eval.seed)?,
            flat: params.to_flat(),
            env,
            paths,
            git_commit,
            envs,
            params,
            adam,
            obs_rms: state.obs_rms,
            ret_rms: state.ret_rms,
            rng,
            global_step: state.global_step,
            update: state.update,
            wall_seconds: state.wall_seconds,
            ret_acc: vec![0.0; n],
            prev_done: vec![false; n],
            fresh_process: true,
            rollout,
            episodes: VecDeque::new(),
            last_eval: None,
            ppo,
            cfg,
        })
    }

    /// The resolved configuration.
    pub fn config(&self) -> &TrainConfig {
        &self.cfg
    }

    /// Steps of one rollout over all environments.
    fn batch_size(&self) -> usize {
        self.ppo.batch_size(self.cfg.env.num_envs)
    }

    /// Updates per checkpoint (the environments restart their episodes at each boundary).
    fn checkpoint_interval(&self) -> u64 {
        let every = self.cfg.checkpoint.every_steps;
        if every == 0 {
            u64::MAX
        } else {
            every.div_ceil(self.batch_size() as u64).max(1)
        }
    }

    fn eval_interval(&self) -> u64 {
        let every = self.cfg.eval.every_steps;
        if every == 0 {
            u64::MAX
        } else {
            every.div_ceil(self.batch_size() as u64).max(1)
        }
    }

    /// The frozen actor with the current normaliser and metadata.
    pub fn policy_file(&self) -> PolicyFile {
        export_policy(
            &self.params.actor,
            self.params.shape.act_dim,
            &self.env,
            self.evaluator.observation_names(),
            &self.obs_rms,
            &self.cfg,
            Provenance {
                algorithm: "ppo",
                steps: self.global_step,
                git_commit: self.git_commit.clone(),
            },
        )
    }

    fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            dir: self.paths.checkpoint_dir.clone(),
            config: self.cfg.clone(),
            params: self.params.clone(),
            adam: self.adam.clone(),
            state: TrainerState {
                format: STATE_FORMAT.into(),
                version: STATE_VERSION,
                global_step: self.global_step,
                update: self.update,
                obs_rms: self.obs_rms.clone(),
                ret_rms: self.ret_rms.clone(),
                rng: rng_state(&self.rng),
                wall_seconds: self.wall_seconds,
            },
            policy: self.policy_file(),
        }
    }

    /// Trains to `total_steps` (or stops after update `stop_after`, as a kill between
    /// checkpoints would), logging to `paths.log_dir` and checkpointing on the way.
    pub fn run(&mut self, stop_after: Option<u64>) -> Result<RunOutcome, TrainError> {
        let mut log = ScalarLog::open(&self.paths.log_dir)?;
        let updates = self.cfg.total_steps.div_ceil(self.batch_size() as u64);
        // whole rollouts: the run ends at the first multiple of the batch ≥ total_steps
        let mut progress = Progress::new(updates * self.batch_size() as u64, self.global_step);
        let mut last_checkpoint = None;
        let ckpt_every = self.checkpoint_interval();
        let eval_every = self.eval_interval();
        while self.update < updates {
            if stop_after.is_some_and(|s| self.update >= s) {
                break;
            }
            let started = Instant::now();
            self.collect()?;
            let stats = self.learn(updates);
            self.update += 1;
            let elapsed = started.elapsed().as_secs_f64();
            self.wall_seconds += elapsed;
            let sps = self.batch_size() as f64 / elapsed.max(1e-9);
            self.log_update(&mut log, &stats, sps)?;
            let last = self.update == updates;
            if self.update % eval_every == 0 || last {
                let e = self.evaluate()?;
                let step = self.global_step;
                e.log(&mut log, step)?;
                self.last_eval = Some(e);
                progress.note(&format!(
                    "step {step}: validation rms_acc_w {:.3} m/s² ({:+.1} % vs passive)",
                    e.rms_acc_w,
                    -100.0 * e.improvement_vs_passive
                ));
            }
            if self.update % ckpt_every == 0 || last {
                let dir = self
                    .checkpoint()
                    .save(&self.paths.checkpoint_dir, self.cfg.checkpoint.keep_last)?;
                progress.note(&format!("checkpoint {}", dir.display()));
                last_checkpoint = Some(dir);
            }
            log.flush()?;
            let ret =
                self.episodes.iter().map(|e| e.0).sum::<f64>() / self.episodes.len().max(1) as f64;
            progress.set(
                self.global_step,
                sps,
                (!self.episodes.is_empty()).then_some(ret),
            );
        }
        progress.finish();
        Ok(RunOutcome {
            policy: self.policy_file(),
            checkpoint: last_checkpoint,
            eval: self.last_eval,
            global_step: self.global_step,
            wall_seconds: self.wall_seconds,
        })
    }

    /// One rollout into `self.rollout`, values included.
    fn collect(&mut self) -> Result<(), TrainError> {
        let (n, t_max) = (self.cfg.env.num_envs, self.ppo.rollout_steps);
        let (d, a) = (self.params.shape.obs_dim, self.params.shape.act_dim);
        if self.fresh_process || self.update % self.checkpoint_interval() == 0 {
            self.envs.reset(seeds::derive(
                seeds::derive(self.cfg.seed, seeds::ROADS),
                self.update,
            ));
            self.prev_done.iter_mut().for_each(|p| *p = false);
            self.ret_acc.iter_mut().for_each(|r| *r = 0.0);
            self.fresh_process = false;
        }
        let mut actor = QnnPolicy::from_file(self.params.actor_file("", ""), "actor");
        let plant = PlantView {
            state: &[],
            road: [0.0; 2],
        };
        let std: Vec<f32> = self.params.log_std.iter().map(|l| l.exp()).collect();
        let log_norm: f32 = self.params.log_std.iter().sum::<f32>() + 0.918_938_5 * a as f32;
        let mut mu = vec![0.0f32; a];
        let mut actions = vec![0.0f32; n * a];
        let gamma = self.ppo.gamma;
        let r = &mut self.rollout;
        for t in 0..t_max {
            for i in 0..n {
                let k = t * n + i;
                let raw = &self.envs.obs[i * d..(i + 1) * d];
                if !self.prev_done[i] {
                    self.obs_rms.update(raw);
                }
                let o = &mut r.obs[k * d..(k + 1) * d];
                o.copy_from_slice(raw);
                self.obs_rms.normalize(o);
                actor.act(o, &plant, &mut mu);
                let mut log_prob = -log_norm;
                for j in 0..a {
                    let eps: f32 = StandardNormal.sample(&mut self.rng);
                    let act = mu[j] + std[j] * eps;
                    actions[i * a + j] = act;
                    r.actions[k * a + j] = act;
                    log_prob -= 0.5 * eps * eps;
                }
                r.log_probs[k] = log_prob;
                r.valid[k] = !self.prev_done[i];
            }
            self.envs.step(&actions).map_err(|(i, e)| TrainError::Env {
                index: i,
                source: e,
            })?;
            for i in 0..n {
                let k = t * n + i;
                let done = self.envs.terminated[i] || self.envs.truncated[i];
                let mut reward = self.envs.rewards[i];
                if r.valid[k] {
                    if self.ppo.normalize_rewards {
                        self.ret_acc[i] = self.ret_acc[i] * gamma + reward;
                        self.ret_rms.update(&[self.ret_acc[i] as f32]);
                        reward = (reward / (self.ret_rms.var[0] + 1e-8).sqrt()).clamp(-10.0, 10.0);
                    }
                    if let Some(ep) = &self.envs.infos[i].episode {
                        self.episodes.push_back((ep.episode_return, ep.length));
                        if self.episodes.len() > 20 {
                            self.episodes.pop_front();
                        }
                    }
                }
                if done {
                    self.ret_acc[i] = 0.0;
                }
                r.rewards[k] = reward as f32;
                r.done[k] = r.valid[k] && done;
                r.terminated[k] = r.valid[k] && self.envs.terminated[i];
                self.prev_done[i] = done;
            }
            self.global_step += n as u64;
        }
        // values of every stored observation and of the observations after the last step
        let rows = n * t_max;
        let mut all = r.obs.clone();
        for i in 0..n {
            let mut o = self.envs.obs[i * d..(i + 1) * d].to_vec();
            self.obs_rms.normalize(&mut o);
            all.extend(o);
        }
        let device = Device::flex();
        let critic = self.params.module(&device).critic;
        let v = critic
            .forward_linear_output(tensor2(&all, rows + n, d, &device))
            .slice([0..rows + n, 0..1])
            .reshape([rows + n]);
        r.values.copy_from_slice(&values(v));
        r.compute_advantages(gamma, self.ppo.gae_lambda);
        Ok(())
    }

    /// Epochs × minibatches of clipped-PPO steps on the rollout; mean diagnostics.
    fn learn(&mut self, updates: u64) -> UpdateStats {
        let p = &self.ppo;
        let frac = if p.anneal_lr {
            1.0 - self.update as f32 / updates as f32
        } else {
            1.0
        };
        let lr = p.learning_rate * frac;
        let coeffs = LossCoefficients {
            clip: p.clip_coef,
            vf: p.vf_coef,
            ent: p.ent_coef,
            clip_value: p.clip_value_loss,
        };
        let device = Device::flex().autodiff();
        let r = &self.rollout;
        let (d, a) = (r.obs_dim, r.act_dim);
        let mut idx = r.valid_indices();
        let mut sum = LossStats::default();
        let mut grad_norm = 0.0;
        let mut count = 0usize;
        'epochs: for _ in 0..p.epochs {
            idx.shuffle(&mut self.rng);
            let mut epoch_kl = 0.0;
            let mut epoch_batches = 0;
            for chunk in idx.chunks(p.minibatch_size) {
                let mut mb = Minibatch {
                    size: chunk.len(),
                    ..Minibatch::default()
                };
                for &k in chunk {
                    mb.obs.extend_from_slice(&r.obs[k * d..(k + 1) * d]);
                    mb.actions.extend_from_slice(&r.actions[k * a..(k + 1) * a]);
                    mb.old_log_probs.push(r.log_probs[k]);
                    mb.advantages.push(r.advantages[k]);
                    mb.returns.push(r.returns[k]);
                    mb.old_values.push(r.values[k]);
                }
                if p.normalize_advantages && chunk.len() > 1 {
                    let m = mb.advantages.iter().sum::<f32>() / chunk.len() as f32;
                    let var = mb.advantages.iter().map(|x| (x - m).powi(2)).sum::<f32>()
                        / (chunk.len() - 1) as f32;
                    let s = var.sqrt() + 1e-8;
                    mb.advantages.iter_mut().for_each(|x| *x = (*x - m) / s);
                }
                let agent = self.params.module(&device);
                let (loss, stats) = ppo_loss(&agent, &mb, coeffs, &device);
                let grads = loss.backward();
                let mut g = self.params.gradient(&agent, &grads);
                grad_norm += self.adam.step(&mut self.flat, &mut g, lr, p.max_grad_norm);
                self.params.set_flat(&self.flat);
                sum.policy_loss += stats.policy_loss;
                sum.value_loss += stats.value_loss;
                sum.entropy += stats.entropy;
                sum.approx_kl += stats.approx_kl;
                sum.clipfrac += stats.clipfrac;
                count += 1;
                epoch_kl += stats.approx_kl;
                epoch_batches += 1;
            }
            if p.target_kl > 0.0 && epoch_kl / epoch_batches.max(1) as f32 > p.target_kl {
                break 'epochs;
            }
        }
        let c = count.max(1) as f32;
        // explained variance of the critic on this rollout
        let valid = r.valid_indices();
        let m = valid.len().max(1) as f64;
        let mean_ret = valid.iter().map(|&k| f64::from(r.returns[k])).sum::<f64>() / m;
        let var_ret = valid
            .iter()
            .map(|&k| (f64::from(r.returns[k]) - mean_ret).powi(2))
            .sum::<f64>()
            / m;
        let resid: Vec<f64> = valid
            .iter()
            .map(|&k| f64::from(r.returns[k] - r.values[k]))
            .collect();
        let mean_res = resid.iter().sum::<f64>() / m;
        let var_res = resid.iter().map(|x| (x - mean_res).powi(2)).sum::<f64>() / m;
        UpdateStats {
            loss: LossStats {
                policy_loss: sum.policy_loss / c,
                value_loss: sum.value_loss / c,
                entropy: sum.entropy / c,
                approx_kl: sum.approx_kl / c,
                clipfrac: sum.clipfrac / c,
            },
            explained_variance: if var_ret > 0.0 {
                1.0 - var_res / var_ret
            } else {
                f64::NAN
            },
            learning_rate: lr,
            grad_norm: grad_norm / c,
        }
    }

    fn log_update(
        &mut self,
        log: &mut ScalarLog,
        s: &UpdateStats,
        sps: f64,
    ) -> Result<(), TrainError> {
        let step = self.global_step;
        if !self.episodes.is_empty() {
            let n = self.episodes.len() as f64;
            let ret = self.episodes.iter().map(|e| e.0).sum::<f64>() / n;
            let len = self.episodes.iter().map(|e| e.1 as f64).sum::<f64>() / n;
            log.scalar("charts/episodic_return", ret, step)?;
            log.scalar("charts/episodic_length", len, step)?;
        }
        log.scalar("charts/SPS", sps, step)?;
        log.scalar("charts/learning_rate", f64::from(s.learning_rate), step)?;
        let std = self
            .params
            .log_std
            .iter()
            .map(|l| f64::from(l.exp()))
            .sum::<f64>()
            / self.params.log_std.len().max(1) as f64;
        log.scalar("charts/action_std", std, step)?;
        log.scalar("losses/policy_loss", f64::from(s.loss.policy_loss), step)?;
        log.scalar("losses/value_loss", f64::from(s.loss.value_loss), step)?;
        log.scalar("losses/entropy", f64::from(s.loss.entropy), step)?;
        log.scalar("losses/approx_kl", f64::from(s.loss.approx_kl), step)?;
        log.scalar("losses/clipfrac", f64::from(s.loss.clipfrac), step)?;
        if s.explained_variance.is_finite() {
            log.scalar("losses/explained_variance", s.explained_variance, step)?;
        }
        log.scalar("losses/grad_norm", f64::from(s.grad_norm), step)?;
        Ok(())
    }

    /// The deterministic policy and the passive car on the held-out roads.
    pub fn evaluate(&mut self) -> Result<EvalResult, TrainError> {
        let policy = self.policy_file();
        Ok(self.evaluator.evaluate(policy)?)
    }
}

/// Mean diagnostics of one update.
#[derive(Clone, Copy, Debug)]
struct UpdateStats {
    loss: LossStats,
    explained_variance: f64,
    learning_rate: f32,
    grad_norm: f32,
}
