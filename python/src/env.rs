//! `NativeEnv`: one environment, half car or full car (`hisrl_envs::env::SuspensionEnv`), for the Python
//! `hisrl.SuspensionEnv`, which owns the Gymnasium contract (spaces, seeding, checks).
use hisrl_envs::env::{make, Env, SuspensionEnv};
use hisrl_envs::seed_sets::held_out_specs;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{errors, info};

/// One environment of a registered id with `key=value` overrides.
#[pyclass(module = "hisrl._native")]
pub struct NativeEnv {
    env: SuspensionEnv,
    obs: Vec<f32>,
}

#[pymethods]
impl NativeEnv {
    /// Builds `env_id` with `overrides` (`key=value`, TOML values); `ValueError` names an
    /// unknown id or key and an out-of-range value.
    #[new]
    #[pyo3(signature = (env_id, overrides = Vec::new()))]
    fn new(env_id: &str, overrides: Vec<String>) -> PyResult<Self> {
        let env = make(env_id, &overrides).map_err(errors::config)?;
        let obs = vec![0.0; env.observation_space().dim()];
        Ok(Self { env, obs })
    }

    /// Observation size.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.env.observation_space().dim()
    }

    /// Action size.
    #[getter]
    fn act_dim(&self) -> usize {
        self.env.action_space().dim()
    }

    /// Lower observation bounds (finite).
    #[getter]
    fn obs_low<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, &self.env.observation_space().low)
    }

    /// Upper observation bounds (finite).
    #[getter]
    fn obs_high<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, &self.env.observation_space().high)
    }

    /// One name per observation entry, with its scaling and unit.
    #[getter]
    fn observation_names(&self) -> Vec<String> {
        self.env.observation_names().to_vec()
    }

    /// The resolved environment configuration as JSON.
    #[getter]
    fn config_json(&self) -> String {
        serde_json::to_string(self.env.config()).unwrap_or_default()
    }

    /// Control interval [s].
    #[getter]
    fn control_dt(&self) -> f64 {
        self.env.config().episode.control_dt
    }

    /// Starts an episode (`seed` reseeds every random stream; `None` continues them) and
    /// returns the first observation and the info dict.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, Bound<'py, PyDict>)> {
        let i = self.env.reset_into(seed, &mut self.obs);
        Ok((PyArray1::from_slice(py, &self.obs), info::single(py, &i)?))
    }

    /// Starts held-out episode `index` of the `episodes` starting at road seed `first_seed`
    /// (the roads `hisrl compare --episodes N --seed S` runs: classes cycled, speeds spread
    /// over the range); the random streams are not touched.
    fn reset_held_out<'py>(
        &mut self,
        py: Python<'py>,
        first_seed: u64,
        episodes: usize,
        index: usize,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, Bound<'py, PyDict>)> {
        if index >= episodes {
            return Err(PyValueError::new_err(format!(
                "held-out index {index} is not below episodes {episodes}"
            )));
        }
        if first_seed.checked_add(episodes as u64).is_none() {
            return Err(PyValueError::new_err(format!(
                "held-out seeds {first_seed} + {episodes} overflow u64"
            )));
        }
        let spec = held_out_specs(self.env.config(), episodes, first_seed)[index];
        let i = self
            .env
            .reset_to(spec, &mut self.obs)
            .map_err(errors::config)?;
        Ok((PyArray1::from_slice(py, &self.obs), info::single(py, &i)?))
    }

    /// One control step: `(obs, reward, terminated, truncated, info)`. A NaN/inf entry, a
    /// wrong length or a step after the episode's end raise `ValueError` and leave the state
    /// as it was.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: PyReadonlyArray1<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f32>>,
        f64,
        bool,
        bool,
        Bound<'py, PyDict>,
    )> {
        let action = action
            .as_slice()
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("action: {e}")))?;
        let t = self
            .env
            .step_into(action, &mut self.obs)
            .map_err(errors::env)?;
        Ok((
            PyArray1::from_slice(py, &self.obs),
            t.reward,
            t.terminated,
            t.truncated,
            info::single(py, &t.info)?,
        ))
    }
}
