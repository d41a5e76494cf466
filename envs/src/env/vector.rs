//! `VecEnv`: N environments stepped in batch into preallocated structure-of-arrays buffers,
//! in parallel on a rayon pool, with next-step autoreset (Gymnasium 1.x / EnvPool): the step
//! after an episode ends resets that environment and returns its first observation with
//! reward 0. Environment i is seeded `seed + i`; each owns its streams, so results do not
//! depend on the thread count.
use rayon::prelude::*;

use super::{Env, EnvError, Info};
use crate::error::ConfigError;

/// A batch of environments.
pub struct VecEnv<E> {
    envs: Vec<E>,
    pool: rayon::ThreadPool,
    obs_dim: usize,
    act_dim: usize,
    /// Observations, row-major `[n × obs_dim]`.
    pub obs: Vec<f32>,
    /// Rewards of the last step.
    pub rewards: Vec<f64>,
    /// Terminated flags of the last step.
    pub terminated: Vec<bool>,
    /// Truncated flags of the last step.
    pub truncated: Vec<bool>,
    /// Infos of the last step.
    pub infos: Vec<Info>,
    needs_reset: Vec<bool>,
}

impl<E: Env + Send> VecEnv<E> {
    /// Wraps `envs` (all with the same spaces) on a pool of `threads` threads.
    pub fn new(envs: Vec<E>, threads: usize) -> Result<Self, ConfigError> {
        let first = envs.first().ok_or(ConfigError::NotPositive {
            field: "num_envs".into(),
            value: 0.0,
        })?;
        let (obs_dim, act_dim) = (first.observation_space().dim(), first.action_space().dim());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| ConfigError::Override {
                entry: format!("threads={threads}"),
                reason: e.to_string(),
            })?;
        let n = envs.len();
        Ok(Self {
            envs,
            pool,
            obs_dim,
            act_dim,
            obs: vec![0.0; n * obs_dim],
            rewards: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            infos: vec![Info::default(); n],
            needs_reset: vec![false; n],
        })
    }

    /// Number of environments.
    pub fn len(&self) -> usize {
        self.envs.len()
    }

    /// Whether there are none (never: construction needs one).
    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// Observation size of one environment.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Action size of one environment.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// Threads in the pool.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// The environments.
    pub fn envs(&self) -> &[E] {
        &self.envs
    }

    /// Resets every environment, env i with seed `seed + i`.
    pub fn reset(&mut self, seed: u64) {
        let d = self.obs_dim;
        let Self {
            envs,
            obs,
            infos,
            pool,
            ..
        } = self;
        pool.install(|| {
            envs.par_iter_mut()
                .zip(obs.par_chunks_mut(d))
                .zip(infos.par_iter_mut())
                .enumerate()
                .for_each(|(i, ((env, o), info))| {
                    *info = env.reset_into(Some(seed.wrapping_add(i as u64)), o);
                });
        });
        self.rewards.fill(0.0);
        self.terminated.fill(false);
        self.truncated.fill(false);
        self.needs_reset.fill(false);
    }

    /// Steps every environment with its row of `actions` (`[n × act_dim]`); an environment
    /// whose episode ended on the previous step is reset instead (reward 0).
    pub fn step(&mut self, actions: &[f32]) -> Result<(), (usize, EnvError)> {
        let (d, a) = (self.obs_dim, self.act_dim);
        if actions.len() != self.envs.len() * a {
            return Err((
                0,
                EnvError::ActionLength {
                    got: actions.len(),
                    expected: self.envs.len() * a,
                },
            ));
        }
        let Self {
            envs,
            obs,
            rewards,
            terminated,
            truncated,
            infos,
            needs_reset,
            pool,
            ..
        } = self;
        if pool.current_num_threads() == 1 {
            // a one-thread pool would only add a worker wake-up per step: stay on this thread
            for i in 0..envs.len() {
                let out = Out {
                    reward: &mut rewards[i],
                    terminated: &mut terminated[i],
                    truncated: &mut truncated[i],
                    info: &mut infos[i],
                    needs_reset: &mut needs_reset[i],
                };
                let (act, o) = (&actions[i * a..(i + 1) * a], &mut obs[i * d..(i + 1) * d]);
                step_one(&mut envs[i], act, o, out).map_err(|e| (i, e))?;
            }
            return Ok(());
        }
        pool.install(|| {
            envs.par_iter_mut()
                .zip(obs.par_chunks_mut(d))
                .zip(actions.par_chunks(a))
                .zip(rewards.par_iter_mut())
                .zip(terminated.par_iter_mut())
                .zip(truncated.par_iter_mut())
                .zip(infos.par_iter_mut())
                .zip(needs_reset.par_iter_mut())
                .enumerate()
                .try_for_each(
                    |(
                        i,
                        (((((((env, o), act), reward), terminated), truncated), info), needs_reset),
                    )| {
                        let out = Out {
                            reward,
                            terminated,
                            truncated,
                            info,
                            needs_reset,
                        };
                        step_one(env, act, o, out).map_err(|e| (i, e))
                    },
                )
        })
    }
}

/// Where one environment's step results go.
struct Out<'a> {
    reward: &'a mut f64,
    terminated: &'a mut bool,
    truncated: &'a mut bool,
    info: &'a mut Info,
    needs_reset: &'a mut bool,
}

/// Steps (or, after an episode end, resets) one environment.
fn step_one<E: Env>(
    env: &mut E,
    action: &[f32],
    obs: &mut [f32],
    out: Out,
) -> Result<(), EnvError> {
    if *out.needs_reset {
        *out.info = env.reset_into(None, obs);
        *out.reward = 0.0;
        *out.terminated = false;
        *out.truncated = false;
        *out.needs_reset = false;
        return Ok(());
    }
    let t = env.step_into(action, obs)?;
    *out.reward = t.reward;
    *out.terminated = t.terminated;
    *out.truncated = t.truncated;
    *out.needs_reset = t.terminated || t.truncated;
    *out.info = t.info;
    Ok(())
}
