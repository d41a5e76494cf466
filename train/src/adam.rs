//! Adam (Kingma & Ba 2015) on a burn module's parameters, keyed by their module path
//! (`actor.layers.0.r`), with global-norm gradient clipping.
//!
//! burn's optimisers clip per tensor and key their state by random parameter ids; PPO wants
//! the global norm over all parameters (`‖g‖₂ ≤ max_norm`, every tensor scaled by one factor)
//! and a state that a checkpoint restores bit for bit and that names what it belongs to, so the
//! update is written out here, in `f32` on the host, parameter by parameter:
//!
//! ```text
//! m ← β1 m + (1 − β1) g,   v ← β2 v + (1 − β2) g²,   t ← t + 1
//! θ ← θ − lr · (m / (1 − β1ᵗ)) / (√(v / (1 − β2ᵗ)) + ε)
//! ```
use std::collections::BTreeMap;

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::tensor::{Gradients, Tensor, TensorData};
use serde::{Deserialize, Serialize};

/// The moments of one parameter tensor (row-major, its shape flattened).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    /// First moments.
    pub m: Vec<f32>,
    /// Second moments.
    pub v: Vec<f32>,
}

/// Adam's moments, per parameter path, and its step count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Adam {
    /// First-moment decay.
    pub beta1: f32,
    /// Second-moment decay.
    pub beta2: f32,
    /// Denominator guard.
    pub eps: f32,
    /// Steps taken.
    pub t: u64,
    /// Moments by parameter path (absent until the parameter's first step: zeros).
    pub moments: BTreeMap<String, Moments>,
}

/// A tensor's values, row-major.
pub fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().try_into_vec::<f32>().unwrap_or_default()
}

/// The path of every float parameter of `module` and its size, in visiting order.
pub fn parameter_paths<M: Module>(module: &M) -> Vec<(String, usize)> {
    struct Paths {
        path: Vec<String>,
        out: Vec<(String, usize)>,
    }
    impl ModuleVisitor for Paths {
        fn enter_module(&mut self, name: &str, _: &str) {
            self.path.push(name.into());
        }
        fn exit_module(&mut self, _: &str, _: &str) {
            self.path.pop();
        }
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            let n = param.val().dims().iter().product();
            self.out.push((self.path.join("."), n));
        }
    }
    let mut v = Paths {
        path: Vec::new(),
        out: Vec::new(),
    };
    module.visit(&mut v);
    v.out
}

/// Every float parameter's values, concatenated in visiting order (for comparisons in tests
/// and reports).
pub fn parameter_values<M: Module>(module: &M) -> Vec<f32> {
    struct Read(Vec<f32>);
    impl ModuleVisitor for Read {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            let n: usize = param.val().dims().iter().product();
            self.0.extend(values(param.val().reshape([n])));
        }
    }
    let mut r = Read(Vec::new());
    module.visit(&mut r);
    r.0
}

/// Every float parameter's gradient, concatenated in visiting order (zeros where it took no
/// part in the loss).
pub fn gradient_values<M: Module>(module: &M, grads: &Gradients) -> Vec<f32> {
    let order = parameter_paths(module);
    let mut by_path = gradients(module, grads);
    order
        .iter()
        .flat_map(|(p, _)| by_path.remove(p).unwrap_or_default())
        .collect()
}

/// Every float parameter's gradient by path (zeros where it took no part in the loss).
fn gradients<M: Module>(module: &M, grads: &Gradients) -> BTreeMap<String, Vec<f32>> {
    struct Collect<'a> {
        grads: &'a Gradients,
        path: Vec<String>,
        out: BTreeMap<String, Vec<f32>>,
    }
    impl ModuleVisitor for Collect<'_> {
        fn enter_module(&mut self, name: &str, _: &str) {
            self.path.push(name.into());
        }
        fn exit_module(&mut self, _: &str, _: &str) {
            self.path.pop();
        }
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            let n: usize = param.val().dims().iter().product();
            let g = match param.grad(self.grads) {
                Some(g) => values(g.reshape([n])),
                None => vec![0.0; n],
            };
            self.out.insert(self.path.join("."), g);
        }
    }
    let mut c = Collect {
        grads,
        path: Vec::new(),
        out: BTreeMap::new(),
    };
    module.visit(&mut c);
    c.out
}

