//! Evaluation during training: the deterministic policy and the passive controller on the
//! same validation roads (`eval.seed`…, inside `SeedSet::Validation`: never the test roads that
//! `compare`/`eval` report), mean ISO-weighted comfort and travel, early terminations.
use hisrl_envs::controllers::{Controller, Passive};
use hisrl_envs::env::{EnvConfig, HalfCarEnv};
use hisrl_envs::evaluate::{held_out_specs, run_episode, EvaluateError};
use hisrl_envs::policy::{PolicyFile, QnnPolicy};

use crate::logging::{LogError, ScalarLog};

/// Held-out evaluation of the deterministic policy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalResult {
    /// Mean ISO 2631 Wk-weighted body acceleration RMS [m/s²].
    pub rms_acc_w: f64,
    /// `1 − rms_acc_w / rms_acc_w(passive)` on the same roads.
    pub improvement_vs_passive: f64,
    /// Mean strut travel RMS, left and right [m].
    pub rms_travel: [f64; 2],
    /// The same for the passive controller [m].
    pub passive_rms_travel: [f64; 2],
    /// Episodes of the policy that ended early (travel limit, numerical failure).
    pub early_terminations: usize,
}

impl EvalResult {
    /// Records it as the `eval/*` scalars at environment step `step`.
    pub fn log(&self, log: &mut ScalarLog, step: u64) -> Result<(), LogError> {
        log.scalar("eval/rms_acc_w", self.rms_acc_w, step)?;
        log.scalar(
            "eval/improvement_vs_passive",
            self.improvement_vs_passive,
            step,
        )?;
        log.scalar("eval/rms_travel_l", self.rms_travel[0], step)?;
        log.scalar("eval/rms_travel_r", self.rms_travel[1], step)?;
        log.scalar(
            "eval/early_terminations",
            self.early_terminations as f64,
            step,
        )
    }
}

/// An evaluator with its own environment; the passive figures are computed once.
pub struct Evaluator {
    env: HalfCarEnv,
    cfg: EnvConfig,
    episodes: usize,
    seed: u64,
    passive: Option<(f64, [f64; 2])>,
}

impl Evaluator {
    /// `episodes` held-out roads from `seed` on `cfg`.
    pub fn new(cfg: &EnvConfig, episodes: usize, seed: u64) -> Result<Self, EvaluateError> {
        Ok(Self {
            env: HalfCarEnv::new(cfg.clone())?,
            cfg: cfg.clone(),
            episodes,
            seed,
            passive: None,
        })
    }

    /// The environment's observation entry names.
    pub fn observation_names(&self) -> &[String] {
        self.env.observation_names()
    }

    /// Mean `rms_acc_w`, mean travels and the number of early terminations.
    fn run(&mut self, ctl: &mut dyn Controller) -> Result<(f64, [f64; 2], usize), EvaluateError> {
        let specs = held_out_specs(&self.cfg, self.episodes, self.seed);
        let (mut acc, mut travel, mut ended) = (0.0, [0.0; 2], 0);
        for spec in &specs {
            let rec = run_episode(&mut self.env, ctl, *spec, false)?;
            ended += usize::from(rec.reason.is_some());
            let m = rec.summary.metrics;
            acc += m.rms_acc_w;
            travel[0] += m.rms_travel_l;
            travel[1] += m.rms_travel_r;
        }
        let k = specs.len() as f64;
        Ok((acc / k, [travel[0] / k, travel[1] / k], ended))
    }

    /// Evaluates the frozen `policy` against passive.
    pub fn evaluate(&mut self, policy: PolicyFile) -> Result<EvalResult, EvaluateError> {
        let passive = match self.passive {
            Some(p) => p,
            None => {
                let mut ctl = Passive::new(&self.env);
                let (acc, travel, _) = self.run(&mut ctl)?;
                self.passive = Some((acc, travel));
                (acc, travel)
            }
        };
        let mut policy = QnnPolicy::from_file(policy, "policy");
        let (acc, travel, ended) = self.run(&mut policy)?;
        Ok(EvalResult {
            rms_acc_w: acc,
            improvement_vs_passive: 1.0 - acc / passive.0,
            rms_travel: travel,
            passive_rms_travel: passive.1,
            early_terminations: ended,
        })
    }
}
