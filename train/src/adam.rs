//! Adam (Kingma & Ba 2015) on one flat parameter vector, with global-norm gradient clipping.
//!
//! burn's optimisers clip per tensor and key their state by random parameter ids; PPO wants
//! the global norm over all parameters (`‖g‖₂ ≤ max_norm`, all tensors scaled by one factor)
//! and a state that a checkpoint restores bit for bit, so the update is written out here:
//!
//! ```text
//! m ← β1 m + (1 − β1) g,   v ← β2 v + (1 − β2) g²,   t ← t + 1
//! θ ← θ − lr · (m / (1 − β1ᵗ)) / (√(v / (1 − β2ᵗ)) + ε)
//! ```
use serde::{Deserialize, Serialize};

/// Adam's moments and step count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Adam {
    /// First-moment decay.
    pub beta1: f32,
    /// Second-moment decay.
    pub beta2: f32,
    /// Denominator guard.
    pub eps: f32,
    /// First moments, one per parameter.
    pub m: Vec<f32>,
    /// Second moments, one per parameter.
    pub v: Vec<f32>,
    /// Steps taken.
    pub t: u64,
}

impl Adam {
    /// Zero moments for `n` parameters, β = (0.9, 0.999), ε = 1e-5 (as CleanRL's PPO).
    pub fn new(n: usize) -> Self {
        Self {
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-5,
            m: vec![0.0; n],
            v: vec![0.0; n],
            t: 0,
        }
    }

    /// One step of `params` along `grad` at learning rate `lr`, after scaling `grad` so that
    /// its global L2 norm is at most `max_norm`; returns the norm before clipping.
    pub fn step(&mut self, params: &mut [f32], grad: &mut [f32], lr: f32, max_norm: f32) -> f32 {
        let norm = grad
            .iter()
            .map(|g| f64::from(*g).powi(2))
            .sum::<f64>()
            .sqrt() as f32;
        if norm > max_norm && norm > 0.0 {
            let s = max_norm / norm;
            grad.iter_mut().for_each(|g| *g *= s);
        }
        self.t += 1;
        let c1 = 1.0 - self.beta1.powi(self.t as i32);
        let c2 = 1.0 - self.beta2.powi(self.t as i32);
        for (((p, g), m), v) in params
            .iter_mut()
            .zip(grad.iter())
            .zip(&mut self.m)
            .zip(&mut self.v)
        {
            *m = self.beta1 * *m + (1.0 - self.beta1) * g;
            *v = self.beta2 * *v + (1.0 - self.beta2) * g * g;
            *p -= lr * (*m / c1) / ((*v / c2).sqrt() + self.eps);
        }
        norm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_step_moves_each_parameter_by_the_learning_rate() {
        // bias-corrected m/√v = sign(g) on step 1, so |Δθ| = lr (up to ε)
        let mut adam = Adam::new(3);
        let mut p = vec![1.0, 2.0, 3.0];
        let mut g = vec![0.5, -2.0, 1e-3];
        adam.step(&mut p, &mut g, 0.1, 1e9);
        for (got, want) in p.iter().zip([0.9, 2.1, 2.9]) {
            assert!((got - want).abs() < 1e-3, "{got} vs {want}");
        }
    }

    #[test]
    fn clipping_scales_the_whole_gradient_by_one_factor() {
        let mut adam = Adam::new(2);
        let mut p = vec![0.0, 0.0];
        let mut g = vec![3.0, 4.0];
        let norm = adam.step(&mut p, &mut g, 0.1, 1.0);
        assert_eq!(norm, 5.0);
        assert!(
            (g[0] - 0.6).abs() < 1e-6 && (g[1] - 0.8).abs() < 1e-6,
            "{g:?}"
        );
    }
}
