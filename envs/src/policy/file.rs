//! The policy file (JSON, versioned): architecture, per-layer quaternion weights `r, i, j, k`
//! and real bias, activation, observation normaliser, action scaling, the environment id and
//! a hash of its configuration, and training metadata.
//!
//! Layer semantics (component-blocked features: a width-4n vector is `[r (n) | i (n) | j (n) |
//! k (n)]`): `y = x W + b` with the Hamilton block weight built from the four `[in/4, out/4]`
//! matrices (`docs/learning.md`). Observations arrive in quaternion groups `[q0 | q1 | …]` of four
//! signals; the policy reorders them to component blocks before the first layer. Actions are
//! the first `act_dim` entries of `tanh` of the last layer, times `action_scale`, plus
//! `action_bias`.
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::PolicyError;

/// Format tag of policy files.
pub const FORMAT: &str = "hisrl-policy";
/// Current format version.
pub const VERSION: u32 = 1;

/// One quaternion linear layer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerFile {
    /// Input width (multiple of 4).
    pub d_input: usize,
    /// Output width (multiple of 4).
    pub d_output: usize,
    /// Real parts, `[d_input/4][d_output/4]`.
    pub r: Vec<Vec<f32>>,
    /// i parts.
    pub i: Vec<Vec<f32>>,
    /// j parts.
    pub j: Vec<Vec<f32>>,
    /// k parts.
    pub k: Vec<Vec<f32>>,
    /// Real bias, length `d_output`.
    pub bias: Vec<f32>,
}

/// The observation normaliser: `(obs − mean)/√(var + 1e-8)`, clipped to ±10.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalizerFile {
    /// Means.
    pub mean: Vec<f64>,
    /// Variances.
    pub var: Vec<f64>,
}

impl NormalizerFile {
    /// The bound the normalised observation is clipped to (±).
    pub const CLIP: f32 = 10.0;

    /// Per entry, `(mean, 1/√(var + 1e-8))` in f32, as the frozen policy and its ONNX graph
    /// apply them: `((obs − mean) · inv_std).clamp(−CLIP, CLIP)`.
    pub fn mean_inv_std(&self) -> Vec<(f32, f32)> {
        self.mean
            .iter()
            .zip(&self.var)
            .map(|(m, v)| (*m as f32, (1.0 / (v + 1e-8).sqrt()) as f32))
            .collect()
    }
}

/// Where a policy came from.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PolicyMetadata {
    /// `ppo`, `emulator`, `untrained`, …
    pub algorithm: String,
    /// Environment steps trained.
    pub steps: u64,
    /// Initialisation / training seed.
    pub seed: u64,
    /// Git commit of the trainer, if known.
    pub git_commit: Option<String>,
    /// Initialisation scheme of the trained network (`None`: Glorot), so that `untrained`
    /// can rebuild its starting point from `seed`.
    pub init_scheme: Option<InitScheme>,
    /// Factor the output layer's initial weights were scaled by (`None`: 1).
    pub init_output_gain: Option<f32>,
}

/// A frozen policy as stored on disk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] of the writer.
    pub version: u32,
    /// Environment id the policy was trained on.
    pub env_id: String,
    /// FNV-1a hash of that environment pinned, as written at training time (config and
    /// suspension contents, [`crate::env::PinnedEnv::hash`]): an identifier; environments are
    /// compared field by field.
    pub env_config_hash: String,
    /// The environment it was trained on, complete (absent in files written before pinning).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub env: Option<crate::env::PinnedEnv>,
    /// Observation size.
    pub obs_dim: usize,
    /// Names of the observation entries it was trained on (the layout check on loading).
    #[serde(default)]
    pub observation: Vec<String>,
    /// Action size (≤ the last layer's width).
    pub act_dim: usize,
    /// Hidden activation: `tanh` (split, component-wise).
    pub activation: String,
    /// The layers, input first.
    pub layers: Vec<LayerFile>,
    /// Observation normaliser, if the policy was trained with one.
    pub obs_norm: Option<NormalizerFile>,
    /// Action scale per entry.
    pub action_scale: Vec<f32>,
    /// Action offset per entry.
    pub action_bias: Vec<f32>,
    /// Training metadata.
    #[serde(default)]
    pub metadata: PolicyMetadata,
    /// Mirror symmetry (absent: none): the action is `½ (μ(x) + P_a μ(P_o x))` on the
    /// normalised observation `x`, with the normaliser symmetric under `P_o`, so the mirrored
    /// car gets the mirrored action.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mirror: Option<crate::env::Mirror>,
    /// The observation of the car at rest (absent: none): the network's output there is
    /// subtracted from every action, so the policy applies no force at rest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest_observation: Option<Vec<f32>>,
}

