//! The graph of a frozen policy, built stage by stage in node order: the normaliser, the
//! mirror image rows, the component blocks, the quaternion layers as their real Hamilton
//! matrices, the mean's slice, the mirror average, the rest offset, the action scaling and
//! clip, and the force.
use super::proto::{
    AttributeProto, Dimension, GraphProto, NodeProto, TensorProto, TensorShapeProto,
    TensorTypeProto, TypeProto, ValueInfoProto, ATTRIBUTE_INT, FLOAT, INT64,
};
use super::{ForceOutput, ACTION, BATCH, FORCE, OBS};
use crate::policy::symmetry::image_matrix;
use crate::policy::{LayerFile, NormalizerFile, PolicyFile, QnnPolicy};

/// The graph of `policy` (its file, and its rest action as a constant) with the `force`
/// output `force`; `doc` its description.
pub(super) fn policy_graph(policy: &QnnPolicy, force: &ForceOutput, doc: String) -> GraphProto {
    let file = policy.file();
    let mut g = Graph::default();
    let x = normalise(&mut g, file);
    let rows = with_mirror_rows(&mut g, file, x);
    let blocked = component_blocks(&mut g, file.obs_dim, &rows);
    let h = quaternion_layers(&mut g, &file.layers, blocked);
    let mean = mean_slice(&mut g, file.act_dim, &h);
    let mean = mirror_average(&mut g, file, mean);
    let mean = rest_offset(&mut g, policy, mean);
    scaled_action(&mut g, file, &mean);
    let mut outputs = vec![value_info(ACTION, file.act_dim, "actions in [-1, 1]")];
    outputs.extend(force_output(&mut g, force, file.act_dim));
    GraphProto {
        node: g.node,
        name: "hisrl_policy".into(),
        initializer: g.initializer,
        doc_string: doc,
        input: vec![value_info(
            OBS,
            file.obs_dim,
            "raw observations, as the env returns them",
        )],
        output: outputs,
    }
}

/// The normaliser, as `QnnPolicy` applies it; returns the normalised observations' name
/// ([`OBS`] without a normaliser).
fn normalise(g: &mut Graph, file: &PolicyFile) -> String {
    let d = file.obs_dim;
    let Some(norm) = &file.obs_norm else {
        return OBS.to_string();
    };
    let (mean, inv_std): (Vec<f32>, Vec<f32>) = norm.mean_inv_std().into_iter().unzip();
    let mean = g.floats("obs_mean", &[d], mean, "observation normaliser: mean");
    let inv_std = g.floats(
        "obs_inv_std",
        &[d],
        inv_std,
        "observation normaliser: 1/sqrt(var + 1e-8)",
    );
    let lo = g.floats("obs_clip_min", &[], vec![-NormalizerFile::CLIP], "");
    let hi = g.floats("obs_clip_max", &[], vec![NormalizerFile::CLIP], "");
    let centred = g.op("Sub", "normalise/centre", &[OBS, &mean], "obs_centred");
    let scaled = g.op(
        "Mul",
        "normalise/scale",
        &[&centred, &inv_std],
        "obs_scaled",
    );
    g.op(
        "Clip",
        "normalise/clip",
        &[&scaled, &lo, &hi],
        "obs_normalised",
    )
}

/// The mirror image rows below the observations `x`: one network pass for both (`x` itself
/// without a mirror).
fn with_mirror_rows(g: &mut Graph, file: &PolicyFile, x: String) -> String {
    let Some(m) = &file.mirror else {
        return x;
    };
    let d = file.obs_dim;
    let p_o = g.floats(
        "mirror/obs_matrix",
        &[d, d],
        image_matrix(&m.observation),
        "P_o transposed: (x P_o^T)_i = sign_i x_source_i",
    );
    let mirrored = g.op("MatMul", "mirror/observation", &[&x, &p_o], "obs_mirrored");
    g.op_axis("Concat", "mirror/stack", &[&x, &mirrored], &["rows"], 0)
}

/// Quaternion groups `[q0 | q1 | …]` of the `d` features into component blocks `[r | i | j | k]`.
fn component_blocks(g: &mut Graph, d: usize, rows: &str) -> String {
    let groups = d / 4;
    let order = (0..d).map(|n| (4 * (n % groups) + n / groups) as i64);
    let order = g.int64s("block_order", order.collect());
    g.op_axis("Gather", "blocks", &[rows, &order], &["blocked"], 1)
}

