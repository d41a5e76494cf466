//! One minibatch of the clipped objective, gathered from the rollout: its samples (advantages
//! normalised over the minibatch), and for CAPS's smoothness terms the next observations of the
//! same episodes (`L_T`) and the observations perturbed by seeded noise (`L_S`).
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::rollout::Rollout;

/// One minibatch, gathered from the rollout.
#[derive(Clone, Debug, Default)]
pub struct Minibatch {
    /// Samples.
    pub size: usize,
    /// Normalised observations `[size × obs_dim]`.
    pub obs: Vec<f32>,
    /// Actions `[size × act_dim]`.
    pub actions: Vec<f32>,
    /// Log-probabilities under the acting policy.
    pub old_log_probs: Vec<f32>,
    /// Advantages (normalised or not, as the config says).
    pub advantages: Vec<f32>,
    /// Value targets.
    pub returns: Vec<f32>,
    /// Values under the acting critic.
    pub old_values: Vec<f32>,
    /// Rows of the samples whose next observation in the same episode is in `next_obs`, for
    /// `L_T` (empty: no temporal term).
    pub paired: Vec<usize>,
    /// Those next observations (normalised), `[paired.len() × obs_dim]`.
    pub next_obs: Vec<f32>,
    /// The observations perturbed for `L_S`, `s + ε`, `[size × obs_dim]` (empty: no spatial
    /// term).
    pub perturbed_obs: Vec<f32>,
}

impl Minibatch {
    /// The samples `indices` of `r`, advantages normalised over the minibatch when
    /// `normalize_advantages` (and it holds more than one sample).
    pub fn gather(r: &Rollout, indices: &[usize], normalize_advantages: bool) -> Self {
        let (d, a) = (r.obs_dim, r.act_dim);
        let mut mb = Self {
            size: indices.len(),
            ..Self::default()
        };
        for &k in indices {
            mb.obs.extend_from_slice(&r.obs[k * d..(k + 1) * d]);
            mb.actions.extend_from_slice(&r.actions[k * a..(k + 1) * a]);
            mb.old_log_probs.push(r.log_probs[k]);
            mb.advantages.push(r.advantages[k]);
            mb.returns.push(r.returns[k]);
            mb.old_values.push(r.values[k]);
        }
        let n = indices.len();
        if normalize_advantages && n > 1 {
            let m = mb.advantages.iter().sum::<f32>() / n as f32;
            let var = mb.advantages.iter().map(|x| (x - m).powi(2)).sum::<f32>() / (n - 1) as f32;
            let s = var.sqrt() + 1e-8;
            mb.advantages.iter_mut().for_each(|x| *x = (*x - m) / s);
        }
        mb
    }

    /// Adds, for `L_T`, the next observation of each of the samples `indices` (the ones it was
    /// gathered from, in order) that has one in the same episode in `r`.
    pub fn gather_next(&mut self, r: &Rollout, indices: &[usize]) {
        let d = r.obs_dim;
        for (row, &k) in indices.iter().enumerate() {
            if let Some(next) = r.next_in_episode(k) {
                self.paired.push(row);
                self.next_obs
                    .extend_from_slice(&r.obs[next * d..(next + 1) * d]);
            }
        }
    }

    /// Adds, for `L_S`, the observations perturbed by `ε ~ N(0, std²)` drawn from the ChaCha8
    /// stream seeded `seed` (`stream_seeds::spatial_noise`: one stream per minibatch).
    pub fn perturb(&mut self, std: f32, seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        self.perturbed_obs = self
            .obs
            .iter()
            .map(|&o| o + std * Distribution::<f32>::sample(&StandardNormal, &mut rng))
            .collect();
    }
}
