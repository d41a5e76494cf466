//! Quaternion layers as one flat `f32` vector (per layer `r, i, j, k` row-major, then `bias`)
//! — the order the optimisers, checkpoints and gradients share — and a network's gradient in
//! that order.
use burn::module::Param;
use burn::tensor::{Gradients, Tensor};
use hisrl_envs::policy::LayerFile;

use crate::quaternion::QuaternionMlp;

/// Parameters of `layers`.
pub fn layers_len(layers: &[LayerFile]) -> usize {
    layers
        .iter()
        .map(|l| l.d_input * l.d_output / 4 + l.d_output)
        .sum()
}

/// Appends `layers`' parameters to `out`.
pub fn push_layers(layers: &[LayerFile], out: &mut Vec<f32>) {
    for l in layers {
        for m in [&l.r, &l.i, &l.j, &l.k] {
            out.extend(m.iter().flatten());
        }
        out.extend(&l.bias);
    }
}

/// Overwrites `layers` from the start of `flat`; returns the entries read.
pub fn read_layers(layers: &mut [LayerFile], flat: &[f32]) -> usize {
    let mut at = 0;
    for l in layers {
        for m in [&mut l.r, &mut l.i, &mut l.j, &mut l.k] {
            for row in m.iter_mut() {
                let n = row.len();
                row.copy_from_slice(&flat[at..at + n]);
                at += n;
            }
        }
        let n = l.bias.len();
        l.bias.copy_from_slice(&flat[at..at + n]);
        at += n;
    }
    at
}

/// Appends the gradient of `p` (zeros when it took no part in the loss).
pub fn push_grad<const D: usize>(p: &Param<Tensor<D>>, grads: &Gradients, out: &mut Vec<f32>) {
    let n: usize = p.val().dims().iter().product();
    match p.grad(grads) {
        Some(g) => out.extend(values(g.reshape([n]))),
        None => out.extend(std::iter::repeat_n(0.0, n)),
    }
}

/// Appends the gradient of every parameter of `m`, in the flat order.
pub fn push_mlp_grad(m: &QuaternionMlp, grads: &Gradients, out: &mut Vec<f32>) {
    for l in &m.layers {
        for p in [&l.r, &l.i, &l.j, &l.k] {
            push_grad(p, grads, out);
        }
        push_grad(&l.bias, grads, out);
    }
}

/// A tensor's values.
pub fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().try_into_vec::<f32>().unwrap_or_default()
}
