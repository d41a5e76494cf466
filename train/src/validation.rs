//! Evaluation during training: the deterministic policy and the uncontrolled suspension on the
//! same validation roads (`eval.seed`…, inside `SeedSet::Validation`: never the test roads that
//! `compare`/`eval` report), through the held-out runner every study uses; mean ISO-weighted
//! comfort and travel, the smoothness of the commanded action, early terminations, the mean
//! return and the score against `lqg`, the LQ optimum of the env's reward on the policy's
//! sensors (`hisrl_study::score`), where it can be designed.
use hisrl_control::Uncontrolled;
use hisrl_envs::env::{EnvConfig, EpisodeSpec, SuspensionEnv};
use hisrl_envs::metrics::Metric;
use hisrl_envs::policy::{PolicyFile, QnnPolicy};
use hisrl_envs::runner::EvaluateError;
use hisrl_study::factory::{build, ControllerName};
use hisrl_study::held_out::{run_roads, RoadRuns};

use crate::logging::{LogError, ScalarLog};

/// Held-out evaluation of the deterministic policy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalResult {
    /// Mean ISO 2631 Wk-weighted body acceleration RMS [m/s²].
    pub rms_acc_w: f64,
    /// `rms_acc_w / rms_acc_w(uncontrolled) − 1` on the same roads (negative = lower).
    pub change_vs_uncontrolled: f64,
    /// Mean strut travel RMS, left and right [m].
    pub rms_travel: [f64; 2],
    /// The same for the uncontrolled suspension [m].
    pub uncontrolled_rms_travel: [f64; 2],
    /// Mean CAPS smoothness score of the commanded action (`Metrics::smoothness`) [Hz].
    pub smoothness: f64,
    /// Episodes of the policy that ended early (travel limit, numerical failure).
    pub early_terminations: usize,
    /// Mean return of the policy's episodes [–].
    pub episode_return: f64,
    /// `(C_u − C)/(C_u − C_lqg)` of the mean episode costs (`None`: no `lqg` on this env, or
    /// it does not lower the uncontrolled cost).
    pub score: Option<f64>,
}

impl EvalResult {
    /// Its line in the trainer's progress: comfort, and the score where there is one.
    pub fn summary(&self) -> String {
        let score = self
            .score
            .map_or(String::new(), |s| format!("; score vs lqg {s:.3}"));
        format!(
            "validation rms_acc_w {:.3} m/s² ({:+.1} % vs uncontrolled), return {:.1}{score}",
            self.rms_acc_w,
            100.0 * self.change_vs_uncontrolled,
            self.episode_return
        )
    }

    /// Records it as the `eval/*` scalars at environment step `step`.
    pub fn log(&self, log: &mut ScalarLog, step: u64) -> Result<(), LogError> {
        log.scalar("eval/rms_acc_w", self.rms_acc_w, step)?;
        log.scalar(
            "eval/change_vs_uncontrolled",
            self.change_vs_uncontrolled,
            step,
        )?;
        log.scalar("eval/rms_travel_l", self.rms_travel[0], step)?;
        log.scalar("eval/rms_travel_r", self.rms_travel[1], step)?;
        log.scalar("eval/smoothness", self.smoothness, step)?;
        log.scalar("eval/return", self.episode_return, step)?;
        if let Some(score) = self.score {
            log.scalar("eval/score", score, step)?;
        }
        log.scalar(
            "eval/early_terminations",
            self.early_terminations as f64,
            step,
        )
    }
}

/// An evaluator with its own environment; the uncontrolled figures are computed once.
pub struct Evaluator {
    env: SuspensionEnv,
    specs: Vec<EpisodeSpec>,
    uncontrolled: Option<RoadRuns>,
    /// `lqg`'s mean episode cost on the roads, once run (`None` inside: no `lqg` here).
    lqg_cost: Option<Option<f64>>,
}

impl Evaluator {
    /// `episodes` held-out roads from `seed` on `cfg`.
    pub fn new(cfg: &EnvConfig, episodes: usize, seed: u64) -> Result<Self, EvaluateError> {
        Ok(Self {
            env: SuspensionEnv::new(cfg.clone())?,
            specs: hisrl_envs::seed_sets::held_out_specs(cfg, episodes, seed),
            uncontrolled: None,
            lqg_cost: None,
        })
    }

    /// `lqg`'s mean episode cost on the roads (run once), `None` where it cannot be designed
    /// (the full car, valves).
    fn lqg_cost(&mut self) -> Result<Option<f64>, EvaluateError> {
        if let Some(c) = self.lqg_cost {
            return Ok(c);
        }
        let cost = match build(&ControllerName::Lqg, &self.env, None) {
            Ok(mut lqg) => Some(
                run_roads(&mut self.env, lqg.as_mut(), &self.specs, false)?
                    .mean(Metric::EpisodeCost),
            ),
            Err(_) => None,
        };
        self.lqg_cost = Some(cost);
        Ok(cost)
    }

    /// The environment's observation entry names.
    pub fn observation_names(&self) -> &[String] {
        self.env.observation_names()
    }

    /// Evaluates the frozen `policy` against the uncontrolled suspension.
    pub fn evaluate(&mut self, policy: PolicyFile) -> Result<EvalResult, EvaluateError> {
        if self.uncontrolled.is_none() {
            let mut ctl = Uncontrolled::new(&self.env);
            self.uncontrolled = Some(run_roads(&mut self.env, &mut ctl, &self.specs, false)?);
        }
        let mut policy = QnnPolicy::from_file(policy, "policy");
        let runs = run_roads(&mut self.env, &mut policy, &self.specs, false)?;
        let c_u = self
            .uncontrolled
            .as_ref()
            .expect("computed above")
            .mean(Metric::EpisodeCost);
        let c = runs.mean(Metric::EpisodeCost);
        let returns = runs.returns.iter().map(|(g, _)| g).sum::<f64>() / runs.returns.len() as f64;
        let score = self
            .lqg_cost()?
            .filter(|&c_lq| c_u > c_lq)
            .map(|c_lq| (c_u - c) / (c_u - c_lq));
        let base = self.uncontrolled.as_ref().expect("computed above");
        let travel = |r: &RoadRuns| [r.mean(Metric::RmsTravelL), r.mean(Metric::RmsTravelR)];
        let acc = runs.mean(Metric::RmsAccW);
        Ok(EvalResult {
            rms_acc_w: acc,
            change_vs_uncontrolled: acc / base.mean(Metric::RmsAccW) - 1.0,
            rms_travel: travel(&runs),
            uncontrolled_rms_travel: travel(base),
            smoothness: runs.mean(Metric::Smoothness),
            early_terminations: runs.early_terminations(),
            episode_return: returns,
            score,
        })
    }
}
