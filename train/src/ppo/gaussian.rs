//! The actor's action distribution, a diagonal Gaussian `N(μ(s), diag σ²)` with a
//! state-independent `σ = exp(log_std)`: its log-density and entropy, in plain f32 for
//! sampling in the rollout and as burn tensors for the loss.
//!
//! ```text
//! a = μ(s) + σ ⊙ ε,  ε ~ N(0, I)
//! log π(a|s) = −Σ_i (z_i²/2 + ln σ_i) − (n/2) ln 2π,   z = (a − μ(s))/σ   (z = ε when sampled)
//! H = Σ_i ln σ_i + (n/2) ln(2πe)
//! ```
use burn::tensor::Tensor;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// ½ ln 2π.
const HALF_LN_2PI: f32 = 0.918_938_5;

/// The noise of one rollout: `σ` and the log-density's normaliser `Σ ln σ_i + (n/2) ln 2π`.
pub struct GaussianNoise {
    std: Vec<f32>,
    log_norm: f32,
}

impl GaussianNoise {
    /// The noise of log standard deviations `log_std` (one per action entry).
    pub fn new(log_std: &[f32]) -> Self {
        Self {
            std: log_std.iter().map(|l| l.exp()).collect(),
            log_norm: log_std.iter().sum::<f32>() + HALF_LN_2PI * log_std.len() as f32,
        }
    }

    /// Samples `action = mu + σ ⊙ ε`; returns its log-probability `log π(action)`.
    pub fn sample(&self, mu: &[f32], rng: &mut ChaCha8Rng, action: &mut [f32]) -> f32 {
        let mut log_prob = -self.log_norm;
        for ((a, mu), std) in action.iter_mut().zip(mu).zip(&self.std) {
            let eps: f32 = StandardNormal.sample(rng);
            *a = mu + std * eps;
            log_prob -= 0.5 * eps * eps;
        }
        log_prob
    }
}

/// `log π(a|s)` `[b]` of the actions `[b × n]` under means `mu` `[b × n]` and `log_std`
/// `[1 × n]`.
pub fn log_prob(actions: Tensor<2>, mu: Tensor<2>, log_std: Tensor<2>) -> Tensor<1> {
    let [b, n] = actions.dims();
    let z = (actions - mu) / log_std.clone().exp();
    (z.powi_scalar(2).mul_scalar(-0.5) - log_std)
        .sum_dim(1)
        .reshape([b])
        .sub_scalar(HALF_LN_2PI * n as f32)
}

/// The entropy `H` (a one-entry tensor) of `log_std` `[1 × n]`.
pub fn entropy(log_std: Tensor<2>) -> Tensor<1> {
    let [_, n] = log_std.dims();
    log_std.sum().add_scalar((HALF_LN_2PI + 0.5) * n as f32)
}
