//! `QnnPolicy`: a frozen quaternion MLP in plain Rust. Each layer evaluates the Hamilton
//! product `y_o = Σ_a w_{a,o} ⊗ x_a + b` directly on the four component matrices (no expanded
//! weight), in f32, into preallocated buffers: no allocation per action.
use std::path::Path;

use super::file::{NormalizerFile, PolicyFile};
use super::symmetry::symmetrize;
use super::PolicyError;
use crate::controller::{Controller, PlantView};
use crate::env::{Env, SuspensionEnv};

/// One layer, component matrices row-major `[n_in][n_out]` (quaternion units).
#[derive(Clone, Debug)]
struct Layer {
    n_in: usize,
    n_out: usize,
    r: Vec<f32>,
    i: Vec<f32>,
    j: Vec<f32>,
    k: Vec<f32>,
    /// Blocked bias `[b_r | b_i | b_j | b_k]`, length `4 n_out`.
    bias: Vec<f32>,
}

impl Layer {
    /// `out = W x + b` for blocked `x` (length `4 n_in`) into blocked `out` (`4 n_out`).
    #[inline]
    fn forward(&self, x: &[f32], out: &mut [f32]) {
        let (ni, no) = (self.n_in, self.n_out);
        out[..4 * no].copy_from_slice(&self.bias);
        let (yr, rest) = out[..4 * no].split_at_mut(no);
        let (yi, rest) = rest.split_at_mut(no);
        let (yj, yk) = rest.split_at_mut(no);
        for a in 0..ni {
            let (xr, xi, xj, xk) = (x[a], x[ni + a], x[2 * ni + a], x[3 * ni + a]);
            let row = a * no..(a + 1) * no;
            let (r, i, j, k) = (
                &self.r[row.clone()],
                &self.i[row.clone()],
                &self.j[row.clone()],
                &self.k[row],
            );
            for o in 0..no {
                yr[o] += xr * r[o] - xi * i[o] - xj * j[o] - xk * k[o];
                yi[o] += xr * i[o] + xi * r[o] - xj * k[o] + xk * j[o];
                yj[o] += xr * j[o] + xi * k[o] + xj * r[o] - xk * i[o];
                yk[o] += xr * k[o] - xi * j[o] + xj * i[o] + xk * r[o];
            }
        }
    }
}

/// A frozen quaternion policy.
#[derive(Clone, Debug)]
pub struct QnnPolicy {
    name: String,
    file: PolicyFile,
    layers: Vec<Layer>,
    /// `(mean, 1/√(var + 1e-8))` per observation entry.
    norm: Option<Vec<(f32, f32)>>,
    a: Vec<f32>,
    b: Vec<f32>,
    /// Normalised observation, its mirror image and the first network output (mirror
    /// symmetry).
    x: Vec<f32>,
    x_mirror: Vec<f32>,
    y: Vec<f32>,
    /// The mean action at the rest observation, subtracted from every action (zero without
    /// one).
    y_rest: Vec<f32>,
}

impl QnnPolicy {
    /// A policy from a validated file; `name` appears in reports.
    pub fn from_file(file: PolicyFile, name: impl Into<String>) -> Self {
        let layers: Vec<Layer> = file
            .layers
            .iter()
            .map(|l| {
                let flat = |m: &Vec<Vec<f32>>| m.iter().flatten().copied().collect::<Vec<f32>>();
                Layer {
                    n_in: l.d_input / 4,
                    n_out: l.d_output / 4,
                    r: flat(&l.r),
                    i: flat(&l.i),
                    j: flat(&l.j),
                    k: flat(&l.k),
                    bias: l.bias.clone(),
                }
            })
            .collect();
        let width = file
            .layers
            .iter()
            .map(|l| l.d_input.max(l.d_output))
            .max()
            .unwrap_or(4);
        let norm = file.obs_norm.as_ref().map(NormalizerFile::mean_inv_std);
        let mut p = Self {
            name: name.into(),
            layers,
            norm,
            a: vec![0.0; width],
            b: vec![0.0; width],
            x: vec![0.0; file.obs_dim],
            x_mirror: vec![0.0; file.obs_dim],
            y: vec![0.0; file.act_dim],
            y_rest: vec![0.0; file.act_dim],
            file,
        };
        if let Some(rest) = p.file.rest_observation.clone() {
            p.mean_action(&rest);
            p.y_rest.copy_from_slice(&p.y);
        }
        p
    }

    /// Loads `path` (`name` = `policy:<file stem>`).
    pub fn load(path: &Path) -> Result<Self, PolicyError> {
        let file = PolicyFile::load(path)?;
        let stem = path
            .file_stem()
            .map_or("policy".into(), |s| s.to_string_lossy().to_string());
        Ok(Self::from_file(file, format!("policy:{stem}")))
    }