/// Writes the updated values into each parameter (same id, same device, gradient tracking
/// as before).
struct Update<'a> {
    adam: &'a mut Adam,
    grads: BTreeMap<String, Vec<f32>>,
    path: Vec<String>,
    lr: f32,
}

impl ModuleMapper for Update<'_> {
    fn enter_module(&mut self, name: &str, _: &str) {
        self.path.push(name.into());
    }
    fn exit_module(&mut self, _: &str, _: &str) {
        self.path.pop();
    }
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let key = self.path.join(".");
        let Some(g) = self.grads.remove(&key) else {
            return param;
        };
        let (id, tensor, mapper) = param.consume();
        let (shape, device, tracked) = (tensor.shape(), tensor.device(), tensor.is_require_grad());
        let mut theta = values(tensor);
        self.adam.update(&key, &mut theta, &g, self.lr);
        let mut next = Tensor::<D>::from_data(TensorData::new(theta, shape), &device);
        if tracked {
            next = next.require_grad();
        }
        Param::from_mapped_value(id, next, mapper)
    }
}

impl Adam {
    /// No moments yet, β = (0.9, 0.999), ε = 1e-5 (as CleanRL's PPO).
    pub fn new() -> Self {
        Self {
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-5,
            t: 0,
            moments: BTreeMap::new(),
        }
    }

    /// One step of `module` along the gradients `grads` of a loss at learning rate `lr`, after
    /// scaling all gradients by one factor so that their global L2 norm is at most `max_norm`;
    /// returns the module and the norm before clipping.
    pub fn step<M: Module>(
        &mut self,
        module: M,
        grads: &Gradients,
        lr: f32,
        max_norm: f32,
    ) -> (M, f32) {
        let mut g = gradients(&module, grads);
        let norm = g
            .values()
            .flatten()
            .map(|x| f64::from(*x).powi(2))
            .sum::<f64>()
            .sqrt() as f32;
        if norm > max_norm && norm > 0.0 {
            let s = max_norm / norm;
            g.values_mut().flatten().for_each(|x| *x *= s);
        }
        self.t += 1;
        let mut update = Update {
            adam: self,
            grads: g,
            path: Vec::new(),
            lr,
        };
        (module.map(&mut update), norm)
    }

    /// Adam's update of the parameter `key` with values `theta` along gradient `g` (step `t`
    /// already counted).
    fn update(&mut self, key: &str, theta: &mut [f32], g: &[f32], lr: f32) {
        let (b1, b2, eps) = (self.beta1, self.beta2, self.eps);
        let c1 = 1.0 - b1.powi(self.t as i32);
        let c2 = 1.0 - b2.powi(self.t as i32);
        let n = theta.len();
        let mo = self
            .moments
            .entry(key.to_string())
            .or_insert_with(|| Moments {
                m: vec![0.0; n],
                v: vec![0.0; n],
            });
        for (((p, g), m), v) in theta.iter_mut().zip(g).zip(&mut mo.m).zip(&mut mo.v) {
            *m = b1 * *m + (1.0 - b1) * g;
            *v = b2 * *v + (1.0 - b2) * g * g;
            *p -= lr * (*m / c1) / ((*v / c2).sqrt() + eps);
        }
    }

