//! `QuaternionMlp`: quaternion layers with split (component-wise) tanh activations, a tanh
//! output, observation groups reordered to component blocks on the way in — the same network
//! as the frozen `QnnPolicy`, which is what it exports to.
use burn::config::Config;
use burn::module::Module;
use burn::tensor::{Device, Int, Tensor, TensorData};
use hisrl_envs::policy::{InitScheme, LayerFile, PolicyFile};

use super::linear::QuaternionLinear;

/// Configuration of a [`QuaternionMlp`].
#[derive(Config, Debug)]
pub struct QuaternionMlpConfig {
    /// Observation size (a multiple of 4, quaternion groups of four signals).
    pub d_input: usize,
    /// Hidden widths (multiples of 4).
    pub d_hidden: Vec<usize>,
    /// Action size (the network's output is `4⌈d_output/4⌉` wide).
    pub d_output: usize,
    /// Initialisation seed (ChaCha8).
    #[config(default = 0)]
    pub seed: u64,
    /// He instead of Glorot initialisation.
    #[config(default = false)]
    pub he_init: bool,
}

/// A quaternion MLP.
#[derive(Module, Debug)]
pub struct QuaternionMlp {
    /// The layers, input first.
    pub layers: Vec<QuaternionLinear>,
}

impl QuaternionMlpConfig {
    /// The network at its Parcollet initialisation: the very values of
    /// `PolicyFile::initialise_with` for the same seed, so an exported untrained network and
    /// the frozen `untrained` baseline are one and the same.
    pub fn init(&self, device: &Device) -> QuaternionMlp {
        let scheme = if self.he_init {
            InitScheme::He
        } else {
            InitScheme::Glorot
        };
        let file = PolicyFile::initialise_with(
            "",
            "",
            self.d_input,
            self.d_output,
            &self.d_hidden,
            self.seed,
            scheme,
        );
        QuaternionMlp::from_policy_file(&file, device)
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
        self.forward_linear_output(obs).tanh()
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
                x = x.tanh();
            }
        }
        x
    }

    /// Number of trainable parameters (`in·out/4 + out` per layer).
    pub fn parameter_count(&self) -> usize {
        self.num_params()
    }

    /// The frozen export: a policy file for `env_id` (obs normaliser and metadata to be set
    /// by the caller).
    pub fn to_policy_file(
        &self,
        env_id: &str,
        env_config_hash: &str,
        act_dim: usize,
    ) -> PolicyFile {
        let layers: Vec<_> = self
            .layers
            .iter()
            .map(QuaternionLinear::to_layer_file)
            .collect();
        let mut f =
            PolicyFile::initialise(env_id, env_config_hash, layers[0].d_input, act_dim, &[], 0);
        f.layers = layers;
        f.metadata.algorithm = "export".into();
        f
    }
}

/// Column order that turns quaternion groups `[q0 | q1 | …]` into component blocks
/// `[r (n) | i (n) | j (n) | k (n)]`: block entry `c·n + g` takes column `4 g + c`.
fn blocked_order(d: usize, device: &Device) -> Tensor<1, Int> {
    let n = d / 4;
    let idx: Vec<i64> = (0..d).map(|t| (4 * (t % n) + t / n) as i64).collect();
    Tensor::from_data(TensorData::new(idx, [d]), device)
}
