//! The ONNX export of a frozen policy: the bytes decode back into the model, the graph is
//! well formed (opset, IR version, dynamic batch, every tensor defined before it is used,
//! unique names, provenance), and a reference evaluator of its nodes and initializers gives
//! `QnnPolicy`'s actions to 1e-5 on 1000 observations, for the shipped mirror-symmetric,
//! zero-at-rest policy and for random policies of other layouts.
use std::collections::{HashMap, HashSet};
use std::path::Path;

use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::env::{make, Env};
use hisrl_envs::policy::onnx::proto::{ModelProto, TensorProto, FLOAT, INT64};
use hisrl_envs::policy::{
    initial_layers, ForceOutput, InitScheme, NormalizerFile, OnnxPolicy, PolicyFile, QnnPolicy,
    ACTION, BATCH, FORCE, IR_VERSION, OBS, OPSET,
};
use prost::Message;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn shipped() -> QnnPolicy {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../checkpoints/ppo-default/policy.json");
    QnnPolicy::load(&path).expect("the shipped policy loads")
}

/// A random policy of env `id` (hidden widths `hidden`, actions `act_dim`) with a random
/// normaliser and action scaling; mirror-symmetric and zero at rest when `mirror`.
fn random_policy(id: &str, act_dim: usize, hidden: &[usize], mirror: bool, seed: u64) -> QnnPolicy {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let env = make(id, &[]).ok();
    let d = env.as_ref().map_or(8, |e| e.observation_space().dim());
    let mut widths = vec![d];
    widths.extend_from_slice(hidden);
    widths.push(act_dim.div_ceil(4) * 4);
    let mut file = PolicyFile::zeros(id, "0", d, act_dim, &[]);
    // the output gain of 1 (not the trainers' 0.01) so the outputs reach the clip
    file.layers = initial_layers(&widths, seed, InitScheme::Glorot, 1.0);
    for layer in &mut file.layers {
        for b in &mut layer.bias {
            *b = rng.random_range(-0.3..0.3);
        }
    }
    let mut mean: Vec<f64> = (0..d).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut var: Vec<f64> = (0..d).map(|_| rng.random_range(0.01..4.0)).collect();
    file.action_scale = vec![rng.random_range(0.5..1.5); act_dim];
    file.action_bias = (0..act_dim).map(|_| rng.random_range(-0.2..0.2)).collect();
    if let Some(env) = &env {
        file.env = Some(env.pinned(&[]));
        file.observation = env.observation_names().to_vec();
        if mirror {
            let m = env.mirror().expect("a mirror");
            m.observation.symmetrize(&mut mean, &mut var);
            // the mirror swaps the two forces: equal offsets are symmetric
            file.action_bias = vec![file.action_bias[0]; act_dim];
            file.mirror = Some(m);
            file.rest_observation = Some(env.rest_observation().expect("a rest observation"));
        }
    }
    file.obs_norm = Some(NormalizerFile { mean, var });
    file.validate(Path::new("random")).expect("a valid policy");
    QnnPolicy::from_file(file, "random")
}

/// 1000 observations around the normaliser's mean, some far enough out to be clipped, and
/// the rest observation when there is one.
fn observations(policy: &QnnPolicy, seed: u64) -> Vec<Vec<f32>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let file = policy.file();
    let terms = file.obs_norm.as_ref().map(|n| n.mean_inv_std());
    let mut rows: Vec<Vec<f32>> = (0..1000)
        .map(|_| {
            (0..file.obs_dim)
                .map(|i| {
                    let z: f32 = rng.random_range(-14.0..14.0);
                    terms.as_ref().map_or(z, |t| t[i].0 + z / t[i].1)
                })
                .collect()
        })
        .collect();
    if let Some(rest) = &file.rest_observation {
        rows[0] = rest.clone();
    }
    rows
}

/// A tensor of the evaluator: a shape and row-major values (int64 indices as f32-free `ints`).
#[derive(Clone, Debug)]
struct Value {
    shape: Vec<usize>,
    data: Vec<f32>,
    ints: Vec<i64>,
}

