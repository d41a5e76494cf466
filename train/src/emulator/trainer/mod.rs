//! The specialized-learning loop: per round, collect transitions with the current controller
//! plus held exploration noise, refit the emulator ensemble on everything collected, report its
//! held-out error against persistence over a range of horizons (choosing H by it when asked),
//! train the controller through it, evaluate on held-out roads and checkpoint (same
//! `policy.json` as PPO, so eval/compare treat both alike).
use std::path::PathBuf;
use std::time::Instant;

use burn::module::Module;
use burn::tensor::Device;
use hisrl_envs::env::{env_config, Env, PinnedEnv, RunningMeanVar, SuspensionEnv, VecEnv};
use hisrl_envs::policy::{PolicyFile, QnnPolicy};
use hisrl_envs::ConfigError;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

pub use accuracy::{horizon_below_persistence, report_horizons, EmulatorAccuracy, HorizonError};

use super::dataset::{collect, Dataset};
use super::model::Scales;
use crate::adam::{parameter_values, Adam};
use crate::checkpoint::{write_config, write_json, write_policy, write_step_dir};
use crate::config::{EmulatorSection, TrainConfig};
use crate::export::{export_policy, Provenance};
use crate::logging::ScalarLog;
use crate::ppo::{RunOutcome, RunPaths};
use crate::progress::Progress;
use crate::quaternion::{QuaternionMlp, QuaternionMlpConfig};
use crate::stream_seeds;
use crate::validation::{EvalResult, Evaluator};
use crate::TrainError;

mod accuracy;
mod fit;

/// `state.json` of an emulator checkpoint.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EmulatorState {
    /// `hisrl-emulator-checkpoint`.
    pub format: String,
    /// Rounds done.
    pub round: usize,
    /// Environment steps collected.
    pub global_step: u64,
    /// Observation normaliser.
    pub obs_rms: RunningMeanVar,
    /// One-step spread per entry.
    pub delta_std: Vec<f32>,
    /// The last accuracy report.
    pub accuracy: EmulatorAccuracy,
}

/// A specialized-learning run.
pub struct EmulatorTrainer {
    cfg: TrainConfig,
    es: EmulatorSection,
    env: PinnedEnv,
    paths: RunPaths,
    git_commit: Option<String>,
    envs: VecEnv<SuspensionEnv>,
    obs_dim: usize,
    act_dim: usize,
    /// The controller (the policy), on the autodiff device.
    controller: QuaternionMlp,
    controller_adam: Adam,
    /// The plant emulator's members, on the autodiff device.
    emulators: Vec<QuaternionMlp>,
    emulator_adams: Vec<Adam>,
    /// The controller's horizon H (`emulator.horizon`, or chosen by `auto_horizon`).
    horizon: usize,
    /// The control step [s].
    dt: f32,
    norm: RunningMeanVar,
    scales: Option<Scales>,
    rng: ChaCha8Rng,
    data: Dataset,
    holdout: Dataset,
    evaluator: Evaluator,
    global_step: u64,
    grad_step: u64,
    round: usize,
    accuracy: EmulatorAccuracy,
    /// 1 for the exogenous observation entries (`emulator.exogenous`), else 0.
    exogenous: Vec<f32>,
}

