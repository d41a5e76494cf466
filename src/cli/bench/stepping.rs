//! The stepping figures: one env in nonlinear and linear physics, a full car's simulator
//! alone, and a `VecEnv` of 8 on a number of threads.
use std::time::Instant;

use hisrl::envs::env::{make, CarKind, Env, SuspensionEnv, VecEnv};
use hisrl::envs::physics::full_car::{FullCarModel, FullCarSimulator, FullInputs};
use hisrl::envs::presets;
use hisrl::envs::roads::{Iso8608Config, Iso8608Road};
use hisrl::envs::ConfigError;

use crate::cli::CliError;

/// One env's stepping figure: throughput and the integrator work behind it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Stepping {
    /// Control steps per second [1/s].
    pub(super) steps_per_s: f64,
    /// Accepted integrator sub-steps per control step [–] (0 in linear physics).
    pub(super) substeps: f64,
    /// Rejected (retried) sub-steps per control step [–].
    pub(super) rejected: f64,
}

/// Steps `env` with a fixed action pattern for about `seconds`.
pub(super) fn single(env: &mut SuspensionEnv, seconds: f64) -> Stepping {
    let n = env.action_space().dim();
    let mut obs = vec![0.0; env.observation_space().dim()];
    env.reset_into(Some(0), &mut obs);
    let action: Vec<f32> = (0..n).map(|i| 0.1 * (i as f32 + 1.0)).collect();
    let start = Instant::now();
    let (mut steps, mut substeps, mut rejected) = (0u64, 0u64, 0u64);
    while start.elapsed().as_secs_f64() < seconds {
        for _ in 0..200 {
            match env.step_into(&action, &mut obs) {
                Ok(t) => {
                    let (a, r) = env.plant().last_substeps();
                    substeps += a as u64;
                    rejected += r as u64;
                    if t.terminated || t.truncated {
                        env.reset_into(None, &mut obs);
                    }
                }
                Err(_) => {
                    env.reset_into(None, &mut obs);
                }
            }
        }
        steps += 200;
    }
    let elapsed = start.elapsed().as_secs_f64();
    Stepping {
        steps_per_s: steps as f64 / elapsed,
        substeps: substeps as f64 / steps as f64,
        rejected: rejected as f64 / steps as f64,
    }
}

/// Steps per second of `env`'s id under linear physics, for about `seconds` (`None`: a full
/// car, which has no linear mode).
pub(super) fn linear_figure(env: &SuspensionEnv, seconds: f64) -> Result<Option<f64>, CliError> {
    if env.plant().kind() == CarKind::FullCar {
        return Ok(None);
    }
    let id = &env.config().id;
    let mut linear = make(id, &["physics=\"linear\"".into()])?;
    Ok(Some(single(&mut linear, seconds).steps_per_s))
}

/// Steps the full car `name` on a class-C road (seed 0) at 15 m/s in 5 ms control steps, with
/// strut forces in the same fixed pattern as the env figures, for about `seconds`.
pub(super) fn full_car(name: &str, seconds: f64) -> Result<(Stepping, &'static str), CliError> {
    let model = FullCarModel::new(&presets::full_car(name)?)?;
    let mut sim = FullCarSimulator::new(model, 0.005)?;
    let integrator = sim.integrator();
    let mut road = Iso8608Road::new(Iso8608Config::default())?;
    let inputs = FullInputs {
        force: [100.0, 200.0, 300.0, 400.0],
        ..FullInputs::default()
    };
    let start = Instant::now();
    let (mut steps, mut substeps, mut rejected) = (0u64, 0u64, 0u64);
    while start.elapsed().as_secs_f64() < seconds {
        for _ in 0..200 {
            sim.step(&inputs, &mut road, 15.0)?;
            let (a, r) = sim.last_substeps();
            substeps += a as u64;
            rejected += r as u64;
        }
        steps += 200;
    }
    let elapsed = start.elapsed().as_secs_f64();
    Ok((
        Stepping {
            steps_per_s: steps as f64 / elapsed,
            substeps: substeps as f64 / steps as f64,
            rejected: rejected as f64 / steps as f64,
        },
        integrator,
    ))
}

/// Steps per second of a `VecEnv` of 8 copies of env `id` on `threads` threads, stepped with
/// the single-env figure's action pattern for about `seconds`.
pub(super) fn vector(id: &str, threads: usize, seconds: f64) -> Result<f64, CliError> {
    let envs = (0..8)
        .map(|_| make(id, &[]))
        .collect::<Result<Vec<_>, _>>()?;
    let mut v = VecEnv::new(envs, threads)?;
    v.reset(0);
    // the same action pattern as the single-env figure
    let actions: Vec<f32> = (0..v.len() * v.act_dim())
        .map(|i| 0.1 * ((i % v.act_dim()) as f32 + 1.0))
        .collect();
    let start = Instant::now();
    let mut steps = 0u64;
    while start.elapsed().as_secs_f64() < seconds {
        for _ in 0..50 {
            v.step(&actions).map_err(|(_, e)| {
                CliError::Config(ConfigError::Override {
                    entry: "bench".into(),
                    reason: e.to_string(),
                })
            })?;
        }
        steps += 50 * v.len() as u64;
    }
    Ok(steps as f64 / start.elapsed().as_secs_f64())
}
