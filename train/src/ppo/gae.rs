//! Generalised advantage estimates (Schulman et al. 2016) over a [`Rollout`]:
//!
//! ```text
//! δ_t = r_t + γ V(s_{t+1}) (1 − terminated_t) − V(s_t)
//! A_t = δ_t + γ λ (1 − ended_t) A_{t+1},      R_t = A_t + V(s_t)
//! ```
//!
//! with `ended = terminated ∨ truncated`; an invalid (resetting) step has `A = 0`, `R = V` and
//! cuts the recursion.
use super::rollout::Rollout;

impl Rollout {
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
                let carry = if self.terminated[k] || self.truncated[k] {
                    0.0
                } else {
                    1.0
                };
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
        r.valid[1] = false;
        r.terminated[0] = true;
        r.compute_advantages(0.5, 1.0);
        assert_eq!(r.advantages[0], 1.0, "terminated: no value after the end");
        r.terminated[0] = false;
        r.truncated[0] = true;
        r.compute_advantages(0.5, 1.0);
        assert_eq!(
            r.advantages[0],
            1.0 + 0.5 * 10.0,
            "truncated: V(final) bootstraps"
        );
        assert_eq!(r.advantages[1], 0.0);
        assert_eq!(r.advantages[2], 1.0);
    }

    #[test]
    fn an_episode_end_cuts_the_recursion_across_the_next_episode() {
        // without the cut, A_0 would carry γλ A_2 of the next episode
        let mut r = rollout(&[0.0, 0.0, 5.0], &[0.0, 0.0, 0.0, 0.0]);
        r.truncated[0] = true;
        r.valid[1] = false;
        r.compute_advantages(1.0, 1.0);
        assert_eq!(r.advantages[0], 0.0);
        assert_eq!(r.advantages[2], 5.0);
    }
}
