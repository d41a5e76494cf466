//! Transitions for the plant emulator: contiguous pieces of episodes (observation sequence and
//! the actions applied between), collected from a `VecEnv` with an exploratory controller.
use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::env::{RunningMeanVar, SuspensionEnv, VecEnv};
use hisrl_envs::policy::QnnPolicy;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::TrainError;

/// A contiguous piece of one episode: `len + 1` raw observations and `len` applied actions.
#[derive(Clone, Debug, Default)]
pub struct Segment {
    /// Observations `[(len + 1) × obs_dim]`, raw.
    pub obs: Vec<f32>,
    /// Applied (clipped) actions `[len × act_dim]`.
    pub actions: Vec<f32>,
}

impl Segment {
    /// Transitions in it.
    pub fn len(&self, act_dim: usize) -> usize {
        self.actions.len() / act_dim
    }
}

/// Collected transitions.
#[derive(Clone, Debug)]
pub struct Dataset {
    /// Observation size.
    pub obs_dim: usize,
    /// Action size.
    pub act_dim: usize,
    /// Episode pieces.
    pub segments: Vec<Segment>,
}

impl Dataset {
    /// No data yet.
    pub fn new(obs_dim: usize, act_dim: usize) -> Self {
        Self {
            obs_dim,
            act_dim,
            segments: Vec::new(),
        }
    }

    /// Transitions held.
    pub fn transitions(&self) -> usize {
        self.segments.iter().map(|s| s.len(self.act_dim)).sum()
    }

    /// `(segment, t)` of every transition whose next `horizon` transitions stay in its
    /// segment.
    pub fn starts(&self, horizon: usize) -> Vec<(usize, usize)> {
        let mut v = Vec::new();
        for (i, s) in self.segments.iter().enumerate() {
            let n = s.len(self.act_dim);
            if n >= horizon {
                v.extend((0..=n - horizon).map(|t| (i, t)));
            }
        }
        v
    }

    /// The recorded windows of `steps` transitions at `starts` (as from [`Self::starts`]),
    /// raw and batch-major: `obs[h]` holds every start's observation `t + h` (h = 0..=steps),
    /// `actions[h]` its action `t + h` (h = 0..steps).
    pub fn windows(
        &self,
        starts: &[(usize, usize)],
        steps: usize,
    ) -> (Vec<Vec<f32>>, Vec<Vec<f32>>) {
        let (d, a) = (self.obs_dim, self.act_dim);
        let mut obs = vec![Vec::with_capacity(starts.len() * d); steps + 1];
        let mut actions = vec![Vec::with_capacity(starts.len() * a); steps];
        for &(si, t) in starts {
            let s = &self.segments[si];
            for (h, o) in obs.iter_mut().enumerate() {
                o.extend_from_slice(&s.obs[(t + h) * d..(t + h + 1) * d]);
            }
            for (h, u) in actions.iter_mut().enumerate() {
                u.extend_from_slice(&s.actions[(t + h) * a..(t + h + 1) * a]);
            }
        }
        (obs, actions)
    }

    /// Observation statistics over every stored observation.
    pub fn obs_stats(&self) -> RunningMeanVar {
        let mut rms = RunningMeanVar::new(self.obs_dim);
        for s in &self.segments {
            for o in s.obs.chunks(self.obs_dim) {
                rms.update(o);
            }
        }
        rms
    }

    /// Splits off the last `fraction` of the segments (held out: no transition shared).
    pub fn split_holdout(&mut self, fraction: f64) -> Dataset {
        let k = ((self.segments.len() as f64) * fraction).round() as usize;
        let keep = self.segments.len() - k.min(self.segments.len().saturating_sub(1));
        Dataset {
            obs_dim: self.obs_dim,
            act_dim: self.act_dim,
            segments: self.segments.split_off(keep),
        }
    }

    /// Appends another dataset's segments.
    pub fn extend(&mut self, other: Dataset) {
        self.segments.extend(other.segments);
    }
}

/// Steps `envs` for `steps` environment steps (summed) with `controller` (on observations
/// normalised by `norm`) plus Gaussian noise of std `noise` held for `hold` steps, clipped to
/// `[-1, 1]`; one segment per environment and episode piece.
pub fn collect(
    envs: &mut VecEnv<SuspensionEnv>,
    controller: &mut QnnPolicy,
    norm: &RunningMeanVar,
    noise: f32,
    hold: usize,
    steps: u64,
    rng: &mut ChaCha8Rng,
) -> Result<Dataset, TrainError> {
    let (n, d, a) = (envs.len(), envs.obs_dim(), envs.act_dim());
    let mut data = Dataset::new(d, a);
    let mut open: Vec<Segment> = (0..n)
        .map(|i| Segment {
            obs: envs.obs[i * d..(i + 1) * d].to_vec(),
            actions: Vec::new(),
        })
        .collect();
    let plant = PlantView {
        state: &[],
        road: hisrl_envs::corners::PerCorner::default(),
    };
    let mut eps = vec![0.0f32; n * a];
    let mut actions = vec![0.0f32; n * a];
    let mut mu = vec![0.0f32; a];
    let mut x = vec![0.0f32; d];
    let mut prev_done = vec![false; n];
    let per_env = steps.div_ceil(n as u64) as usize;
    for t in 0..per_env {
        if t % hold == 0 {
            for e in eps.iter_mut() {
                let z: f32 = StandardNormal.sample(rng);
                *e = noise * z;
            }
        }
        for i in 0..n {
            x.copy_from_slice(&envs.obs[i * d..(i + 1) * d]);
            norm.normalize(&mut x);
            controller.act(&x, &plant, &mut mu);
            for j in 0..a {
                actions[i * a + j] = (mu[j] + eps[i * a + j]).clamp(-1.0, 1.0);
            }
        }
        envs.step(&actions)
            .map_err(|(index, source)| TrainError::Env { index, source })?;
        for i in 0..n {
            let o = &envs.obs[i * d..(i + 1) * d];
            if prev_done[i] {
                // the reset step: a new episode starts at this observation
                let done = std::mem::take(&mut open[i]);
                if !done.actions.is_empty() {
                    data.segments.push(done);
                }
                open[i].obs = o.to_vec();
            } else {
                open[i]
                    .actions
                    .extend_from_slice(&actions[i * a..(i + 1) * a]);
                open[i].obs.extend_from_slice(o);
            }
            prev_done[i] = envs.terminated[i] || envs.truncated[i];
        }
    }
    data.segments
        .extend(open.into_iter().filter(|s| !s.actions.is_empty()));
    Ok(data)
}
