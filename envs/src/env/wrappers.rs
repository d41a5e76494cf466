//! Wrappers `TimeLimit` and `ClipAction`, and `RunningMeanVar`: the running mean and variance
//! (serialisable with checkpoints) that observation normalisation is built on.
//!
//! Episode statistics need no wrapper (every env reports its finished episode in
//! `Info::episode`), and observations are normalised over the vector of environments by the
//! trainer (one set of statistics for all of them, updated on real steps only, kept symmetric
//! for a mirror-symmetric actor) and by the frozen policy's own normaliser.
use serde::{Deserialize, Serialize};

use super::spaces::BoxSpace;
use super::{Env, EnvError, Info, Transition};

/// Truncates episodes after `max_steps` steps.
#[derive(Clone, Debug)]
pub struct TimeLimit<E> {
    /// The wrapped environment.
    pub env: E,
    max_steps: usize,
    steps: usize,
}

impl<E: Env> TimeLimit<E> {
    /// Wraps `env` with a limit of `max_steps` (≥ 1).
    pub fn new(env: E, max_steps: usize) -> Self {
        Self {
            env,
            max_steps: max_steps.max(1),
            steps: 0,
        }
    }
}

impl<E: Env> Env for TimeLimit<E> {
    fn observation_space(&self) -> &BoxSpace {
        self.env.observation_space()
    }
    fn action_space(&self) -> &BoxSpace {
        self.env.action_space()
    }
    fn reset_into(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Info {
        self.steps = 0;
        self.env.reset_into(seed, obs)
    }
    fn check_action(&self, action: &[f32]) -> Result<(), EnvError> {
        self.env.check_action(action)
    }
    fn step_into(&mut self, action: &[f32], obs: &mut [f32]) -> Result<Transition, EnvError> {
        let mut t = self.env.step_into(action, obs)?;
        self.steps += 1;
        if self.steps >= self.max_steps && !t.terminated {
            t.truncated = true;
        }
        Ok(t)
    }
}

/// Clips actions into the action space before stepping (NaN is still an error).
#[derive(Clone, Debug)]
pub struct ClipAction<E> {
    /// The wrapped environment.
    pub env: E,
    buf: Vec<f32>,
}

impl<E: Env> ClipAction<E> {
    /// Wraps `env`.
    pub fn new(env: E) -> Self {
        let n = env.action_space().dim();
        Self {
            env,
            buf: vec![0.0; n],
        }
    }
}

impl<E: Env> Env for ClipAction<E> {
    fn observation_space(&self) -> &BoxSpace {
        self.env.observation_space()
    }
    fn action_space(&self) -> &BoxSpace {
        self.env.action_space()
    }
    fn reset_into(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Info {
        self.env.reset_into(seed, obs)
    }
    fn check_action(&self, action: &[f32]) -> Result<(), EnvError> {
        if action.len() != self.buf.len() {
            return self.env.check_action(action);
        }
        let mut clipped = self.buf.clone();
        clip_into(self.env.action_space(), action, &mut clipped);
        self.env.check_action(&clipped)
    }
    fn step_into(&mut self, action: &[f32], obs: &mut [f32]) -> Result<Transition, EnvError> {
        if action.len() != self.buf.len() {
            return self.env.step_into(action, obs);
        }
        clip_into(self.env.action_space(), action, &mut self.buf);
        self.env.step_into(&self.buf, obs)
    }
}

/// `out_i = clamp(a_i, low_i, high_i)`, NaN kept (for the wrapped env to refuse).
fn clip_into(space: &BoxSpace, action: &[f32], out: &mut [f32]) {
    for (i, a) in action.iter().enumerate() {
        out[i] = if a.is_nan() {
            *a
        } else {
            a.clamp(space.low[i], space.high[i])
        };
    }
}

/// Running mean and variance (parallel Welford), serialisable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunningMeanVar {
    /// Mean per entry.
    pub mean: Vec<f64>,
    /// Variance per entry.
    pub var: Vec<f64>,
    /// Samples seen (starts at a small epsilon weight, as Gymnasium does).
    pub count: f64,
}

impl RunningMeanVar {
    /// Zero mean, unit variance, weight 1e-4.
    pub fn new(n: usize) -> Self {
        Self {
            mean: vec![0.0; n],
            var: vec![1.0; n],
            count: 1e-4,
        }
    }

    /// Adds one sample.
    pub fn update(&mut self, x: &[f32]) {
        let total = self.count + 1.0;
        for (i, &v) in x.iter().enumerate() {
            let delta = f64::from(v) - self.mean[i];
            self.mean[i] += delta / total;
            let m2 = self.var[i] * self.count + delta * delta * self.count / total;
            self.var[i] = m2 / total;
        }
        self.count = total;
    }

    /// Writes `(x − mean)/√(var + 1e-8)`, clipped to ±10, into `x`.
    pub fn normalize(&self, x: &mut [f32]) {
        for (i, v) in x.iter_mut().enumerate() {
            let z = (f64::from(*v) - self.mean[i]) / (self.var[i] + 1e-8).sqrt();
            *v = z.clamp(-10.0, 10.0) as f32;
        }
    }
}
