//! `NativePolicy`: a frozen QNN policy file (`policy.json`) run in batch, deterministic (the
//! mean action), with the observation normaliser stored in the file.
use std::path::PathBuf;

use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::policy::{OnnxPolicy, QnnPolicy};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors;

/// A loaded policy.
#[pyclass(module = "hisrl._native")]
pub struct NativePolicy {
    policy: QnnPolicy,
}

#[pymethods]
impl NativePolicy {
    /// Loads a policy file, or the `policy.json` of a checkpoint step directory or of a run
    /// directory's latest step; a shipped `checkpoints/…` path works from any directory.
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        // a checkpoint directory's latest step, or a shipped `checkpoints/…` path from anywhere
        let file = hisrl_study::factory::policy_path(&path)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let policy = QnnPolicy::load(&file).map_err(errors::policy)?;
        Ok(Self { policy })
    }

    /// Observation size it expects.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.policy.file().obs_dim
    }

    /// Actions it writes.
    #[getter]
    fn act_dim(&self) -> usize {
        self.policy.file().act_dim
    }

    /// The environment id it was trained on.
    #[getter]
    fn env_id(&self) -> String {
        self.policy.file().env_id.clone()
    }

    /// The `key=value` overrides of the env it was trained on (empty for old files).
    #[getter]
    fn env_overrides(&self) -> Vec<String> {
        self.policy
            .file()
            .env
            .as_ref()
            .map(|p| p.overrides.clone())
            .unwrap_or_default()
    }

    /// Writes the policy as an ONNX model to `path` (the graph `hisrl export` writes).
    fn to_onnx(&self, path: PathBuf) -> PyResult<()> {
        OnnxPolicy::new(&self.policy)
            .save(&path)
            .map_err(errors::policy)
    }

    /// Actions `[N × a]` in `[-1, 1]` for observations `[N × d]`.
    fn act<'py>(
        &mut self,
        py: Python<'py>,
        obs: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (d, a) = (self.obs_dim(), self.act_dim());
        let shape = obs.shape();
        if shape.len() != 2 || shape[1] != d {
            return Err(PyValueError::new_err(format!(
                "observations have shape {shape:?}, the policy expects [N, {d}]"
            )));
        }
        let rows = shape[0];
        let obs = obs
            .as_slice()
            .map_err(|e| PyValueError::new_err(format!("observations: {e}")))?;
        if let Some(i) = obs.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "observation row {} entry {} is not finite: {}",
                i / d,
                i % d,
                obs[i]
            )));
        }
        let mut out = vec![0.0f32; rows * a];
        let plant = PlantView {
            state: &[],
            road: hisrl_envs::corners::PerCorner::default(),
        };
        for (o, act) in obs.chunks(d).zip(out.chunks_mut(a)) {
            self.policy.act(o, &plant, act);
        }
        PyArray1::from_vec(py, out).reshape([rows, a])
    }
}