impl Value {
    fn floats(shape: Vec<usize>, data: Vec<f32>) -> Self {
        assert_eq!(shape.iter().product::<usize>(), data.len());
        Self {
            shape,
            data,
            ints: Vec::new(),
        }
    }

    fn of(t: &TensorProto) -> Self {
        let shape: Vec<usize> = t.dims.iter().map(|&n| n as usize).collect();
        match t.data_type {
            FLOAT => Self::floats(shape, t.float_data.clone()),
            INT64 => Self {
                shape,
                data: Vec::new(),
                ints: t.int64_data.clone(),
            },
            other => panic!("initializer {} has data type {other}", t.name),
        }
    }

    fn scalar(&self) -> f32 {
        assert!(self.shape.is_empty(), "a scalar, got {:?}", self.shape);
        self.data[0]
    }

    /// `[rows, cols]` of a matrix.
    fn dims2(&self) -> (usize, usize) {
        assert_eq!(self.shape.len(), 2, "a matrix, got {:?}", self.shape);
        (self.shape[0], self.shape[1])
    }

    /// `self ⊙ other` with numpy broadcasting of a `[cols]` vector or a scalar over rows.
    fn zip(&self, other: &Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let cols = *self.shape.last().unwrap_or(&1);
        let data = self
            .data
            .iter()
            .enumerate()
            .map(|(n, &a)| {
                let b = match other.shape.len() {
                    0 => other.data[0],
                    1 => other.data[n % cols],
                    _ => {
                        assert_eq!(other.shape, self.shape);
                        other.data[n]
                    }
                };
                f(a, b)
            })
            .collect();
        Self::floats(self.shape.clone(), data)
    }

    fn matmul(&self, w: &Self) -> Self {
        let ((n, k), (k2, m)) = (self.dims2(), w.dims2());
        assert_eq!(k, k2);
        let mut out = vec![0.0f32; n * m];
        for r in 0..n {
            for c in 0..m {
                out[r * m + c] = (0..k)
                    .map(|i| self.data[r * k + i] * w.data[i * m + c])
                    .sum();
            }
        }
        Self::floats(vec![n, m], out)
    }

    fn map(&self, f: impl Fn(f32) -> f32) -> Self {
        Self::floats(
            self.shape.clone(),
            self.data.iter().map(|&v| f(v)).collect(),
        )
    }
}

fn axis(node: &hisrl_envs::policy::onnx::proto::NodeProto) -> i64 {
    let a = node.attribute.iter().find(|a| a.name == "axis");
    a.and_then(|a| a.i)
        .unwrap_or_else(|| panic!("{} has no axis", node.name))
}