impl PolicyFile {
    /// Reads and validates a policy file.
    pub fn load(path: &Path) -> Result<Self, PolicyError> {
        let bytes = std::fs::read(path).map_err(|source| PolicyError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let file: Self = serde_json::from_slice(&bytes).map_err(|source| PolicyError::Parse {
            path: path.to_path_buf(),
            source,
        })?;
        file.validate(path)?;
        Ok(file)
    }

    /// Writes the file atomically (temporary file, then rename).
    pub fn save(&self, path: &Path) -> Result<(), PolicyError> {
        let err = |source| PolicyError::Write {
            path: path.to_path_buf(),
            source,
        };
        let text = serde_json::to_string(self).map_err(|e| err(std::io::Error::other(e)))?;
        let tmp = path.with_extension("json.tmp");
        std::fs::write(&tmp, text).map_err(err)?;
        std::fs::rename(&tmp, path).map_err(err)
    }

    /// Number of trainable parameters: `in·out/4 + out` per layer.
    pub fn parameter_count(&self) -> usize {
        self.layers
            .iter()
            .map(|l| l.d_input * l.d_output / 4 + l.d_output)
            .sum()
    }
}

/// FNV-1a 64-bit hash of `text`, as 16 hex digits (stable across platforms and versions).
pub(crate) fn fnv1a(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Quaternion weight initialisation of Parcollet et al. (2019), fans in quaternion units.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InitScheme {
    /// σ = 1/√(2 (n_in + n_out)).
    Glorot,
    /// σ = 1/√(2 n_in).
    He,
}

impl PolicyFile {
    /// A policy of widths `obs_dim → hidden… → 4⌈act_dim/4⌉` with every weight and bias zero:
    /// the template an exporter fills in (the random initialisation is the trainer's,
    /// `hisrl_train::quaternion`), and a neutral controller for tests.
    pub fn zeros(
        env_id: &str,
        env_config_hash: &str,
        obs_dim: usize,
        act_dim: usize,
        hidden: &[usize],
    ) -> Self {
        let mut widths = vec![obs_dim];
        widths.extend_from_slice(hidden);
        widths.push(act_dim.div_ceil(4) * 4);
        let layers = widths
            .windows(2)
            .map(|w| {
                let zero = vec![vec![0.0f32; w[1] / 4]; w[0] / 4];
                LayerFile {
                    d_input: w[0],
                    d_output: w[1],
                    r: zero.clone(),
                    i: zero.clone(),
                    j: zero.clone(),
                    k: zero,
                    bias: vec![0.0; w[1]],
                }
            })
            .collect();
        Self {
            format: FORMAT.into(),
            version: VERSION,
            env_id: env_id.into(),
            env_config_hash: env_config_hash.into(),
            env: None,
            obs_dim,
            observation: Vec::new(),
            act_dim,
            activation: "tanh".into(),
            layers,
            obs_norm: None,
            action_scale: vec![1.0; act_dim],
            action_bias: vec![0.0; act_dim],
            metadata: PolicyMetadata::default(),
            mirror: None,
            rest_observation: None,
        }
    }
}