/// Every layer `h = tanh(h W + b)`, `W` its [`hamilton_matrix`].
fn quaternion_layers(g: &mut Graph, layers: &[LayerFile], mut h: String) -> String {
    for (l, layer) in layers.iter().enumerate() {
        let w = g.floats(
            &format!("layer{l}/weight"),
            &[layer.d_input, layer.d_output],
            hamilton_matrix(layer),
            "Hamilton block matrix of r, i, j, k; rows: input [r|i|j|k], columns: output",
        );
        let b = g.floats(
            &format!("layer{l}/bias"),
            &[layer.d_output],
            layer.bias.clone(),
            "",
        );
        let z = g.op(
            "Gemm",
            &format!("layer{l}/gemm"),
            &[&h, &w, &b],
            &format!("layer{l}/linear"),
        );
        h = g.op(
            "Tanh",
            &format!("layer{l}/tanh"),
            &[&z],
            &format!("layer{l}/out"),
        );
    }
    h
}

/// The first `a` (act_dim) outputs of the network.
fn mean_slice(g: &mut Graph, a: usize, h: &str) -> String {
    let starts = g.int64s("mean/starts", vec![0]);
    let ends = g.int64s("mean/ends", vec![a as i64]);
    let axes = g.int64s("mean/axes", vec![1]);
    g.op("Slice", "mean", &[h, &starts, &ends, &axes], "mean_rows")
}

/// The mirror-symmetric mean `(mean(x) + mean(P_o x) P_a^T) / 2` (the mean itself without a
/// mirror).
fn mirror_average(g: &mut Graph, file: &PolicyFile, mean: String) -> String {
    let Some(m) = &file.mirror else {
        return mean;
    };
    let a = file.act_dim;
    let [direct, at_mirror] = ["mean_direct", "mean_at_mirror"];
    g.op_axis("Split", "mirror/split", &[&mean], &[direct, at_mirror], 0);
    let p_a = g.floats(
        "mirror/action_matrix",
        &[a, a],
        image_matrix(&m.action),
        "P_a transposed: (y P_a^T)_i = sign_i y_source_i",
    );
    let image = g.op("MatMul", "mirror/action", &[at_mirror, &p_a], "mean_image");
    let sum = g.op("Add", "mirror/sum", &[direct, &image], "mean_sum");
    let half = g.floats("half", &[], vec![0.5], "");
    g.op("Mul", "mirror/halve", &[&sum, &half], "mean_symmetric")
}

/// The mean less the rest action, a constant precomputed at the rest observation (the mean
/// itself for a file without one).
fn rest_offset(g: &mut Graph, policy: &QnnPolicy, mean: String) -> String {
    let file = policy.file();
    if file.rest_observation.is_none() {
        return mean;
    }
    let rest = g.floats(
        "rest_action",
        &[file.act_dim],
        policy.rest_action().to_vec(),
        "precomputed: the mean above at the rest observation",
    );
    g.op("Sub", "rest/subtract", &[&mean, &rest], "mean_from_rest")
}

/// [`ACTION`] `= clip(mean × action_scale + action_bias, -1, 1)`.
fn scaled_action(g: &mut Graph, file: &PolicyFile, mean: &str) {
    let a = file.act_dim;
    let scale = g.floats("action_scale", &[a], file.action_scale.clone(), "");
    let bias = g.floats("action_bias", &[a], file.action_bias.clone(), "");
    let scaled = g.op("Mul", "action/scale", &[mean, &scale], "action_scaled");
    let shifted = g.op("Add", "action/shift", &[&scaled, &bias], "action_shifted");
    let lo = g.floats("action_min", &[], vec![-1.0], "");
    let hi = g.floats("action_max", &[], vec![1.0], "");
    g.op("Clip", "action/clip", &[&shifted, &lo, &hi], ACTION);
}

/// [`FORCE`] `= action × max_force` [N] and its output, where `force` has one.
fn force_output(g: &mut Graph, force: &ForceOutput, a: usize) -> Option<ValueInfoProto> {
    let max_force = force.max_force()?;
    let n = g.floats(
        "max_force",
        &[],
        vec![max_force as f32],
        "action.max_force [N]",
    );
    g.op("Mul", "force", &[ACTION, &n], FORCE);
    Some(value_info(
        FORCE,
        a,
        "commanded strut forces [N], + pushes the body up",
    ))
}

/// `(component, sign)` of the Hamilton block `(input component, output component)`, 0 = r …
/// 3 = k (`docs/learning.md` › Features and weights).
const BLOCKS: [[(usize, f32); 4]; 4] = [
    [(0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0)],
    [(1, -1.0), (0, 1.0), (3, 1.0), (2, -1.0)],
    [(2, -1.0), (3, -1.0), (0, 1.0), (1, 1.0)],
    [(3, -1.0), (2, 1.0), (1, -1.0), (0, 1.0)],
];

