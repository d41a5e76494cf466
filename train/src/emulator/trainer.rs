//! The specialized-learning loop: per round, collect transitions with the current controller
//! plus held exploration noise, refit the emulator ensemble on everything collected, report its
//! held-out error against persistence over a range of horizons (choosing H by it when asked),
//! train the controller through it, evaluate on held-out roads and checkpoint (same
//! `policy.json` as PPO, so eval/compare treat both alike).
use std::path::PathBuf;
use std::time::Instant;

use burn::module::Module;
use burn::tensor::Device;
use hisrl_envs::env::{env_config, Env, HalfCarEnv, PinnedEnv, RunningMeanVar, VecEnv};
use hisrl_envs::policy::{PolicyFile, QnnPolicy};
use hisrl_envs::ConfigError;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::dataset::{collect, Dataset};
use super::model::{
    emulator_loss_and_grad, emulator_rollout_at, ControllerObjective, Scales, Windows,
};
use crate::adam::{parameter_values, Adam};
use crate::checkpoint::{write_config, write_json, write_policy, write_step_dir};
use crate::config::{EmulatorSection, EnsembleCost, TrainConfig};
use crate::evaluation::{EvalResult, Evaluator};
use crate::export::{export_policy, Provenance};
use crate::logging::ScalarLog;
use crate::ppo::{RunOutcome, RunPaths};
use crate::progress::Progress;
use crate::quaternion::{QuaternionMlp, QuaternionMlpConfig};
use crate::seeds;
use crate::TrainError;

/// The ensemble's held-out error after a number of steps (normalised observation units, mean
/// squared over the predicted entries).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HorizonError {
    /// Steps rolled, driven by the recorded actions.
    pub steps: usize,
    /// The ensemble mean's error.
    pub mse: f64,
    /// The members' own errors, averaged (each rolled alone; what the controller's cost sees
    /// with `ensemble_cost = "sample"`; equal to `mse` for one member).
    #[serde(default)]
    pub member_mse: f64,
    /// "No change" (`ô_{t+h} = o_t`).
    pub persistence_mse: f64,
    /// The members' disagreement: their variance about their mean (0 for one member).
    pub spread: f64,
}

