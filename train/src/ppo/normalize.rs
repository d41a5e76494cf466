//! Vector-level normalisation, as CleanRL's `NormalizeObservation` / `NormalizeReward`
//! wrappers over its vector env: one set of running observation statistics for all
//! environments (updated on real steps only, not on the vector env's reset steps), and rewards
//! divided by the running standard deviation of each environment's discounted return, clipped
//! to ±10.
use hisrl_envs::env::{RunningMeanVar, SignedPermutation};

/// Bound of a scaled reward.
const REWARD_CLIP: f64 = 10.0;

/// Running observation mean and variance, and the normalisation with them.
#[derive(Clone, Debug)]
pub struct ObservationNormalizer {
    /// The statistics (saved in checkpoints and exported with the policy).
    pub rms: RunningMeanVar,
    /// The observations' mirror image, for a mirror-symmetric actor: the statistics are kept
    /// symmetric under it.
    pub mirror: Option<SignedPermutation>,
}

impl ObservationNormalizer {
    /// Normalises `raw` into `out`, first folding it into the statistics when `update` (a
    /// real step, not an environment's reset step).
    pub fn observe(&mut self, raw: &[f32], update: bool, out: &mut [f32]) {
        if update {
            self.rms.update(raw);
            if let Some(m) = &self.mirror {
                m.symmetrize(&mut self.rms.mean, &mut self.rms.var);
            }
        }
        out.copy_from_slice(raw);
        self.rms.normalize(out);
    }
}

/// Reward scaling by the running spread of the discounted return (per environment).
#[derive(Clone, Debug)]
pub struct RewardScaler {
    /// Variance of the discounted return (saved in checkpoints).
    pub rms: RunningMeanVar,
    /// Discount γ of the return.
    gamma: f64,
    /// Each environment's discounted return so far.
    returns: Vec<f64>,
}

impl RewardScaler {
    /// A scaler for `num_envs` environments at discount `gamma`, continuing `rms`.
    pub fn new(rms: RunningMeanVar, gamma: f64, num_envs: usize) -> Self {
        Self {
            rms,
            gamma,
            returns: vec![0.0; num_envs],
        }
    }

    /// Forgets the environments' running returns (their episodes restart).
    pub fn restart(&mut self) {
        self.returns.iter_mut().for_each(|r| *r = 0.0);
    }

    /// The scaled reward of environment `env`'s step; `ended`: its episode ended there.
    pub fn scale(&mut self, env: usize, reward: f64, ended: bool) -> f64 {
        let ret = &mut self.returns[env];
        *ret = *ret * self.gamma + reward;
        self.rms.update(&[*ret as f32]);
        if ended {
            *ret = 0.0;
        }
        (reward / (self.rms.var[0] + 1e-8).sqrt()).clamp(-REWARD_CLIP, REWARD_CLIP)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_rewards_scale_to_the_inverse_spread_of_their_return() {
        let mut s = RewardScaler::new(RunningMeanVar::new(1), 0.0, 1);
        // γ = 0: the return is the reward itself; a constant has spread → 0, so the scaled
        // reward is clipped, never infinite
        let r: Vec<f64> = (0..50).map(|_| s.scale(0, -2.0, false)).collect();
        assert!(r.iter().all(|x| x.is_finite() && x.abs() <= REWARD_CLIP));
        let mut s = RewardScaler::new(RunningMeanVar::new(1), 0.0, 1);
        let alt: Vec<f64> = (0..2000)
            .map(|k| s.scale(0, if k % 2 == 0 { 1.0 } else { -1.0 }, false))
            .collect();
        // returns ±1: variance 1, so rewards pass through near unchanged
        assert!((alt[1999].abs() - 1.0).abs() < 0.01, "{}", alt[1999]);
    }

    #[test]
    fn reset_steps_leave_the_observation_statistics_alone() {
        let mut n = ObservationNormalizer {
            rms: RunningMeanVar::new(4),
            mirror: None,
        };
        let mut out = [0.0; 4];
        n.observe(&[1.0; 4], true, &mut out);
        let count = n.rms.count;
        n.observe(&[100.0; 4], false, &mut out);
        assert_eq!(n.rms.count, count);
    }
}
