//! Running a controller in an environment over one episode, recording its trajectory and
//! metrics: the loop behind `simulate --controller`, `compare` and evaluation.
use crate::controllers::{Controller, PlantView};
use crate::env::{Env, EnvConfig, EnvError, EpisodeSpec, EpisodeSummary, HisEnv};
use crate::error::ConfigError;
use crate::scenario::TrajectoryRow;

/// A finished episode.
#[derive(Clone, Debug)]
pub struct EpisodeRecord {
    /// Return, length, metrics.
    pub summary: EpisodeSummary,
    /// Every control step from t = 0, when recording.
    pub rows: Vec<TrajectoryRow>,
    /// Why it terminated early, if it did.
    pub reason: Option<&'static str>,
}

/// Why an episode could not be run.
#[derive(Debug, thiserror::Error)]
pub enum EvaluateError {
    /// The episode's road could not be built.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The controller produced an action the environment refused.
    #[error("controller {controller} produced a bad action")]
    Action {
        /// Controller name.
        controller: String,
        /// The environment's complaint.
        #[source]
        source: EnvError,
    },
}

/// The held-out road episodes `seed, seed + 1, …`: classes cycled through the config's list,
/// speeds spread evenly over its range (held out: training roads have the top seed bit set).
pub fn held_out_specs(cfg: &EnvConfig, episodes: usize, seed: u64) -> Vec<EpisodeSpec> {
    let (lo, hi) = (cfg.road.speed[0], cfg.road.speed[1]);
    (0..episodes)
        .map(|i| EpisodeSpec {
            class: cfg.road.classes[i % cfg.road.classes.len()],
            speed: lo + (hi - lo) * (i as f64 + 0.5) / episodes as f64,
            road_seed: seed + i as u64,
        })
        .collect()
}

fn row(env: &HisEnv) -> TrajectoryRow {
    let sim = env.simulator();
    let x = sim.state();
    TrajectoryRow {
        t: sim.time(),
        heave: [x[0], x[1], x[2], x[3]],
        signals: sim.signals().clone(),
    }
}

/// Runs `controller` on `env` over the episode `spec` to its end; `record` keeps every step.
pub fn run_episode(
    env: &mut HisEnv,
    controller: &mut dyn Controller,
    spec: EpisodeSpec,
    record: bool,
) -> Result<EpisodeRecord, EvaluateError> {
    let mut obs = vec![0.0; env.observation_space().dim()];
    let mut action = vec![0.0; env.action_space().dim()];
    env.reset_to(spec, &mut obs)?;
    controller.reset();
    let mut rows = Vec::new();
    if record {
        rows.push(row(env));
    }
    loop {
        let (road, _) = env.road_now();
        let plant = PlantView {
            state: env.simulator().state(),
            road,
        };
        controller.act(&obs, &plant, &mut action);
        let t = env
            .step_into(&action, &mut obs)
            .map_err(|source| EvaluateError::Action {
                controller: controller.name(),
                source,
            })?;
        if record {
            rows.push(row(env));
        }
        if t.terminated || t.truncated {
            let summary = t.info.episode.unwrap_or_else(|| EpisodeSummary {
                episode_return: 0.0,
                length: 0,
                metrics: env.episode_metrics(),
            });
            return Ok(EpisodeRecord {
                summary,
                rows,
                reason: t.info.reason,
            });
        }
    }
}