/// The horizons the accuracy report rolls to for a controller horizon `horizon`: 1, 2, 5, 10,
/// 20, 40, 80, … up to `max(horizon, 40)`, with `horizon` itself among them.
pub fn report_horizons(horizon: usize) -> Vec<usize> {
    let last = horizon.max(40);
    let mut v: Vec<usize> = [1, 2, 5]
        .into_iter()
        .chain((0..).map(|k| 10 << k).take_while(|&h| h < last))
        .chain([horizon.max(1), last])
        .collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// The longest of `curve`'s horizons, at most `max`, up to which the error (`member`: the
/// members' own, else the ensemble mean's) stays below persistence's at every horizon (1 when
/// none does).
pub fn horizon_below_persistence(curve: &[HorizonError], max: usize, member: bool) -> usize {
    curve
        .iter()
        .take_while(|e| {
            let mse = if member { e.member_mse } else { e.mse };
            e.steps <= max && mse < e.persistence_mse
        })
        .last()
        .map_or(1, |e| e.steps)
}

/// Accuracy of the emulator on held-out episodes (normalised observation units).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EmulatorAccuracy {
    /// One-step mean squared error of the predicted next observation.
    pub one_step_mse: f64,
    /// The same for "no change" (`ô_{t+1} = o_t`): the skill baseline.
    pub one_step_persistence_mse: f64,
    /// Steps of the multi-step check.
    pub steps: usize,
    /// Mean squared error after `steps` steps driven by the recorded actions.
    pub multi_step_mse: f64,
    /// The same for "no change".
    pub multi_step_persistence_mse: f64,
    /// The error at each of [`report_horizons`]`(horizon)`.
    #[serde(default)]
    pub curve: Vec<HorizonError>,
    /// The controller's horizon H after this report (`emulator.auto_horizon` chooses it).
    #[serde(default)]
    pub horizon: usize,
}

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
    envs: VecEnv<HalfCarEnv>,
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
        let probe = HalfCarEnv::new(env_cfg.clone())?;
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
                let seed = seeds::derive(cfg.seed, seeds::EMULATOR);
                let seed = if m == 0 {
                    seed
                } else {
                    seeds::derive(seed, m as u64)
                };
                QuaternionMlpConfig::new(emu_in, es.emulator_hidden.clone(), obs_dim)
                    .with_seed(seed)
                    .with_scheme(scheme)
                    .init(&device)
            })
            .collect();
        let envs = (0..cfg.env.num_envs)
            .map(|_| HalfCarEnv::new(env_cfg.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let mut envs = VecEnv::new(envs, cfg.env.threads)?;
        envs.reset(seeds::derive(cfg.seed, seeds::ROADS));
        Ok(Self {
            controller_adam: Adam::new(),
            emulator_adams: (0..es.ensemble).map(|_| Adam::new()).collect(),
            controller,
            emulators,
            horizon: es.horizon,
            dt: env_cfg.episode.control_dt as f32,
            evaluator: Evaluator::new(&env_cfg, cfg.eval.episodes, cfg.eval.seed)?,
            rng: ChaCha8Rng::seed_from_u64(seeds::derive(cfg.seed, seeds::SPECIALIZED)),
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

    /// Refits every emulator member on all training transitions (`emulator_epochs` passes, each
    /// member in its own order); the members' mean loss of the last pass.
    pub fn fit_emulator(&mut self, log: &mut ScalarLog) -> Result<f32, TrainError> {
        let Some(scales) = self.scales.clone() else {
            return Ok(f32::NAN);
        };
        let device = Device::flex().autodiff();
        let horizon = self.es.fit_horizon;
        let mut starts = self.data.starts(horizon);
        let members = self.emulators.len();
        let mut last = 0.0;
        for _ in 0..self.es.emulator_epochs {
            let mut epoch = 0.0;
            for m in 0..members {
                starts.shuffle(&mut self.rng);
                let (mut sum, mut n) = (0.0, 0);
                for chunk in starts.chunks(self.es.minibatch_size) {
                    let (o, u) = self.data.windows(chunk, horizon);
                    let o: Vec<Vec<f32>> = o.iter().map(|oh| self.normalised(oh)).collect();
                    let windows = Windows {
                        obs: &o,
                        actions: &u,
                        batch: chunk.len(),
                    };
                    let (loss, grads) = emulator_loss_and_grad(
                        &self.emulators[m],
                        windows,
                        &self.exogenous,
                        &scales,
                        &device,
                    );
                    (self.emulators[m], _) = self.emulator_adams[m].step(
                        self.emulators[m].clone(),
                        &grads,
                        self.es.emulator_lr,
                        self.es.max_grad_norm,
                    );
                    sum += loss;
                    n += 1;
                }
                epoch += sum / n.max(1) as f32;
                self.grad_step += n as u64;
            }
            last = epoch / members as f32;
            log.scalar("emulator/train_loss", f64::from(last), self.grad_step)?;
        }
        Ok(last)
    }

    /// The ensemble's held-out error against persistence after 1, 2, 5, 10, 20, 40, … steps
    /// up to `max(horizon, 40)`, and its members' spread (`None` without held-out pieces of at
    /// least that length); with `auto_horizon` it also sets H from it.
    pub fn measure_accuracy(&mut self) -> Option<EmulatorAccuracy> {
        let scales = self.scales.clone()?;
        let device = Device::flex();
        let steps = self.es.horizon.max(40);
        let starts = self.holdout.starts(steps);
        let stride = (starts.len() / 2000).max(1);
        let picked: Vec<(usize, usize)> = starts.into_iter().step_by(stride).collect();
        if picked.is_empty() {
            return None;
        }
        let b = picked.len();
        let (window, actions) = self.holdout.windows(&picked, steps);
        let window: Vec<Vec<f32>> = window.iter().map(|o| self.normalised(o)).collect();
        let d = self.obs_dim;
        // over the entries the emulator predicts (the exogenous ones are recorded inputs)
        let predicted: Vec<bool> = self.exogenous.iter().map(|&m| m == 0.0).collect();
        let mse = |x: &[f32], y: &[f32]| {
            let (mut sum, mut count) = (0.0, 0usize);
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                if predicted[i % d] {
                    sum += f64::from(p - q).powi(2);
                    count += 1;
                }
            }
            sum / count.max(1) as f64
        };
        let windows = Windows {
            obs: &window,
            actions: &actions,
            batch: b,
        };
        let at = report_horizons(self.es.horizon);
        let roll = |members: &[QuaternionMlp]| {
            emulator_rollout_at(members, windows, &self.exogenous, &scales, &at, &device)
        };
        let mean = roll(&self.emulators);
        let each: Vec<Vec<Vec<f32>>> = if self.emulators.len() > 1 {
            self.emulators
                .iter()
                .map(|e| roll(std::slice::from_ref(e)))
                .collect()
        } else {
            Vec::new()
        };
        let curve: Vec<HorizonError> = at
            .iter()
            .enumerate()
            .map(|(i, &h)| {
                // the members' variance about their own mean trajectory at this horizon, and
                // their own errors
                let ensemble_mse = mse(&mean[i], &window[h]);
                let (spread, member_mse) = if each.is_empty() {
                    (0.0, ensemble_mse)
                } else {
                    let centre: Vec<f32> = (0..b * d)
                        .map(|k| each.iter().map(|m| m[i][k]).sum::<f32>() / each.len() as f32)
                        .collect();
                    let n = each.len() as f64;
                    (
                        each.iter().map(|m| mse(&m[i], &centre)).sum::<f64>() / n,
                        each.iter().map(|m| mse(&m[i], &window[h])).sum::<f64>() / n,
                    )
                };
                HorizonError {
                    steps: h,
                    mse: ensemble_mse,
                    member_mse,
                    persistence_mse: mse(&window[0], &window[h]),
                    spread,
                }
            })
            .collect();
        if self.es.auto_horizon {
            let member = self.es.ensemble_cost == EnsembleCost::Sample;
            self.horizon = horizon_below_persistence(&curve, self.es.horizon, member);
        }
        let one = curve[0];
        let last = curve[curve.len() - 1];
        Some(EmulatorAccuracy {
            one_step_mse: one.mse,
            one_step_persistence_mse: one.persistence_mse,
            steps,
            multi_step_mse: last.mse,
            multi_step_persistence_mse: last.persistence_mse,
            curve,
            horizon: self.horizon,
        })
    }

    /// `controller_steps` gradient steps of the controller through the frozen emulator; mean
    /// objective of the last 10 %.
    pub fn train_controller(&mut self, log: &mut ScalarLog) -> Result<f32, TrainError> {
        let Some(scales) = self.scales.clone() else {
            return Ok(f32::NAN);
        };
        let device = Device::flex().autodiff();
        let h = self.horizon;
        let starts = self.data.starts(h);
        if starts.is_empty() {
            return Ok(f32::NAN);
        }
        let members = self.emulators.len();
        let tail = (self.es.controller_steps / 10).max(1);
        let mut recent = 0.0;
        for step in 0..self.es.controller_steps {
            let rolled = match self.es.ensemble_cost {
                EnsembleCost::Sample if members > 1 => {
                    let m = self.rng.random_range(0..members);
                    &self.emulators[m..m + 1]
                }
                _ => &self.emulators[..],
            };
            let obj = ControllerObjective {
                emulators: rolled,
                scales: &scales,
                weights: &self.es.cost_weights,
                change_weights: &self.es.change_weights,
                dt: self.dt,
                action_penalty: self.es.action_penalty,
                rate_penalty: self.es.rate_penalty,
                horizon: h,
                act_dim: self.act_dim,
                exogenous: &self.exogenous,
            };
            let picked: Vec<(usize, usize)> = (0..self.es.minibatch_size)
                .map(|_| starts[self.rng.random_range(0..starts.len())])
                .collect();
            let (o, _) = self.data.windows(&picked, h);
            let o: Vec<Vec<f32>> = o.iter().map(|ok| self.normalised(ok)).collect();
            let (j, grads) =
                obj.loss_and_grad(&self.controller, &o, self.es.minibatch_size, &device);
            (self.controller, _) = self.controller_adam.step(
                self.controller.clone(),
                &grads,
                self.es.controller_lr,
                self.es.max_grad_norm,
            );
            self.grad_step += 1;
            if step % 20 == 0 {
                log.scalar("controller/objective", f64::from(j), self.grad_step)?;
            }
            if step + tail >= self.es.controller_steps {
                recent += j / tail as f32;
            }
        }
        Ok(recent)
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
            let held_out = match self.measure_accuracy() {
                Some(acc) => {
                    for e in &acc.curve {
                        for (tag, v) in [
                            ("mse", e.mse),
                            ("member_mse", e.member_mse),
                            ("persistence_mse", e.persistence_mse),
                            ("spread", e.spread),
                        ] {
                            log.scalar(&format!("emulator/{tag}_h{}", e.steps), v, step)?;
                        }
                    }
                    log.scalar("emulator/horizon", acc.horizon as f64, step)?;
                    for (tag, v) in [
                        ("emulator/one_step_mse", acc.one_step_mse),
                        (
                            "emulator/one_step_persistence_mse",
                            acc.one_step_persistence_mse,
                        ),
                        ("emulator/multi_step_mse", acc.multi_step_mse),
                        (
                            "emulator/multi_step_persistence_mse",
                            acc.multi_step_persistence_mse,
                        ),
                    ] {
                        log.scalar(tag, v, step)?;
                    }
                    let text = format!(
                        "held-out MSE one step {:.4} (no-change {:.4}), {} steps {:.4} (no-change {:.4}); H = {}",
                        acc.one_step_mse,
                        acc.one_step_persistence_mse,
                        acc.steps,
                        acc.multi_step_mse,
                        acc.multi_step_persistence_mse,
                        acc.horizon,
                    );
                    self.accuracy = acc;
                    text
                }
                None => format!(
                    "no held-out episode piece long enough to measure the emulator; H stays {}",
                    self.horizon
                ),
            };
            progress.note(&format!(
                "round {}: {} transitions, emulator loss {fit:.4}; {held_out}",
                round + 1,
                self.data.transitions(),
            ));
            let j = self.train_controller(&mut log)?;
            let e = self.evaluator.evaluate(self.policy_file())?;
            e.log(&mut log, step)?;
            progress.note(&format!(
                "round {}: controller objective {j:.4}; validation rms_acc_w {:.3} m/s² ({:+.1} % vs uncontrolled)",
                round + 1,
                e.rms_acc_w,
                100.0 * e.change_vs_uncontrolled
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
