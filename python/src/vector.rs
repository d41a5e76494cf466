//! `NativeVecEnv`: the Rust `VecEnv` (persistent worker threads, next-step autoreset, env i
//! seeded `seed + i`, all-or-nothing steps) for the Python `hisrl.SuspensionVectorEnv`; the GIL
//! is released while the environments step.
use hisrl_envs::env::{make, SuspensionEnv, VecEnv};
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{errors, info};

/// `num_envs` environments of one id stepped in batch on `threads` threads.
#[pyclass(module = "hisrl._native")]
pub struct NativeVecEnv {
    inner: VecEnv<SuspensionEnv>,
    control_dt: f64,
}

type Batch<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyDict>,
);

impl NativeVecEnv {
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (n, d) = (self.inner.len(), self.inner.obs_dim());
        PyArray1::from_slice(py, &self.inner.obs).reshape([n, d])
    }
}

#[pymethods]
impl NativeVecEnv {
    /// Builds `num_envs` copies of `env_id` with `overrides`, stepped on `threads` threads
    /// (default: all cores, at most one per environment).
    #[new]
    #[pyo3(signature = (env_id, num_envs, overrides = Vec::new(), threads = None))]
    fn new(
        env_id: &str,
        num_envs: usize,
        overrides: Vec<String>,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1, got 0"));
        }
        let envs = (0..num_envs)
            .map(|_| make(env_id, &overrides))
            .collect::<Result<Vec<_>, _>>()
            .map_err(errors::config)?;
        let control_dt = envs[0].config().episode.control_dt;
        let threads = match threads {
            Some(0) => return Err(PyValueError::new_err("threads must be at least 1, got 0")),
            Some(t) => t,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        let inner = VecEnv::new(envs, threads).map_err(errors::config)?;
        Ok(Self { inner, control_dt })
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.inner.len()
    }

    /// Threads that step them.
    #[getter]
    fn threads(&self) -> usize {
        self.inner.threads()
    }

    /// Observation size of one environment.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.inner.obs_dim()
    }

    /// Action size of one environment.
    #[getter]
    fn act_dim(&self) -> usize {
        self.inner.act_dim()
    }

    /// Lower observation bounds of one environment (finite).
    #[getter]
    fn obs_low<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, &self.inner.observation_space().low)
    }

    /// Upper observation bounds of one environment (finite).
    #[getter]
    fn obs_high<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, &self.inner.observation_space().high)
    }

    /// Control interval [s].
    #[getter]
    fn control_dt(&self) -> f64 {
        self.control_dt
    }

    /// Resets the environments of `mask` (all without one): env i with `seed + i`, or each
    /// continuing its stream without a seed. Returns all observations `[n × d]` and the
    /// batched infos of the environments reset.
    #[pyo3(signature = (seed = None, mask = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
        mask: Option<PyReadonlyArray1<'py, bool>>,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyDict>)> {
        let mask: Option<Vec<bool>> = match &mask {
            Some(m) => Some(
                m.as_slice()
                    .map_err(|e| PyValueError::new_err(format!("reset_mask: {e}")))?
                    .to_vec(),
            ),
            None => None,
        };
        let inner = &mut self.inner;
        py.detach(|| inner.reset_masked(seed, mask.as_deref()))
            .map_err(errors::env)?;
        let present = mask.unwrap_or_else(|| vec![true; self.inner.len()]);
        Ok((
            self.observations(py)?,
            info::batched(py, &self.inner.infos, &present)?,
        ))
    }

    /// Steps every environment with its row of `actions` `[n × a]` (an environment whose
    /// episode ended on the previous step resets instead, reward 0): `(obs, rewards,
    /// terminated, truncated, infos)`. A NaN/inf action raises `ValueError` naming the first
    /// such env, and no env steps (the whole batch is checked first).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<Batch<'py>> {
        let (n, a) = (self.inner.len(), self.inner.act_dim());
        if actions.shape() != [n, a] {
            return Err(PyValueError::new_err(format!(
                "actions have shape {:?}, expected [{n}, {a}]",
                actions.shape()
            )));
        }
        let actions: Vec<f32> = actions
            .as_slice()
            .map_err(|e| PyValueError::new_err(format!("actions: {e}")))?
            .to_vec();
        let inner = &mut self.inner;
        py.detach(|| inner.step(&actions))
            .map_err(|(i, e)| PyValueError::new_err(format!("env {i}: {e}")))?;
        let v = &self.inner;
        Ok((
            self.observations(py)?,
            PyArray1::from_slice(py, &v.rewards),
            PyArray1::from_slice(py, &v.terminated),
            PyArray1::from_slice(py, &v.truncated),
            info::batched(py, &v.infos, &vec![true; n])?,
        ))
    }
}
