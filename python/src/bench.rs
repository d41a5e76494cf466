//! Reference throughputs measured in Rust, for `python -m hisrl.bench` to set the Python
//! figures against: the same environments stepped without Python in the loop.
use std::time::Instant;

use hisrl_envs::env::{make, Env, VecEnv};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors;

/// Steps per second of the Rust `VecEnv` of `num_envs` × `env_id` on `threads` threads,
/// zero actions, for about `seconds` [s] (GIL released).
#[pyfunction]
pub fn rust_vector_steps_per_second(
    py: Python<'_>,
    env_id: &str,
    num_envs: usize,
    threads: usize,
    seconds: f64,
) -> PyResult<f64> {
    if num_envs == 0 || threads == 0 || !(seconds > 0.0 && seconds.is_finite()) {
        return Err(PyValueError::new_err(
            "num_envs and threads must be >= 1 and seconds a positive number",
        ));
    }
    let envs = (0..num_envs)
        .map(|_| make(env_id, &[]))
        .collect::<Result<Vec<_>, _>>()
        .map_err(errors::config)?;
    let mut v = VecEnv::new(envs, threads).map_err(errors::config)?;
    py.detach(move || {
        v.reset(0);
        let actions = vec![0.0f32; v.len() * v.act_dim()];
        let start = Instant::now();
        let mut steps = 0usize;
        while start.elapsed().as_secs_f64() < seconds {
            v.step(&actions).map_err(|(_, e)| errors::env(e))?;
            steps += v.len();
        }
        Ok(steps as f64 / start.elapsed().as_secs_f64())
    })
}

/// Steps per second of one Rust `env_id` env, zero actions, for about `seconds` [s].
#[pyfunction]
pub fn rust_single_steps_per_second(py: Python<'_>, env_id: &str, seconds: f64) -> PyResult<f64> {
    if !(seconds > 0.0 && seconds.is_finite()) {
        return Err(PyValueError::new_err("seconds must be a positive number"));
    }
    let mut env = make(env_id, &[]).map_err(errors::config)?;
    py.detach(move || {
        let mut obs = vec![0.0f32; env.observation_space().dim()];
        let action = vec![0.0f32; env.action_space().dim()];
        env.reset_into(Some(0), &mut obs);
        let start = Instant::now();
        let mut steps = 0usize;
        while start.elapsed().as_secs_f64() < seconds {
            let t = env.step_into(&action, &mut obs).map_err(errors::env)?;
            if t.terminated || t.truncated {
                env.reset_into(None, &mut obs);
            }
            steps += 1;
        }
        Ok(steps as f64 / start.elapsed().as_secs_f64())
    })
}