    /// Loads `path` and checks it fits `env`: the same observation layout (entry names, when
    /// the file records them) and sizes, and the same number of actions.
    pub fn load_for(path: &Path, env: &SuspensionEnv) -> Result<Self, PolicyError> {
        let p = Self::load(path)?;
        let (obs, act) = (env.observation_space().dim(), env.action_space().dim());
        let names = env.observation_names();
        let entry = (!p.file.observation.is_empty())
            .then(|| {
                p.file
                    .observation
                    .iter()
                    .zip(names)
                    .position(|(a, b)| a != b)
            })
            .flatten();
        let difference = if p.file.obs_dim != obs {
            Some(format!("obs {} against {obs}", p.file.obs_dim))
        } else if p.file.act_dim != act {
            Some(format!("actions {} against {act}", p.file.act_dim))
        } else {
            entry.map(|i| {
                format!(
                    "observation entry {i} is {:?} in the policy, {:?} here",
                    p.file.observation[i], names[i]
                )
            })
        };
        if let Some(difference) = difference {
            return Err(PolicyError::EnvMismatch {
                path: path.to_path_buf(),
                policy_env: p.file.env_id.clone(),
                env: env.config().id.clone(),
                difference,
            });
        }
        Ok(p)
    }

    /// Renames it (the name appears in reports).
    pub fn set_name(&mut self, name: impl Into<String>) {
        self.name = name.into();
    }

    /// The file it was built from.
    pub fn file(&self) -> &PolicyFile {
        &self.file
    }

    /// The mean action at the rest observation (network output, mirror-symmetric when the
    /// file has a mirror, before the action scaling), subtracted from every action; zeros
    /// without a rest observation.
    pub fn rest_action(&self) -> &[f32] {
        &self.y_rest
    }

    /// The raw network output (blocked, after the final tanh) for a blocked input; for parity
    /// tests against the training side.
    pub fn forward_blocked(&mut self, x: &[f32]) -> &[f32] {
        let n = self.layers[0].n_in * 4;
        self.a[..n].copy_from_slice(&x[..n]);
        let width = run(&self.layers, &mut self.a, &mut self.b);
        &self.b[..width]
    }
}

impl Controller for QnnPolicy {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn reset(&mut self) {}
    fn act(&mut self, obs: &[f32], _plant: &PlantView, action: &mut [f32]) {
        self.mean_action(obs);
        let f = &self.file;
        for i in 0..f.act_dim {
            let y = self.y[i] - self.y_rest[i];
            action[i] = (y * f.action_scale[i] + f.action_bias[i]).clamp(-1.0, 1.0);
        }
    }
}

impl QnnPolicy {
    /// The network's mean output for `obs` into `self.y` (normalised; mirror-symmetric when
    /// the file has a mirror), before the rest offset and the action scaling.
    fn mean_action(&mut self, obs: &[f32]) {
        let n = self.file.obs_dim;
        for (i, x) in self.x.iter_mut().enumerate() {
            *x = obs[i];
            if let Some(norm) = &self.norm {
                let (m, s) = norm[i];
                *x = ((*x - m) * s).clamp(-NormalizerFile::CLIP, NormalizerFile::CLIP);
            }
        }
        block(&self.x, &mut self.a[..n]);
        run(&self.layers, &mut self.a, &mut self.b);
        let act_dim = self.file.act_dim;
        self.y.copy_from_slice(&self.b[..act_dim]);
        if let Some(m) = &self.file.mirror {
            // ½ (μ(x) + P_a μ(P_o x)): the mirrored observation gets the mirrored action
            m.observation.apply(&self.x, &mut self.x_mirror);
            block(&self.x_mirror, &mut self.a[..n]);
            run(&self.layers, &mut self.a, &mut self.b);
            symmetrize(&m.action, &mut self.y, &self.b);
        }
    }
}

/// Runs `layers` on `a` (blocked input) into `b` (ping-ponging the two); returns the output
/// width.
#[inline]
fn run(layers: &[Layer], a: &mut Vec<f32>, b: &mut Vec<f32>) -> usize {
    let last = layers.len() - 1;
    let mut width = 0;
    for (l, layer) in layers.iter().enumerate() {
        let n_in = layer.n_in * 4;
        width = layer.n_out * 4;
        layer.forward(&a[..n_in], &mut b[..width]);
        for v in &mut b[..width] {
            *v = fast_tanh(*v);
        }
        if l < last {
            std::mem::swap(a, b);
        }
    }
    width
}

/// Reorders quaternion groups `[q0 | q1 | …]` of `x` into component blocks `[r | i | j | k]`.
#[inline]
fn block(x: &[f32], out: &mut [f32]) {
    let groups = x.len() / 4;
    for g in 0..groups {
        for c in 0..4 {
            out[c * groups + g] = x[4 * g + c];
        }
    }
}

/// `tanh(x) = 1 − 2/(e^{2x} + 1)`, via `exp` (≈ 3× faster than libm's `tanhf` here); absolute
/// error below 1e-7 in f32, and exactly ±1 in the saturated tails.
#[inline]
fn fast_tanh(x: f32) -> f32 {
    let x = x.clamp(-15.0, 15.0);
    1.0 - 2.0 / ((2.0 * x).exp() + 1.0)
}