/// Runs `model` on the observation rows `obs`: every node in order, on 2-D float tensors.
fn evaluate(model: &ModelProto, obs: &[Vec<f32>]) -> HashMap<String, Value> {
    let graph = model.graph.as_ref().expect("a graph");
    let d = obs[0].len();
    let mut env: HashMap<String, Value> = graph
        .initializer
        .iter()
        .map(|t| (t.name.clone(), Value::of(t)))
        .collect();
    env.insert(OBS.into(), Value::floats(vec![obs.len(), d], obs.concat()));
    for node in &graph.node {
        let input = |i: usize| env[&node.input[i]].clone();
        let outputs: Vec<Value> = match node.op_type.as_str() {
            "Sub" => vec![input(0).zip(&input(1), |a, b| a - b)],
            "Mul" => vec![input(0).zip(&input(1), |a, b| a * b)],
            "Add" => vec![input(0).zip(&input(1), |a, b| a + b)],
            "Clip" => {
                let (lo, hi) = (input(1).scalar(), input(2).scalar());
                vec![input(0).map(|v| v.clamp(lo, hi))]
            }
            "Tanh" => vec![input(0).map(f32::tanh)],
            "MatMul" => vec![input(0).matmul(&input(1))],
            "Gemm" => vec![input(0).matmul(&input(1)).zip(&input(2), |a, b| a + b)],
            "Gather" => {
                assert_eq!(axis(node), 1);
                let (x, idx) = (input(0), input(1));
                let (n, k) = x.dims2();
                let data = (0..n)
                    .flat_map(|r| idx.ints.iter().map(move |&i| (r, i as usize)))
                    .map(|(r, i)| x.data[r * k + i])
                    .collect();
                vec![Value::floats(vec![n, idx.ints.len()], data)]
            }
            "Concat" => {
                assert_eq!(axis(node), 0);
                let (a, b) = (input(0), input(1));
                assert_eq!(a.dims2().1, b.dims2().1);
                let rows = a.shape[0] + b.shape[0];
                vec![Value::floats(
                    vec![rows, a.shape[1]],
                    [a.data, b.data].concat(),
                )]
            }
            "Split" => {
                assert_eq!(axis(node), 0);
                assert_eq!(node.input.len(), 1, "equal parts");
                let x = input(0);
                let (n, k) = x.dims2();
                let parts = node.output.len();
                assert_eq!(n % parts, 0);
                x.data
                    .chunks(n / parts * k)
                    .map(|c| Value::floats(vec![n / parts, k], c.to_vec()))
                    .collect()
            }
            "Slice" => {
                let (x, starts, ends, axes) = (input(0), input(1), input(2), input(3));
                assert_eq!(axes.ints, [1]);
                let (n, k) = x.dims2();
                let (s, e) = (starts.ints[0] as usize, ends.ints[0] as usize);
                let data = (0..n).flat_map(|r| x.data[r * k + s..r * k + e].to_vec());
                vec![Value::floats(vec![n, e - s], data.collect())]
            }
            other => panic!(
                "node {} has op {other}, unknown to the evaluator",
                node.name
            ),
        };
        assert_eq!(outputs.len(), node.output.len(), "{}", node.name);
        for (name, v) in node.output.iter().zip(outputs) {
            assert!(
                env.insert(name.clone(), v).is_none(),
                "{name} defined twice"
            );
        }
    }
    env
}

/// The largest `|onnx − QnnPolicy|` over `obs`, of the actions and of the forces.
fn max_differences(policy: &mut QnnPolicy, onnx: &OnnxPolicy, obs: &[Vec<f32>]) -> (f32, f32) {
    let model = ModelProto::decode(onnx.to_bytes().as_slice()).expect("the bytes decode");
    let out = evaluate(&model, obs);
    let a = policy.file().act_dim;
    let action = &out[ACTION];
    assert_eq!(action.shape, [obs.len(), a]);
    let plant = PlantView {
        state: &[],
        road: hisrl_envs::corners::PerCorner::default(),
    };
    let (mut d_action, mut d_force) = (0.0f32, 0.0f32);
    let mut expected = vec![0.0f32; a];
    for (r, o) in obs.iter().enumerate() {
        policy.act(o, &plant, &mut expected);
        for (c, e) in expected.iter().enumerate() {
            let got = action.data[r * a + c];
            assert!((-1.0..=1.0).contains(&got));
            d_action = d_action.max((got - e).abs());
            if let Some(max_force) = onnx.force.max_force() {
                let f = out[FORCE].data[r * a + c];
                d_force = d_force.max((f - e * max_force as f32).abs());
            }
        }
    }
    assert_eq!(out.contains_key(FORCE), onnx.force.max_force().is_some());
    (d_action, d_force)
}

#[test]
fn the_graph_of_the_shipped_policy_acts_as_the_frozen_policy() {
    let mut policy = shipped();
    let onnx = OnnxPolicy::new(&policy);
    assert_eq!(onnx.force, ForceOutput::Pinned(2000.0));
    let obs = observations(&policy, 1);
    let (d_action, d_force) = max_differences(&mut policy, &onnx, &obs);
    assert!(d_action < 1e-5, "max |Δaction| {d_action}");
    assert!(d_force < 2000.0 * 1e-5, "max |Δforce| {d_force} N");
    // zero at rest: the rest observation's action is the network's rest offset taken off
    let out = evaluate(&onnx.model, &obs[..1]);
    assert!(
        out[ACTION].data.iter().all(|v| v.abs() < 1e-6),
        "{:?}",
        out[ACTION].data
    );
}