impl EmulatorTrainer {
    /// A fresh run of `cfg` (algorithm `emulator`).
    pub fn new(
        cfg: TrainConfig,
        paths: RunPaths,
        git_commit: Option<String>,
    ) -> Result<Self, TrainError> {
        let es = cfg
            .emulator()
            .cloned()
            .ok_or_else(|| ConfigError::Override {
                entry: format!("algorithm={:?}", cfg.algorithm.name()),
                reason: "the emulator trainer needs an [emulator] section".into(),
            })?;
        let env_cfg = env_config(&cfg.env.id, &cfg.env.set)?;
        let probe = SuspensionEnv::new(env_cfg.clone())?;
        let (obs_dim, act_dim) = (probe.observation_space().dim(), probe.action_space().dim());
        // the weights' lengths and the exogenous indices are checked by `TrainConfig::validate`
        let mut exogenous = vec![0.0; obs_dim];
        for &i in &es.exogenous {
            exogenous[i] = 1.0;
        }
        let device = Device::flex().autodiff();
        let scheme = cfg.network.init_scheme();
        let controller =
            QuaternionMlpConfig::new(obs_dim, cfg.network.actor_hidden.clone(), act_dim)
                .with_seed(cfg.seed)
                .with_scheme(scheme)
                .with_output_gain(cfg.network.actor_output_gain)
                .init(&device);
        let emu_in = obs_dim + 4 * act_dim.div_ceil(4);
        // member 0 from the single emulator's seed (one member is the paper's emulator)
        let emulators: Vec<QuaternionMlp> = (0..es.ensemble)
            .map(|m| {
                let seed = stream_seeds::derive(cfg.seed, stream_seeds::EMULATOR);
                let seed = if m == 0 {
                    seed
                } else {
                    stream_seeds::derive(seed, m as u64)
                };
                QuaternionMlpConfig::new(emu_in, es.emulator_hidden.clone(), obs_dim)
                    .with_seed(seed)
                    .with_scheme(scheme)
                    .init(&device)
            })
            .collect();
        let envs = (0..cfg.env.num_envs)
            .map(|_| SuspensionEnv::new(env_cfg.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let mut envs = VecEnv::new(envs, cfg.env.threads)?;
        envs.reset(stream_seeds::derive(cfg.seed, stream_seeds::ROADS));
        Ok(Self {
            controller_adam: Adam::new(),
            emulator_adams: (0..es.ensemble).map(|_| Adam::new()).collect(),
            controller,
            emulators,
            horizon: es.horizon,
            dt: env_cfg.episode.control_dt as f32,
            evaluator: Evaluator::new(&env_cfg, cfg.eval.episodes, cfg.eval.seed)?,
            rng: ChaCha8Rng::seed_from_u64(stream_seeds::derive(
                cfg.seed,
                stream_seeds::SPECIALIZED,
            )),
            norm: RunningMeanVar::new(obs_dim),
            scales: None,
            data: Dataset::new(obs_dim, act_dim),
            holdout: Dataset::new(obs_dim, act_dim),
            global_step: 0,
            grad_step: 0,
            round: 0,
            accuracy: EmulatorAccuracy::default(),
            exogenous,
            obs_dim,
            act_dim,
            envs,
            env: probe.pinned(&cfg.env.set),
            paths,
            git_commit,
            es,
            cfg,
        })
    }

    /// The resolved configuration.
    pub fn config(&self) -> &TrainConfig {
        &self.cfg
    }

    /// The controller's parameter values (visiting order).
    pub fn controller_params(&self) -> Vec<f32> {
        parameter_values(&self.controller)
    }

    /// The emulator members' parameter values (member by member, visiting order).
    pub fn emulator_params(&self) -> Vec<f32> {
        self.emulators.iter().flat_map(parameter_values).collect()
    }

    /// The last emulator accuracy report.
    pub fn accuracy(&self) -> &EmulatorAccuracy {
        &self.accuracy
    }

    /// The controller's horizon H now.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// The frozen controller with the normaliser and metadata.
    pub fn policy_file(&self) -> PolicyFile {
        export_policy(
            &self.controller.to_layers(),
            self.act_dim,
            &self.env,
            self.evaluator.observation_names(),
            &self.norm,
            &self.cfg,
            Provenance {
                algorithm: "emulator",
                steps: self.global_step,
                git_commit: self.git_commit.clone(),
            },
        )
    }

    /// Collects one round of transitions (the first round also fixes the normaliser).
    pub fn collect_round(&mut self) -> Result<(), TrainError> {
        let mut actor = QnnPolicy::from_file(
            {
                let mut f = self.policy_file();
                f.obs_norm = None;
                f
            },
            "controller",
        );
        let mut new = collect(
            &mut self.envs,
            &mut actor,
            &self.norm,
            self.es.explore_std,
            self.es.explore_hold,
            self.es.collect_steps,
            &mut self.rng,
        )?;
        self.global_step +=
            self.es.collect_steps.div_ceil(self.envs.len() as u64) * self.envs.len() as u64;
        let held = new.split_holdout(self.es.holdout_fraction);
        self.data.extend(new);
        self.holdout.extend(held);
        if self.scales.is_none() {
            self.norm = self.data.obs_stats();
            self.scales = Some(self.compute_scales());
        }
        Ok(())
    }

    fn compute_scales(&self) -> Scales {
        let d = self.obs_dim;
        let mean: Vec<f32> = self.norm.mean.iter().map(|m| *m as f32).collect();
        let std: Vec<f32> = self
            .norm
            .var
            .iter()
            .map(|v| (v + 1e-8).sqrt() as f32)
            .collect();
        let mut sum = vec![0.0f64; d];
        let mut count = 0usize;
        for s in &self.data.segments {
            let n = s.len(self.act_dim);
            for t in 0..n {
                for k in 0..d {
                    let a = (s.obs[t * d + k] - mean[k]) / std[k];
                    let b = (s.obs[(t + 1) * d + k] - mean[k]) / std[k];
                    sum[k] += f64::from(b - a).powi(2);
                }
                count += 1;
            }
        }
        Scales {
            delta_std: sum
                .iter()
                .map(|s| ((s / count.max(1) as f64).sqrt() as f32).max(1e-3))
                .collect(),
            obs_mean: mean,
            obs_std: std,
        }
    }

    fn normalised(&self, raw: &[f32]) -> Vec<f32> {
        let mut v = raw.to_vec();
        for o in v.chunks_mut(self.obs_dim) {
            self.norm.normalize(o);
        }
        v
    }

    fn save(&self) -> Result<PathBuf, TrainError> {
        let state = EmulatorState {
            format: "hisrl-emulator-checkpoint".into(),
            round: self.round,
            global_step: self.global_step,
            obs_rms: self.norm.clone(),
            delta_std: self
                .scales
                .as_ref()
                .map(|s| s.delta_std.clone())
                .unwrap_or_default(),
            accuracy: self.accuracy.clone(),
        };
        Ok(write_step_dir(
            &self.paths.checkpoint_dir,
            self.global_step,
            self.cfg.checkpoint.keep_last,
            |tmp| {
                // member 0 as `emulator.bpk` (a single emulator's name), the others numbered
                let names: Vec<String> = (0..self.emulators.len())
                    .map(|m| match m {
                        0 => "emulator.bpk".to_string(),
                        m => format!("emulator_{m}.bpk"),
                    })
                    .collect();
                let networks = std::iter::once(("controller.bpk", &self.controller))
                    .chain(names.iter().map(String::as_str).zip(&self.emulators));
                for (name, layers) in networks {
                    let p = tmp.join(name);
                    layers.clone().save_file(&p).map_err(|source| {
                        crate::checkpoint::CheckpointError::Record {
                            path: p.clone(),
                            what: "cannot write the network",
                            source,
                        }
                    })?;
                }
                write_json(&tmp.join("state.json"), &state)?;
                write_config(&tmp.join("config.toml"), &self.cfg)?;
                write_policy(&tmp.join("policy.json"), &self.policy_file())
            },
        )?)
    }

    /// All rounds: collect, refit, report accuracy, train the controller, evaluate, checkpoint.
    pub fn run(&mut self) -> Result<RunOutcome, TrainError> {
        // the emulator trainer always starts at step 0 (it does not resume)
        let mut log = ScalarLog::open(&self.paths.log_dir, 0)?;
        let total = self.es.collect_steps * self.es.rounds as u64;
        let mut progress = Progress::new(total, 0);
        let started = Instant::now();
        let mut eval: Option<EvalResult> = None;
        let mut checkpoint = None;
        for round in 0..self.es.rounds {
            self.collect_round()?;
            progress.set(
                self.global_step,
                self.global_step as f64 / started.elapsed().as_secs_f64().max(1e-9),
                None,
            );
            let fit = self.fit_emulator(&mut log)?;
            let step = self.global_step;
            let held_out = self.report_accuracy(&mut log, step)?;
            progress.note(&format!(
                "round {}: {} transitions, emulator loss {fit:.4}; {held_out}",
                round + 1,
                self.data.transitions(),
            ));
            let j = self.train_controller(&mut log)?;
            let e = self.evaluator.evaluate(self.policy_file())?;
            e.log(&mut log, step)?;
            progress.note(&format!(
                "round {}: controller objective {j:.4}; {}",
                round + 1,
                e.summary()
            ));
            eval = Some(e);
            self.round = round + 1;
            let dir = self.save()?;
            progress.note(&format!("checkpoint {}", dir.display()));
            checkpoint = Some(dir);
            log.flush()?;
        }
        progress.finish();
        Ok(RunOutcome {
            policy: self.policy_file(),
            checkpoint,
            eval,
            global_step: self.global_step,
            wall_seconds: started.elapsed().as_secs_f64(),
        })
    }
}
