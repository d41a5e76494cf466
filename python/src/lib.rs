//! `hisrl._native`: the Rust half-car environments, their vector env, the frozen QNN policy
//! and the held-out studies, for the Python package `hisrl` (which adds the Gymnasium, SB3
//! and RLlib layers).
mod bench;
mod env;
mod errors;
mod info;
mod policy;
mod study;
mod vector;

use pyo3::prelude::*;

/// The registered environment ids, e.g. `HisClassic-Active-v0`.
#[pyfunction]
fn env_ids() -> Vec<&'static str> {
    hisrl_envs::env::env_ids()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(env_ids, m)?)?;
    m.add_function(wrap_pyfunction!(bench::rust_vector_steps_per_second, m)?)?;
    m.add_function(wrap_pyfunction!(bench::rust_single_steps_per_second, m)?)?;
    m.add_function(wrap_pyfunction!(study::bootstrap, m)?)?;
    m.add_function(wrap_pyfunction!(study::paired_change, m)?)?;
    m.add_function(wrap_pyfunction!(study::paired_score, m)?)?;
    m.add_function(wrap_pyfunction!(study::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(study::compare, m)?)?;
    m.add_class::<env::NativeEnv>()?;
    m.add_class::<vector::NativeVecEnv>()?;
    m.add_class::<policy::NativePolicy>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    let test = hisrl_envs::seed_sets::TEST_SEEDS;
    let validation = hisrl_envs::seed_sets::VALIDATION_SEEDS;
    m.add("TEST_SEEDS", (test.start, test.end))?;
    m.add("VALIDATION_SEEDS", (validation.start, validation.end))?;
    Ok(())
}