    /// Checks that the moments fit `module` (every key one of its parameter paths, of its
    /// size); the error names the first that does not.
    pub fn check_fits<M: Module>(&self, module: &M) -> Result<(), String> {
        let paths: BTreeMap<String, usize> = parameter_paths(module).into_iter().collect();
        for (key, mo) in &self.moments {
            match paths.get(key) {
                None => {
                    return Err(format!(
                        "moments for {key:?}, which the model does not have"
                    ))
                }
                Some(&n) if mo.m.len() != n || mo.v.len() != n => {
                    return Err(format!(
                        "moments of {key:?} hold {} / {} values, the parameter {n}",
                        mo.m.len(),
                        mo.v.len()
                    ))
                }
                Some(_) => {}
            }
        }
        Ok(())
    }
}

impl Default for Adam {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::Device;

    #[derive(Module, Debug)]
    struct Two {
        a: Param<Tensor<1>>,
        b: Param<Tensor<1>>,
    }

    fn two(a: [f32; 2], b: [f32; 1], device: &Device) -> Two {
        let p = |v: &[f32]| {
            Param::from_tensor(Tensor::from_data(
                TensorData::new(v.to_vec(), [v.len()]),
                device,
            ))
        };
        Two { a: p(&a), b: p(&b) }
    }

    /// Gradients of `Σ c_a · a + Σ c_b · b` (so ∂/∂a = c_a, ∂/∂b = c_b).
    fn grads(m: &Two, ca: [f32; 2], cb: [f32; 1], device: &Device) -> Gradients {
        let t = |v: &[f32]| Tensor::<1>::from_data(TensorData::new(v.to_vec(), [v.len()]), device);
        let loss = (m.a.val() * t(&ca)).sum() + (m.b.val() * t(&cb)).sum();
        loss.backward()
    }

    #[test]
    fn first_step_moves_each_parameter_by_the_learning_rate_keyed_by_path() {
        // bias-corrected m/√v = sign(g) on step 1, so |Δθ| = lr (up to ε)
        let d = Device::flex().autodiff();
        let m = two([1.0, 2.0], [3.0], &d);
        let g = grads(&m, [0.5, -2.0], [1e-3], &d);
        let mut adam = Adam::new();
        let (m, _) = adam.step(m, &g, 0.1, 1e9);
        let got = [values(m.a.val()), values(m.b.val())].concat();
        for (got, want) in got.iter().zip([0.9, 2.1, 2.9]) {
            assert!((got - want).abs() < 1e-3, "{got} vs {want}");
        }
        assert_eq!(adam.moments.keys().collect::<Vec<_>>(), ["a", "b"]);
        assert!(adam.check_fits(&m).is_ok());
        // and the updated parameters still take gradients
        let g = grads(&m, [1.0, 1.0], [1.0], &d);
        assert!(m.a.grad(&g).is_some());
    }

    #[test]
    fn clipping_scales_the_whole_gradient_by_one_factor() {
        let d = Device::flex().autodiff();
        let m = two([0.0, 0.0], [0.0], &d);
        let g = grads(&m, [3.0, 0.0], [4.0], &d);
        let mut adam = Adam::new();
        let (_, norm) = adam.step(m, &g, 0.1, 1.0);
        assert_eq!(norm, 5.0);
        // m after one step is (1 − β1) × the clipped gradient (0.6, 0, 0.8)
        let m_a = &adam.moments["a"].m;
        assert!(
            (m_a[0] - 0.1 * 0.6).abs() < 1e-7 && (adam.moments["b"].m[0] - 0.1 * 0.8).abs() < 1e-7
        );
    }

    #[test]
    fn moments_that_do_not_fit_are_named() {
        let d = Device::flex();
        let m = two([0.0, 0.0], [0.0], &d);
        let mut adam = Adam::new();
        adam.moments.insert(
            "a".into(),
            Moments {
                m: vec![0.0; 3],
                v: vec![0.0; 3],
            },
        );
        assert!(adam.check_fits(&m).unwrap_err().contains("\"a\""));
        adam.moments.clear();
        adam.moments.insert(
            "critic.x".into(),
            Moments {
                m: vec![],
                v: vec![],
            },
        );
        assert!(adam.check_fits(&m).unwrap_err().contains("critic.x"));
    }
}