#[test]
fn random_policies_of_other_layouts_act_as_the_frozen_policy() {
    for (id, act_dim, hidden, mirror, force) in [
        ("Passive-Active-v0", 2, &[8, 12][..], true, Some(2000.0)),
        ("Passive-Active-v0", 2, &[16], false, Some(2000.0)),
        ("HisPaper-SemiActive-v0", 0, &[8], false, None),
        ("not-registered", 3, &[4, 8, 4], false, None),
    ] {
        let act_dim = if act_dim == 0 {
            make(id, &[]).unwrap().action_space().dim()
        } else {
            act_dim
        };
        let mut policy = random_policy(id, act_dim, hidden, mirror, 7);
        let onnx = OnnxPolicy::new(&policy);
        assert_eq!(onnx.force.max_force(), force, "{id}");
        let obs = observations(&policy, 2);
        let (d_action, d_force) = max_differences(&mut policy, &onnx, &obs);
        assert!(d_action < 1e-5, "{id}: max |Δaction| {d_action}");
        assert!(d_force < 2000.0 * 1e-5, "{id}: max |Δforce| {d_force} N");
        let spread = obs.iter().map(|o| {
            let mut a = vec![0.0; act_dim];
            policy.act(
                o,
                &PlantView {
                    state: &[],
                    road: hisrl_envs::corners::PerCorner::default(),
                },
                &mut a,
            );
            a[0]
        });
        let (lo, hi) = spread.fold((1.0f32, -1.0f32), |(lo, hi), v| (lo.min(v), hi.max(v)));
        assert!(hi - lo > 0.5, "{id}: the actions vary ({lo}..{hi})");
    }
}

