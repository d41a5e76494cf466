//! `QnnPolicy`: a frozen quaternion MLP in plain Rust. Each layer evaluates the Hamilton
//! product `y_o = Σ_a w_{a,o} ⊗ x_a + b` directly on the four component matrices (no expanded
//! weight), in f32, into preallocated buffers: no allocation per action.
use std::path::Path;

use super::file::{PolicyError, PolicyFile};
use crate::controllers::{Controller, PlantView};
use crate::env::{Env, HalfCarEnv};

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
        let norm = file.obs_norm.as_ref().map(|n| {
            n.mean
                .iter()
                .zip(&n.var)
                .map(|(m, v)| (*m as f32, (1.0 / (v + 1e-8).sqrt()) as f32))
                .collect()
        });
        Self {
            name: name.into(),
            layers,
            norm,
            a: vec![0.0; width],
            b: vec![0.0; width],
            file,
        }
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
    pub fn load_for(path: &Path, env: &HalfCarEnv) -> Result<Self, PolicyError> {
        let p = Self::load(path)?;
        let (obs, act) = (env.observation_space().dim(), env.action_space().dim());
        let layout_differs =
            !p.file.observation.is_empty() && p.file.observation != env.observation_names();
        if p.file.obs_dim != obs || p.file.act_dim != act || layout_differs {
            return Err(PolicyError::EnvMismatch {
                path: path.to_path_buf(),
                policy_env: p.file.env_id.clone(),
                policy_obs: p.file.obs_dim,
                policy_act: p.file.act_dim,
                env: env.config().id.clone(),
                env_obs: obs,
                env_act: act,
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

    /// The raw network output (blocked, after the final tanh) for a blocked input; for parity
    /// tests against the training side.
    pub fn forward_blocked(&mut self, x: &[f32]) -> &[f32] {
        let n = self.layers[0].n_in * 4;
        self.a[..n].copy_from_slice(&x[..n]);
        let width = self.run();
        &self.b[..width]
    }

    /// Runs the layers on `self.a` (blocked input) into `self.b`; returns the output width.
    #[inline]
    fn run(&mut self) -> usize {
        let last = self.layers.len() - 1;
        let mut width = 0;
        for (l, layer) in self.layers.iter().enumerate() {
            let n_in = layer.n_in * 4;
            width = layer.n_out * 4;
            layer.forward(&self.a[..n_in], &mut self.b[..width]);
            for v in &mut self.b[..width] {
                *v = fast_tanh(*v);
            }
            if l < last {
                std::mem::swap(&mut self.a, &mut self.b);
            }
        }
        width
    }
}

impl Controller for QnnPolicy {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn reset(&mut self) {}
    fn act(&mut self, obs: &[f32], _plant: &PlantView, action: &mut [f32]) {
        // normalise, then reorder quaternion groups [q0 | q1 | …] to component blocks
        let groups = self.file.obs_dim / 4;
        for g in 0..groups {
            for c in 0..4 {
                let mut v = obs[4 * g + c];
                if let Some(norm) = &self.norm {
                    let (m, s) = norm[4 * g + c];
                    v = ((v - m) * s).clamp(-10.0, 10.0);
                }
                self.a[c * groups + g] = v;
            }
        }
        self.run();
        let f = &self.file;
        for i in 0..f.act_dim {
            action[i] = (self.b[i] * f.action_scale[i] + f.action_bias[i]).clamp(-1.0, 1.0);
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
