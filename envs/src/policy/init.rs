//! The quaternion weight initialisation of Parcollet et al. (2019): per quaternion weight a
//! modulus `χ₄ σ` (the norm of four standard normals times σ), a random unit pure axis and a
//! phase `U(−π, π)`; bias zero. Fans are in quaternion units: Glorot `σ = 1/√(2 (n_in + n_out))`,
//! He `σ = 1/√(2 n_in)`. Plain Rust, so the `untrained` baseline needs no burn; the trainer's
//! `QuaternionMlpConfig::init` starts from these layers.
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::{InitScheme, LayerFile};

/// The four component matrices `[r, i, j, k]`, each `[n_in][n_out]`, of a layer with `n_in`
/// input and `n_out` output quaternions, times `gain`; drawn weight by weight (input-major)
/// from `rng`: seven normals (modulus, axis), then the phase.
pub fn parcollet(
    rng: &mut ChaCha8Rng,
    n_in: usize,
    n_out: usize,
    scheme: InitScheme,
    gain: f32,
) -> [Vec<Vec<f32>>; 4] {
    let sigma = match scheme {
        InitScheme::Glorot => 1.0 / (2.0 * (n_in + n_out) as f64).sqrt(),
        InitScheme::He => 1.0 / (2.0 * n_in as f64).sqrt(),
    };
    // input-major: weight (a, o) is draw a·n_out + o
    let draws: Vec<[f32; 4]> = (0..n_in * n_out)
        .map(|_| {
            let n: [f64; 7] = std::array::from_fn(|_| StandardNormal.sample(rng));
            let modulus = sigma * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2] + n[3] * n[3]).sqrt();
            let norm = (n[4] * n[4] + n[5] * n[5] + n[6] * n[6]).sqrt().max(1e-12);
            let theta = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            let (c, s) = (theta.cos(), theta.sin());
            let axis = |q: usize| (modulus * s * n[4 + q] / norm) as f32 * gain;
            [(modulus * c) as f32 * gain, axis(0), axis(1), axis(2)]
        })
        .collect();
    std::array::from_fn(|c| {
        draws
            .chunks(n_out.max(1))
            .take(n_in)
            .map(|row| row.iter().map(|q| q[c]).collect())
            .collect()
    })
}

/// The layers of a quaternion MLP of widths `widths` (input, hidden…, output; multiples of 4)
/// at its Parcollet initialisation: every layer drawn in turn from one ChaCha8 stream of
/// `seed`, the last scaled by `output_gain`, biases zero.
pub fn initial_layers(
    widths: &[usize],
    seed: u64,
    scheme: InitScheme,
    output_gain: f32,
) -> Vec<LayerFile> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let last = widths.len().saturating_sub(2);
    widths
        .windows(2)
        .enumerate()
        .map(|(l, w)| {
            let gain = if l == last { output_gain } else { 1.0 };
            let [r, i, j, k] = parcollet(&mut rng, w[0] / 4, w[1] / 4, scheme, gain);
            LayerFile {
                d_input: w[0],
                d_output: w[1],
                r,
                i,
                j,
                k,
                bias: vec![0.0; w[1]],
            }
        })
        .collect()
}