#[test]
fn the_model_decodes_into_a_well_formed_graph_with_its_provenance() {
    let policy = shipped();
    let onnx = OnnxPolicy::new(&policy);
    let bytes = onnx.to_bytes();
    let model = ModelProto::decode(bytes.as_slice()).expect("the bytes decode");
    assert_eq!(model, onnx.model, "decoding gives back the model written");
    assert_eq!(model.ir_version, IR_VERSION);
    assert_eq!(model.opset_import.len(), 1);
    assert_eq!(
        (
            model.opset_import[0].domain.as_str(),
            model.opset_import[0].version
        ),
        ("", OPSET)
    );
    // docs/learning.md › ONNX export and the README quote them
    assert_eq!((IR_VERSION, OPSET), (8, 17));
    let graph = model.graph.as_ref().unwrap();

    // inputs and outputs: float32 [batch, n]
    let file = policy.file();
    let io: Vec<(String, Option<String>, Option<i64>)> = graph
        .input
        .iter()
        .chain(&graph.output)
        .map(|v| {
            let t = v.r#type.as_ref().unwrap().tensor_type.as_ref().unwrap();
            assert_eq!(t.elem_type, FLOAT, "{}", v.name);
            let dim = &t.shape.as_ref().unwrap().dim;
            assert_eq!(dim.len(), 2, "{}", v.name);
            assert_eq!(dim[0].dim_value, None);
            (v.name.clone(), dim[0].dim_param.clone(), dim[1].dim_value)
        })
        .collect();
    let batch = Some(BATCH.to_string());
    let (d, a) = (file.obs_dim as i64, file.act_dim as i64);
    assert_eq!(
        io,
        [
            (OBS.to_string(), batch.clone(), Some(d)),
            (ACTION.to_string(), batch.clone(), Some(a)),
            (FORCE.to_string(), batch, Some(a)),
        ]
    );

    // every node reads graph inputs, initializers or earlier outputs; names are unique
    let mut defined: HashSet<&str> = graph.initializer.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(
        defined.len(),
        graph.initializer.len(),
        "initializer names are unique"
    );
    defined.insert(OBS);
    let mut node_names = HashSet::new();
    for node in &graph.node {
        assert!(
            node_names.insert(node.name.as_str()),
            "node {} twice",
            node.name
        );
        for i in &node.input {
            assert!(
                defined.contains(i.as_str()),
                "{} reads {i} before it exists",
                node.name
            );
        }
        for o in &node.output {
            assert!(defined.insert(o.as_str()), "{o} is written twice");
        }
    }
    for o in &graph.output {
        assert!(
            defined.contains(o.name.as_str()),
            "output {} is never written",
            o.name
        );
    }
    for t in &graph.initializer {
        let n: i64 = t.dims.iter().product();
        assert_eq!(
            n as usize,
            t.float_data.len() + t.int64_data.len(),
            "{}",
            t.name
        );
    }

    // the structure the docs describe: normaliser, mirror, four-block weights, rest offset
    let ops: Vec<&str> = graph.node.iter().map(|n| n.op_type.as_str()).collect();
    let count = |op: &str| ops.iter().filter(|o| **o == op).count();
    assert_eq!(count("Gemm"), file.layers.len());
    assert_eq!(count("Tanh"), file.layers.len());
    assert_eq!(count("Split"), 1);
    for name in [
        "obs_mean",
        "obs_inv_std",
        "mirror/obs_matrix",
        "mirror/action_matrix",
        "block_order",
        "layer0/weight",
        "layer0/bias",
        "rest_action",
        "action_scale",
        "action_bias",
        "max_force",
    ] {
        assert!(defined.contains(name), "no initializer {name}");
    }
    let props: HashMap<&str, &str> = model
        .metadata_props
        .iter()
        .map(|p| (p.key.as_str(), p.value.as_str()))
        .collect();
    assert_eq!(props["env_id"], file.env_id);
    assert_eq!(props["env_config_hash"], file.env_config_hash);
    assert_eq!(props["algorithm"], "ppo");
    assert_eq!(props["action_mode"], "active");
    assert_eq!(props["max_force_n"], "2000");
    let names: Vec<String> = serde_json::from_str(props["obs_names"]).unwrap();
    assert_eq!(names, file.observation);
    assert!(
        props["zero_at_rest"].starts_with("true"),
        "{}",
        props["zero_at_rest"]
    );
}

#[test]
fn a_semi_active_or_unregistered_policy_has_no_force_output() {
    for (id, force) in [
        ("HisPaper-SemiActive-v0", ForceOutput::SemiActive),
        ("not-registered", ForceOutput::UnknownEnv),
        ("Passive-Active-v0", ForceOutput::Preset(2000.0)),
    ] {
        let file = PolicyFile::zeros(id, "0", 8, 2, &[]);
        assert_eq!(ForceOutput::of(&file), force, "{id}");
        let onnx = OnnxPolicy::new(&QnnPolicy::from_file(file, id));
        let outputs: Vec<&str> = onnx
            .model
            .graph
            .as_ref()
            .unwrap()
            .output
            .iter()
            .map(|o| o.name.as_str())
            .collect();
        let expected: &[&str] = if force.max_force().is_some() {
            &[ACTION, FORCE]
        } else {
            &[ACTION]
        };
        assert_eq!(outputs, expected, "{id}");
    }
}

#[test]
fn saving_writes_the_bytes_and_an_unwritable_path_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let onnx = OnnxPolicy::new(&shipped());
    let path = dir.path().join("policy.onnx");
    onnx.save(&path).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), onnx.to_bytes());
    let bad = dir.path().join("missing").join("policy.onnx");
    let e = onnx.save(&bad).unwrap_err();
    assert!(e.to_string().contains("missing"), "{e}");
    // a directory: the rename fails and no temporary file is left behind
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(sub.join("keep"), b"").unwrap();
    let e = onnx.save(&sub).unwrap_err();
    assert!(e.to_string().contains("cannot write"), "{e}");
    let mut left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    left.sort();
    assert_eq!(left, ["policy.onnx", "sub"]);
}
