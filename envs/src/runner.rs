//! Running a controller in an environment over one episode, recording its trajectory and
//! metrics: the loop behind `simulate --controller`, `compare` and evaluation.
use crate::controller::{Controller, PlantView};
use crate::env::{Env, EnvError, EpisodeSpec, EpisodeSummary, Plant, SuspensionEnv};
use crate::error::ConfigError;
use crate::physics::full_car::FullSignals;
use crate::scenario::TrajectoryRow;

/// One recorded control step of the full car.
#[derive(Clone, Debug, PartialEq)]
pub struct FullCarRow {
    /// Time [s].
    pub t: f64,
    /// `[z, θ, φ, x_fl, x_fr, x_rl, x_rr]` [m, rad, rad, m …] from equilibrium.
    pub q: [f64; 7],
    /// The step's signals.
    pub signals: FullSignals,
}

/// A finished episode.
#[derive(Clone, Debug)]
pub struct EpisodeRecord {
    /// Return, length, metrics.
    pub summary: EpisodeSummary,
    /// Every control step from t = 0, when recording a half car.
    pub rows: Vec<TrajectoryRow>,
    /// Every control step from t = 0, when recording a full car.
    pub full_rows: Vec<FullCarRow>,
    /// Why it terminated early, if it did.
    pub reason: Option<&'static str>,
    /// Fluid content per closed circuit at the start and the end [m³], when recording.
    pub circuit_contents: (Vec<f64>, Vec<f64>),
}

impl EpisodeRecord {
    /// Per recorded step of either car: `[t [s], body heave [m], roll [rad], the right (full
    /// car: front right) wheel's heave [m], body heave acceleration [m/s²]]`.
    pub fn body_trace(&self) -> Vec<[f64; 5]> {
        if self.full_rows.is_empty() {
            let half =
                |r: &TrajectoryRow| [r.t, r.heave[0], r.heave[1], r.heave[3], r.signals.acc_heave];
            self.rows.iter().map(half).collect()
        } else {
            let full = |r: &FullCarRow| [r.t, r.q[0], r.q[1], r.q[4], r.signals.acc_heave];
            self.full_rows.iter().map(full).collect()
        }
    }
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

/// The row of the car now into `rows` (a half car) or `full_rows` (a full car).
fn record_row(env: &SuspensionEnv, rows: &mut Vec<TrajectoryRow>, full_rows: &mut Vec<FullCarRow>) {
    match env.plant() {
        Plant::Half { sim, .. } => {
            let x = sim.state();
            rows.push(TrajectoryRow {
                t: sim.time(),
                heave: [x[0], x[1], x[2], x[3]],
                signals: sim.signals().clone(),
            });
        }
        Plant::Full { sim, .. } => {
            let x = sim.state();
            full_rows.push(FullCarRow {
                t: sim.time(),
                q: std::array::from_fn(|k| x[k]),
                signals: sim.signals().clone(),
            });
        }
    }
}

/// Runs `controller` on `env` over the episode `spec` to its end; `record` keeps every step.
pub fn run_episode(
    env: &mut SuspensionEnv,
    controller: &mut dyn Controller,
    spec: EpisodeSpec,
    record: bool,
) -> Result<EpisodeRecord, EvaluateError> {
    let mut obs = vec![0.0; env.observation_space().dim()];
    let mut action = vec![0.0; env.action_space().dim()];
    env.reset_to(spec, &mut obs)?;
    controller.reset();
    let (mut rows, mut full_rows) = (Vec::new(), Vec::new());
    let contents = |env: &SuspensionEnv| env.plant().circuit_contents();
    let mut circuit_contents = (Vec::new(), Vec::new());
    if record {
        record_row(env, &mut rows, &mut full_rows);
        circuit_contents.0 = contents(env);
    }
    loop {
        let road = env.road_heights();
        let plant = PlantView {
            state: env.plant().state(),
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
            record_row(env, &mut rows, &mut full_rows);
        }
        if t.terminated || t.truncated {
            let summary = t.info.episode.unwrap_or_else(|| EpisodeSummary {
                episode_return: 0.0,
                length: 0,
                metrics: env.episode_metrics(),
            });
            if record {
                circuit_contents.1 = contents(env);
            }
            return Ok(EpisodeRecord {
                summary,
                rows,
                full_rows,
                reason: t.info.reason,
                circuit_contents,
            });
        }
    }
}
