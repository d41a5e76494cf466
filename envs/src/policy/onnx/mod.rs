//! ONNX export of a frozen policy: one graph of constant initializers that computes
//! [`QnnPolicy`]'s action for a batch of observations (normaliser, component blocks,
//! quaternion layers as their real Hamilton matrices, tanh, output slice, mirror, rest offset,
//! action scaling, clip) and the commanded strut forces; `docs/learning.md` › ONNX export. The
//! graph is built in [`graph`], its protobuf messages are [`proto`].
use std::fmt;
use std::path::Path;

use prost::Message;

pub use graph::hamilton_matrix;

use self::proto::{ModelProto, OperatorSetIdProto, StringStringEntryProto};
use super::{NormalizerFile, PolicyError, PolicyFile, QnnPolicy};
use crate::env::{env_config, ActionMode};

mod graph;
pub mod proto;

/// The ONNX IR version of the exported model (ONNX 1.10–1.13).
pub const IR_VERSION: i64 = 8;
/// The version of the default operator set (`ai.onnx`) its nodes use.
pub const OPSET: i64 = 17;
/// Name of the graph input, float32 `[batch, obs_dim]`.
pub const OBS: &str = "obs";
/// Name of the action output, float32 `[batch, act_dim]` in `[-1, 1]`.
pub const ACTION: &str = "action";
/// Name of the force output, float32 `[batch, act_dim]` [N] (active envs only).
pub const FORCE: &str = "force";
/// The symbolic batch dimension of the input and outputs.
pub const BATCH: &str = "batch";

/// The `force` output of an exported policy, or why there is none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ForceOutput {
    /// `action × max_force` [N], `action.max_force` of the environment the file pins.
    Pinned(f64),
    /// `action × max_force` [N], from today's registered preset of the file's env id (the
    /// file predates env pinning).
    Preset(f64),
    /// None: the environment's actions are semi-active valve openings, not forces.
    SemiActive,
    /// None: the file pins no environment and its env id is not registered.
    UnknownEnv,
}

impl ForceOutput {
    /// What the `force` output of `file`'s graph is.
    pub fn of(file: &PolicyFile) -> Self {
        let (action, pinned) = match &file.env {
            Some(p) => (p.config.action.clone(), true),
            None => match env_config(&file.env_id, &[]) {
                Ok(cfg) => (cfg.action, false),
                Err(_) => return Self::UnknownEnv,
            },
        };
        match (action.mode, pinned) {
            (ActionMode::SemiActive, _) => Self::SemiActive,
            (ActionMode::Active, true) => Self::Pinned(action.max_force),
            (ActionMode::Active, false) => Self::Preset(action.max_force),
        }
    }

    /// The force per unit action [N], `None` without a `force` output.
    pub fn max_force(&self) -> Option<f64> {
        match self {
            Self::Pinned(f) | Self::Preset(f) => Some(*f),
            Self::SemiActive | Self::UnknownEnv => None,
        }
    }
}

impl fmt::Display for ForceOutput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Pinned(n) => write!(f, "action × {n} N (action.max_force of the pinned env)"),
            Self::Preset(n) => write!(
                f,
                "action × {n} N (action.max_force of today's preset: the file pins no env)"
            ),
            Self::SemiActive => write!(
                f,
                "no force output: the actions are semi-active valve openings"
            ),
            Self::UnknownEnv => write!(
                f,
                "no force output: the file pins no env and its id is not registered"
            ),
        }
    }
}

/// A frozen policy as an ONNX model.
#[derive(Clone, Debug)]
pub struct OnnxPolicy {
    /// The model: input [`OBS`], outputs [`ACTION`] and (see `force`) [`FORCE`].
    pub model: ModelProto,
    /// What its `force` output is, or why it has none.
    pub force: ForceOutput,
}

