//! `QuaternionMlp`: quaternion layers with split (component-wise) tanh activations, a tanh
//! output, observation groups reordered to component blocks on the way in — the same network
//! as the frozen `QnnPolicy`, which is what it exports to.
use burn::config::Config;
use burn::module::Module;
use burn::tensor::{Device, Int, Tensor, TensorData};
use hisrl_envs::policy::{initial_layers, InitScheme, LayerFile, PolicyFile};

use super::linear::QuaternionLinear;

/// Configuration of a [`QuaternionMlp`].
#[derive(Config, Debug)]
pub struct QuaternionMlpConfig {
    /// Observation size (a multiple of 4, quaternion groups of four signals).
    pub d_input: usize,
    /// Hidden widths (multiples of 4).
    pub d_hidden: Vec<usize>,
    /// Output size (the network's output is `4⌈d_output/4⌉` wide).
    pub d_output: usize,
    /// Initialisation seed (one ChaCha8 stream, layer by layer).
    #[config(default = 0)]
    pub seed: u64,
    /// Fan rule of the initialisation.
    #[config(default = "InitScheme::Glorot")]
    pub scheme: InitScheme,
    /// Factor on the output layer's initial weights (small: start near zero action).
    #[config(default = 1.0)]
    pub output_gain: f32,
}

/// A quaternion MLP.
#[derive(Module, Debug)]
pub struct QuaternionMlp {
    /// The layers, input first.
    pub layers: Vec<QuaternionLinear>,
}

impl QuaternionMlpConfig {
    /// The network at its Parcollet initialisation: every layer drawn in turn from one ChaCha8
    /// stream of `seed`, the output layer scaled by `output_gain`. The same config gives the same
    /// bits, so an `untrained` baseline rebuilt from a policy file's metadata is exactly the
    /// network its trainer started from.
    pub fn init(&self, device: &Device) -> QuaternionMlp {
        let mut widths = vec![self.d_input];
        widths.extend_from_slice(&self.d_hidden);
        widths.push(self.d_output.div_ceil(4) * 4);
        let layers = initial_layers(&widths, self.seed, self.scheme, self.output_gain);
        QuaternionMlp::from_layers(&layers, device)
    }
}

impl QuaternionMlp {
    /// The network holding a policy file's layers.
    pub fn from_policy_file(file: &PolicyFile, device: &Device) -> Self {
        Self::from_layers(&file.layers, device)
    }

    /// The network holding `layers`.
    pub fn from_layers(layers: &[LayerFile], device: &Device) -> Self {
        Self {
            layers: layers
                .iter()
                .map(|l| QuaternionLinear::from_layer_file(l, device))
                .collect(),
        }
    }

    /// The layers' values.
    pub fn to_layers(&self) -> Vec<LayerFile> {
        self.layers
            .iter()
            .map(QuaternionLinear::to_layer_file)
            .collect()
    }

    /// Output `[batch, 4⌈act/4⌉]` (blocked, after tanh) for observations `[batch, d_input]` in
    /// quaternion groups.
    pub fn forward(&self, obs: Tensor<2>) -> Tensor<2> {
        tanh(self.forward_linear_output(obs))
    }

    /// The same without the final tanh (a linear output layer, for value heads).
    pub fn forward_linear_output(&self, obs: Tensor<2>) -> Tensor<2> {
        let [_, d] = obs.dims();
        let device = obs.device();
        let mut x = obs.select(1, blocked_order(d, &device));
        let last = self.layers.len().saturating_sub(1);
        for (l, layer) in self.layers.iter().enumerate() {
            x = layer.forward(x);
            if l < last {
                x = tanh(x);
            }
        }
        x
    }

    /// Number of trainable parameters (`in·out/4 + out` per layer).
    pub fn parameter_count(&self) -> usize {
        self.num_params()
    }

    /// The frozen export: a policy file for `env_id` driving `act_dim` actions (obs normaliser,
    /// observation names and metadata to be set by the caller).
    pub fn to_policy_file(
        &self,
        env_id: &str,
        env_config_hash: &str,
        act_dim: usize,
    ) -> PolicyFile {
        let layers = self.to_layers();
        let mut f = PolicyFile::zeros(env_id, env_config_hash, layers[0].d_input, act_dim, &[]);
        f.layers = layers;
        f
    }
}

/// `tanh(x) = 1 − 2/(e^{2x} + 1)` on `x` clamped to ±15 (the formula of the frozen
/// `QnnPolicy`; the clamp keeps `e^{2x}` and its gradient finite, and `tanh′(15) ≈ 4e-13`).
/// Burn's own `tanh` calls libm's `tanhf` per element, and its autodiff again in the backward
/// pass: that was 52 % of a PPO run's trainer thread (perf, 16 envs of `HisClassic-Active-v0`).
fn tanh(x: Tensor<2>) -> Tensor<2> {
    x.clamp(-15.0, 15.0)
        .mul_scalar(2.0)
        .exp()
        .add_scalar(1.0)
        .recip()
        .mul_scalar(-2.0)
        .add_scalar(1.0)
}

/// Column order that turns quaternion groups `[q0 | q1 | …]` into component blocks
/// `[r (n) | i (n) | j (n) | k (n)]`: block entry `c·n + g` takes column `4 g + c`.
fn blocked_order(d: usize, device: &Device) -> Tensor<1, Int> {
    let n = d / 4;
    let idx: Vec<i64> = (0..d).map(|t| (4 * (t % n) + t / n) as i64).collect();
    Tensor::from_data(TensorData::new(idx, [d]), device)
}
