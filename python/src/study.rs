//! The studies of `hisrl-study` for Python: the one bootstrap, the held-out runner with a
//! Python policy, and `compare` — so `hisrl.evaluate`, `hisrl.paired_change` and
//! `hisrl.compare` give exactly the numbers of `hisrl compare` and `hisrl eval`.
use std::collections::BTreeMap;
use std::path::PathBuf;

use hisrl_control::Uncontrolled;
use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::env::{env_config, SuspensionEnv};
use hisrl_envs::metrics::Metric;
use hisrl_study::compare::{compare as run_compare, CompareSpec};
use hisrl_study::factory::{self, ControllerName};
use hisrl_study::held_out::{run_roads, HeldOutRoads};
use hisrl_study::stats;
use hisrl_study::StudyError;
use numpy::{PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors;

/// A study error as `ValueError` (bad input) or `RuntimeError`.
fn study_error(e: StudyError) -> PyErr {
    match e {
        StudyError::Config(c) => errors::config(c),
        StudyError::Policy(p) => errors::policy(p),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// `(mean, low, high)` of a [`stats::Stat`].
fn triple(s: stats::Stat) -> (f64, f64, f64) {
    (s.mean, s.ci95[0], s.ci95[1])
}

/// Mean of `values` with its 95 % percentile bootstrap interval (2 000 ChaCha8 resamples of
/// `seed`): `(mean, low, high)`; `None` when there are none or one is not finite.
#[pyfunction]
pub fn bootstrap(values: Vec<f64>, seed: u64) -> Option<(f64, f64, f64)> {
    stats::bootstrap(&values, seed).map(triple)
}

/// Relative change `Σ values / Σ baseline − 1` over the same roads with its paired bootstrap
/// 95 % interval (resampling roads with `seed`): `(change, low, high)`; `None` when the lengths
/// differ or the baseline sums to 0 on all roads or on a resample.
#[pyfunction]
pub fn paired_change(values: Vec<f64>, baseline: Vec<f64>, seed: u64) -> Option<(f64, f64, f64)> {
    stats::paired_change(&values, &baseline, seed).map(triple)
}

/// The share of `reference`'s cost reduction from `uncontrolled` that `values` achieve over the
/// same roads, `(Σ u − Σ x)/(Σ u − Σ ref)`, with its paired bootstrap 95 % interval (`seed`):
/// `(score, low, high)`; `None` when the lengths differ or the reference does not lower the
/// cost on the roads or on a resample.
#[pyfunction]
pub fn paired_score(
    values: Vec<f64>,
    uncontrolled: Vec<f64>,
    reference: Vec<f64>,
    seed: u64,
) -> Option<(f64, f64, f64)> {
    stats::paired_score(&values, &uncontrolled, &reference, seed).map(triple)
}

/// A Python callable `act(obs[1, d]) -> float32 action[act_dim]` as a controller; the first exception it raises
/// is kept (the episode goes on with zero actions) and raised when the run ends.
struct PyController {
    act: Py<PyAny>,
    error: Option<PyErr>,
}

impl Controller for PyController {
    fn name(&self) -> String {
        "python".into()
    }

    fn reset(&mut self) {}

    fn act(&mut self, obs: &[f32], _plant: &PlantView, action: &mut [f32]) {
        if self.error.is_some() {
            action.fill(0.0);
            return;
        }
        let result = Python::attach(|py| -> PyResult<()> {
            let x = PyArray2::from_vec2(py, &[obs.to_vec()])?;
            let out = self.act.call1(py, (x,))?;
            let arr: PyReadonlyArray1<f32> = out.extract(py)?;
            let a = arr.as_slice()?;
            if a.len() != action.len() {
                return Err(PyValueError::new_err(format!(
                    "act returned {} values; the env takes {}",
                    a.len(),
                    action.len()
                )));
            }
            for (dst, &v) in action.iter_mut().zip(a) {
                *dst = v.clamp(-1.0, 1.0);
            }
            Ok(())
        });
        if let Err(e) = result {
            action.fill(0.0);
            self.error = Some(e);
        }
    }
}

/// One episode summary per held-out road, as `{"r", "l", "metrics", "terminated_by"}` dicts'
/// parts: `(return, length, metrics, reason)`.
type EpisodeRow = (f64, usize, BTreeMap<String, f64>, Option<String>);

/// One road's metrics keyed by their names (a Python dict in name order).
fn by_name(metrics: BTreeMap<Metric, f64>) -> BTreeMap<String, f64> {
    metrics
        .into_iter()
        .map(|(m, v)| (m.name().to_string(), v))
        .collect()
}

/// Runs `act` (or the controller named `controller`, e.g. `lqg`; with neither, the uncontrolled
/// suspension) over `episodes` held-out roads from `first_seed` on env `env_id` with
/// `overrides`, through the runner `hisrl compare` uses.
#[pyfunction]
#[pyo3(signature = (env_id, act, episodes, first_seed, overrides = Vec::new(), controller = None))]
pub fn evaluate(
    env_id: &str,
    act: Option<Py<PyAny>>,
    episodes: usize,
    first_seed: u64,
    overrides: Vec<String>,
    controller: Option<String>,
) -> PyResult<Vec<EpisodeRow>> {
    let roads = HeldOutRoads::named(episodes, first_seed, ["episodes", "first_seed"])
        .map_err(errors::config)?;
    let cfg = env_config(env_id, &overrides).map_err(errors::config)?;
    let mut env = SuspensionEnv::new(cfg).map_err(errors::config)?;
    let specs = roads.specs(env.config());
    let mut named: Box<dyn Controller> = match controller {
        Some(name) => {
            let name: ControllerName = name.parse().map_err(errors::config)?;
            factory::build(&name, &env, None).map_err(study_error)?
        }
        None => Box::new(Uncontrolled::new(&env)),
    };
    let mut python = act.map(|act| PyController { act, error: None });
    let ctl: &mut dyn Controller = match python.as_mut() {
        Some(p) => p,
        None => named.as_mut(),
    };
    let runs =
        run_roads(&mut env, ctl, &specs, false).map_err(|e| study_error(StudyError::from(e)))?;
    if let Some(e) = python.and_then(|p| p.error) {
        return Err(e);
    }
    Ok(runs
        .returns
        .iter()
        .zip(runs.metrics)
        .zip(&runs.reasons)
        .map(|((&(r, l), m), why)| (r, l, by_name(m), why.map(String::from)))
        .collect())
}

/// `hisrl compare` as JSON (the object of `compare.json`): `baselines` comma separated,
/// `policies` files or checkpoint directories, on `episodes` roads from `first_seed`; the fixed
/// scenarios too when `scenarios`.
#[pyfunction]
#[pyo3(signature = (env_id, overrides, baselines, policies, episodes, first_seed, scenarios))]
#[allow(clippy::too_many_arguments)]
pub fn compare(
    env_id: Option<String>,
    overrides: Vec<String>,
    baselines: &str,
    policies: Vec<PathBuf>,
    episodes: usize,
    first_seed: u64,
    scenarios: bool,
) -> PyResult<String> {
    let mut controllers = ControllerName::parse_list(baselines).map_err(errors::config)?;
    controllers.extend(policies.into_iter().map(ControllerName::Policy));
    let spec = CompareSpec {
        env: env_id,
        set: overrides,
        allow_env_mismatch: false,
        controllers,
        roads: HeldOutRoads::named(episodes, first_seed, ["episodes", "first_seed"])
            .map_err(errors::config)?,
        scenarios,
        record: false,
        pareto: false,
        ideal: false,
    };
    let report = run_compare(&spec).map_err(study_error)?;
    serde_json::to_string(&report).map_err(|e| PyValueError::new_err(e.to_string()))
}