impl OnnxPolicy {
    /// The graph of `policy` (its file, and its rest action as a constant).
    pub fn new(policy: &QnnPolicy) -> Self {
        let file = policy.file();
        let force = ForceOutput::of(file);
        let graph = graph::policy_graph(policy, &force, graph_doc(file));
        let model = ModelProto {
            ir_version: IR_VERSION,
            opset_import: vec![OperatorSetIdProto {
                domain: String::new(),
                version: OPSET,
            }],
            producer_name: "hisrl".into(),
            producer_version: env!("CARGO_PKG_VERSION").into(),
            doc_string: format!(
                "hisrl frozen quaternion policy for {} (docs/learning.md, ONNX export)",
                file.env_id
            ),
            graph: Some(graph),
            metadata_props: metadata(file, &force),
        };
        Self { model, force }
    }

    /// The model's protobuf bytes (an `.onnx` file).
    pub fn to_bytes(&self) -> Vec<u8> {
        self.model.encode_to_vec()
    }

    /// Writes the `.onnx` file atomically (a temporary file beside it, then a rename).
    pub fn save(&self, path: &Path) -> Result<(), PolicyError> {
        let err = |source| PolicyError::Write {
            path: path.to_path_buf(),
            source,
        };
        let tmp = path.with_extension("onnx.tmp");
        std::fs::write(&tmp, self.to_bytes()).map_err(err)?;
        std::fs::rename(&tmp, path).map_err(|e| {
            // best effort: the temporary file is ours; the rename's error is the one reported
            let _ = std::fs::remove_file(&tmp);
            err(e)
        })
    }
}

/// The graph's description: what it computes, in the order of its nodes.
fn graph_doc(file: &PolicyFile) -> String {
    let mut steps: Vec<String> = Vec::new();
    if file.obs_norm.is_some() {
        let c = NormalizerFile::CLIP;
        steps.push(format!(
            "x = clip((obs - obs_mean) * obs_inv_std, -{c}, {c})"
        ));
    }
    if file.mirror.is_some() {
        steps.push("rows = [x; x P_o^T]".into());
    }
    steps.push("h = tanh(... tanh(gather(rows, block_order) W_0 + b_0) ... W_L + b_L)".into());
    steps.push("mean = h[:, :act_dim]".into());
    if file.mirror.is_some() {
        steps.push("mean = (mean(x) + mean(P_o x) P_a^T) / 2".into());
    }
    if file.rest_observation.is_some() {
        steps.push("mean = mean - rest_action (precomputed at the rest observation)".into());
    }
    steps.push("action = clip(mean * action_scale + action_bias, -1, 1)".into());
    steps.join("; ")
}

/// The provenance of `file` as `metadata_props`.
fn metadata(file: &PolicyFile, force: &ForceOutput) -> Vec<StringStringEntryProto> {
    let meta = &file.metadata;
    let action_mode = match force {
        ForceOutput::Pinned(_) | ForceOutput::Preset(_) => "active",
        ForceOutput::SemiActive => "semi_active",
        ForceOutput::UnknownEnv => "unknown",
    };
    let mut props = vec![
        (
            "format",
            format!("{} version {}", super::FORMAT, file.version),
        ),
        ("env_id", file.env_id.clone()),
        ("env_config_hash", file.env_config_hash.clone()),
        ("env_pinned", file.env.is_some().to_string()),
        (
            "obs_names",
            serde_json::to_string(&file.observation).unwrap_or_default(),
        ),
        ("obs_dim", file.obs_dim.to_string()),
        ("act_dim", file.act_dim.to_string()),
        ("algorithm", meta.algorithm.clone()),
        ("steps", meta.steps.to_string()),
        ("seed", meta.seed.to_string()),
        ("mirror", file.mirror.is_some().to_string()),
        (
            "zero_at_rest",
            if file.rest_observation.is_some() {
                "true: rest_action, the mean at the rest observation, is a precomputed constant"
            } else {
                "false"
            }
            .to_string(),
        ),
        ("action_mode", action_mode.to_string()),
        ("force", force.to_string()),
    ];
    if let Some(max_force) = force.max_force() {
        props.push(("max_force_n", max_force.to_string()));
    }
    if let Some(commit) = &meta.git_commit {
        props.push(("git_commit", commit.clone()));
    }
    props
        .into_iter()
        .map(|(key, value)| StringStringEntryProto {
            key: key.into(),
            value,
        })
        .collect()
}