/// The real `[d_input, d_output]` matrix `W` (row-major) of a quaternion layer, `y = x W + b`
/// on component-blocked features `[r | i | j | k]`: block `(p, q)` is `±` component `c` of
/// [`BLOCKS`], so `y_o = Σ_a w_{a,o} ⊗ x_a` exactly as `QnnPolicy`'s layer computes it.
pub fn hamilton_matrix(layer: &LayerFile) -> Vec<f32> {
    let (n_in, n_out) = (layer.d_input / 4, layer.d_output / 4);
    let components = [&layer.r, &layer.i, &layer.j, &layer.k];
    let mut w = vec![0.0f32; layer.d_input * layer.d_output];
    for (p, row) in BLOCKS.iter().enumerate() {
        for (q, &(c, sign)) in row.iter().enumerate() {
            for a in 0..n_in {
                for o in 0..n_out {
                    w[(p * n_in + a) * layer.d_output + q * n_out + o] = sign * components[c][a][o];
                }
            }
        }
    }
    w
}

/// A float32 `[batch, width]` graph input or output.
fn value_info(name: &str, width: usize, doc: &str) -> ValueInfoProto {
    let dim = vec![
        Dimension {
            dim_value: None,
            dim_param: Some(BATCH.into()),
        },
        Dimension {
            dim_value: Some(width as i64),
            dim_param: None,
        },
    ];
    ValueInfoProto {
        name: name.into(),
        r#type: Some(TypeProto {
            tensor_type: Some(TensorTypeProto {
                elem_type: FLOAT,
                shape: Some(TensorShapeProto { dim }),
            }),
        }),
        doc_string: doc.into(),
    }
}

/// The nodes and initializers under construction.
#[derive(Default)]
struct Graph {
    node: Vec<NodeProto>,
    initializer: Vec<TensorProto>,
}

impl Graph {
    /// Adds a float32 initializer of shape `dims` (`[]`: a scalar); returns its name.
    fn floats(&mut self, name: &str, dims: &[usize], data: Vec<f32>, doc: &str) -> String {
        debug_assert_eq!(data.len(), dims.iter().product::<usize>(), "{name}");
        self.initializer.push(TensorProto {
            dims: dims.iter().map(|&n| n as i64).collect(),
            data_type: FLOAT,
            float_data: data,
            int64_data: Vec::new(),
            name: name.into(),
            doc_string: doc.into(),
        });
        name.into()
    }

    /// Adds a 1-D int64 initializer; returns its name.
    fn int64s(&mut self, name: &str, data: Vec<i64>) -> String {
        self.initializer.push(TensorProto {
            dims: vec![data.len() as i64],
            data_type: INT64,
            float_data: Vec::new(),
            int64_data: data,
            name: name.into(),
            doc_string: String::new(),
        });
        name.into()
    }

    /// Adds a node of one output and no attributes; returns the output's name.
    fn op(&mut self, op_type: &str, name: &str, inputs: &[&str], output: &str) -> String {
        self.push(op_type, name, inputs, &[output], Vec::new());
        output.into()
    }

    /// Adds a node with an integer `axis` attribute; returns its first output's name.
    fn op_axis(
        &mut self,
        op_type: &str,
        name: &str,
        inputs: &[&str],
        outputs: &[&str],
        axis: i64,
    ) -> String {
        let axis = AttributeProto {
            name: "axis".into(),
            i: Some(axis),
            r#type: ATTRIBUTE_INT,
        };
        self.push(op_type, name, inputs, outputs, vec![axis]);
        outputs[0].into()
    }

    fn push(
        &mut self,
        op_type: &str,
        name: &str,
        inputs: &[&str],
        outputs: &[&str],
        attribute: Vec<AttributeProto>,
    ) {
        self.node.push(NodeProto {
            input: inputs.iter().map(|s| s.to_string()).collect(),
            output: outputs.iter().map(|s| s.to_string()).collect(),
            name: name.into(),
            op_type: op_type.into(),
            attribute,
            doc_string: String::new(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hamilton_matrix_computes_the_layer_of_the_frozen_policy() {
        // one 8 → 12 layer of distinct weights: every block and sign shows
        let mut file = PolicyFile::zeros("test", "0", 8, 12, &[]);
        let layer = &mut file.layers[0];
        let mut v = 0.0f32;
        for m in [&mut layer.r, &mut layer.i, &mut layer.j, &mut layer.k] {
            for w in m.iter_mut().flatten() {
                v += 0.0137;
                *w = (v * 7.0).sin();
            }
        }
        layer.bias = (0..12).map(|o| 0.01 * o as f32).collect();
        let w = hamilton_matrix(layer);
        let bias = layer.bias.clone();
        let mut policy = QnnPolicy::from_file(file, "test");
        let x: Vec<f32> = (0..8).map(|n| (n as f32 * 0.61).cos()).collect();
        let y: Vec<f32> = (0..12)
            .map(|o| (0..8).map(|n| x[n] * w[n * 12 + o]).sum::<f32>() + bias[o])
            .map(f32::tanh)
            .collect();
        let expected = policy.forward_blocked(&x);
        for (a, b) in y.iter().zip(expected) {
            assert!((a - b).abs() < 1e-6, "{y:?} vs {expected:?}");
        }
    }
}
