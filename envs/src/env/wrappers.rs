//! Wrappers: `TimeLimit`, `ClipAction`, `NormalizeObservation` (running mean/variance,
//! freezable for evaluation and serialisable with checkpoints), `RecordEpisodeStatistics`.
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
    fn step_into(&mut self, action: &[f32], obs: &mut [f32]) -> Result<Transition, EnvError> {
        if action.len() != self.buf.len() {
            return self.env.step_into(action, obs);
        }
        let space = self.env.action_space();
        for (i, a) in action.iter().enumerate() {
            self.buf[i] = if a.is_nan() {
                *a
            } else {
                a.clamp(space.low[i], space.high[i])
            };
        }
        self.env.step_into(&self.buf, obs)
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

/// Normalises observations by running statistics; `frozen` stops updating (evaluation).
#[derive(Clone, Debug)]
pub struct NormalizeObservation<E> {
    /// The wrapped environment.
    pub env: E,
    /// The statistics (save them with checkpoints).
    pub stats: RunningMeanVar,
    /// When true, statistics are used but not updated.
    pub frozen: bool,
    space: BoxSpace,
}

impl<E: Env> NormalizeObservation<E> {
    /// Wraps `env` with fresh statistics.
    pub fn new(env: E) -> Self {
        let n = env.observation_space().dim();
        Self {
            env,
            stats: RunningMeanVar::new(n),
            frozen: false,
            space: BoxSpace::uniform(n, -10.0, 10.0),
        }
    }

    fn process(&mut self, obs: &mut [f32]) {
        if !self.frozen {
            self.stats.update(obs);
        }
        self.stats.normalize(obs);
    }
}

impl<E: Env> Env for NormalizeObservation<E> {
    fn observation_space(&self) -> &BoxSpace {
        &self.space
    }
    fn action_space(&self) -> &BoxSpace {
        self.env.action_space()
    }
    fn reset_into(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Info {
        let info = self.env.reset_into(seed, obs);
        self.process(obs);
        info
    }
    fn step_into(&mut self, action: &[f32], obs: &mut [f32]) -> Result<Transition, EnvError> {
        let t = self.env.step_into(action, obs)?;
        self.process(obs);
        Ok(t)
    }
}

/// Records return and length of every finished episode.
#[derive(Clone, Debug)]
pub struct RecordEpisodeStatistics<E> {
    /// The wrapped environment.
    pub env: E,
    episode_return: f64,
    episode_length: usize,
    /// `(return, length)` of the finished episodes, oldest first.
    pub history: Vec<(f64, usize)>,
}

impl<E: Env> RecordEpisodeStatistics<E> {
    /// Wraps `env`.
    pub fn new(env: E) -> Self {
        Self {
            env,
            episode_return: 0.0,
            episode_length: 0,
            history: Vec::new(),
        }
    }
}

impl<E: Env> Env for RecordEpisodeStatistics<E> {
    fn observation_space(&self) -> &BoxSpace {
        self.env.observation_space()
    }
    fn action_space(&self) -> &BoxSpace {
        self.env.action_space()
    }
    fn reset_into(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Info {
        self.episode_return = 0.0;
        self.episode_length = 0;
        self.env.reset_into(seed, obs)
    }
    fn step_into(&mut self, action: &[f32], obs: &mut [f32]) -> Result<Transition, EnvError> {
        let t = self.env.step_into(action, obs)?;
        self.episode_return += t.reward;
        self.episode_length += 1;
        if t.terminated || t.truncated {
            self.history
                .push((self.episode_return, self.episode_length));
        }
        Ok(t)
    }
}
