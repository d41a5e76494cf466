//! One PPO rollout (`T` steps × `N` environments, step-major) and its generalised advantage
//! estimates (Schulman et al. 2016):
//!
//! ```text
//! δ_t = r_t + γ V(s_{t+1}) (1 − terminated_t) − V(s_t)
//! A_t = δ_t + γ λ (1 − done_t) A_{t+1},      R_t = A_t + V(s_t)
//! ```
//!
//! The vector of environments resets on the step after an episode ends (that step's action is
//! ignored and its reward is 0): such steps are stored as not `valid` and take no part in the
//! loss. Because of that, `s_{t+1}` of an episode's last step is its true final observation,
//! so truncated episodes bootstrap from `V(final)` and terminated ones from 0.

/// Storage of one rollout.
#[derive(Clone, Debug)]
pub struct Rollout {
    /// Environments `N`.
    pub num_envs: usize,
    /// Steps per environment `T`.
    pub steps: usize,
    /// Observation size.
    pub obs_dim: usize,
    /// Action size.
    pub act_dim: usize,
    /// Normalised observations the actions were chosen on, `[T·N × obs_dim]`.
    pub obs: Vec<f32>,
    /// Sampled (unclipped) actions, `[T·N × act_dim]`.
    pub actions: Vec<f32>,
    /// Log-probability of each action under the acting policy.
    pub log_probs: Vec<f32>,
    /// Scaled rewards.
    pub rewards: Vec<f32>,
    /// The episode ended on this step (terminated or truncated).
    pub done: Vec<bool>,
    /// The episode terminated on this step (no bootstrapping).
    pub terminated: Vec<bool>,
    /// A real step (false: the environment was resetting and ignored the action).
    pub valid: Vec<bool>,
    /// Critic values `V(s_t)`, then the `N` values of the observations after the last step.
    pub values: Vec<f32>,
    /// Advantages (after [`Rollout::compute_advantages`]).
    pub advantages: Vec<f32>,
    /// Value targets `A + V`.
    pub returns: Vec<f32>,
}

impl Rollout {
    /// Empty storage for `steps × num_envs`.
    pub fn new(num_envs: usize, steps: usize, obs_dim: usize, act_dim: usize) -> Self {
        let n = num_envs * steps;
        Self {
            num_envs,
            steps,
            obs_dim,
            act_dim,
            obs: vec![0.0; n * obs_dim],
            actions: vec![0.0; n * act_dim],
            log_probs: vec![0.0; n],
            rewards: vec![0.0; n],
            done: vec![false; n],
            terminated: vec![false; n],
            valid: vec![false; n],
            values: vec![0.0; n + num_envs],
            advantages: vec![0.0; n],
            returns: vec![0.0; n],
        }
    }

    /// Samples stored (`T·N`).
    pub fn len(&self) -> usize {
        self.num_envs * self.steps
    }

    /// Whether it holds no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Indices of the valid samples.
    pub fn valid_indices(&self) -> Vec<usize> {
        (0..self.len()).filter(|&k| self.valid[k]).collect()
    }

    /// Fills `advantages` and `returns` from `rewards`, `values` and the flags.
    pub fn compute_advantages(&mut self, gamma: f64, lambda: f64) {
        let (n, t_max) = (self.num_envs, self.steps);
        for e in 0..n {
            let mut last = 0.0f64;
            for t in (0..t_max).rev() {
                let k = t * n + e;
                if !self.valid[k] {
                    self.advantages[k] = 0.0;
                    self.returns[k] = self.values[k];
                    last = 0.0;
                    continue;
                }
                let next_value = f64::from(self.values[k + n]);
                let bootstrap = if self.terminated[k] { 0.0 } else { 1.0 };
                let delta = f64::from(self.rewards[k]) + gamma * next_value * bootstrap
                    - f64::from(self.values[k]);
                let carry = if self.done[k] { 0.0 } else { 1.0 };
                last = delta + gamma * lambda * carry * last;
                self.advantages[k] = last as f32;
                self.returns[k] = (last + f64::from(self.values[k])) as f32;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rollout(rewards: &[f32], values: &[f32]) -> Rollout {
        let mut r = Rollout::new(1, rewards.len(), 4, 1);
        r.rewards.copy_from_slice(rewards);
        r.values.copy_from_slice(values);
        r.valid.iter_mut().for_each(|v| *v = true);
        r
    }

    #[test]
    fn lambda_one_gives_discounted_returns_minus_values() {
        let mut r = rollout(&[1.0, 2.0, 3.0], &[0.5, 0.25, 0.125, 4.0]);
        r.compute_advantages(0.5, 1.0);
        // R_0 = 1 + 0.5·2 + 0.25·3 + 0.125·4 (bootstrap) = 3.25
        assert!((r.returns[0] - 3.25).abs() < 1e-6, "{:?}", r.returns);
        assert!((r.advantages[0] - 2.75).abs() < 1e-6);
    }

    #[test]
    fn lambda_zero_gives_one_step_td_errors() {
        let mut r = rollout(&[1.0, 2.0], &[0.5, 0.25, 1.0]);
        r.compute_advantages(0.9, 0.0);
        assert!((r.advantages[0] - (1.0 + 0.9 * 0.25 - 0.5)).abs() < 1e-6);
        assert!((r.advantages[1] - (2.0 + 0.9 * 1.0 - 0.25)).abs() < 1e-6);
    }

    #[test]
    fn termination_stops_bootstrapping_and_truncation_bootstraps_from_the_final_state() {
        // step 0 ends its episode; step 1 is the reset step (invalid); step 2 starts anew
        let mut r = rollout(&[1.0, 0.0, 1.0], &[0.0, 10.0, 0.0, 0.0]);
        r.done[0] = true;
        r.valid[1] = false;
        r.terminated[0] = true;
        r.compute_advantages(0.5, 1.0);
        assert_eq!(r.advantages[0], 1.0, "terminated: no value after the end");
        r.terminated[0] = false;
        r.compute_advantages(0.5, 1.0);
        assert_eq!(
            r.advantages[0],
            1.0 + 0.5 * 10.0,
            "truncated: V(final) bootstraps"
        );
        assert_eq!(r.advantages[1], 0.0);
        assert_eq!(r.advantages[2], 1.0);
    }
}
