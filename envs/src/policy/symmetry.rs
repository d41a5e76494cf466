//! The two options of a policy's mean action, defined once for the frozen policy
//! ([`super::QnnPolicy`], one observation at a time) and the PPO loss (a minibatch as one burn
//! graph): mirror symmetry, `μ_s(x) = ½ (μ(x) + P_a μ(P_o x))` (the mirrored car gets the
//! mirrored action), and no force at rest, `μ_s(x) − μ_s(r)` at the rest observation `r` (its
//! own mirror image: a car at rest is symmetric).
use crate::env::{Mirror, SignedPermutation};

/// The rows the network runs on for the observations `obs` (rows of `d` entries): `[x; P_o x;
/// r]`, the observations, then their mirror images (with `mirror`), then the rest observation
/// (with `rest`); returns the rows and the index of the rest row.
pub fn network_rows(
    obs: &[f32],
    d: usize,
    mirror: Option<&Mirror>,
    rest: Option<&[f32]>,
) -> (Vec<f32>, usize) {
    let mut rows = obs.to_vec();
    if let Some(m) = mirror {
        rows.resize(2 * obs.len(), 0.0);
        let (x, mirrored) = rows.split_at_mut(obs.len());
        for (x, y) in x.chunks(d).zip(mirrored.chunks_mut(d)) {
            m.observation.apply(x, y);
        }
    }
    let rest_row = rows.len() / d;
    if let Some(r) = rest {
        rows.extend_from_slice(r);
    }
    (rows, rest_row)
}

/// `y_i ← ½ (y_i + s_i image_{π(i)})`: the mirror-symmetric part of the network output `y`,
/// given its output `image` at the mirrored observation (`action`: the actions' mirror `P_a`).
pub fn symmetrize(action: &SignedPermutation, y: &mut [f32], image: &[f32]) {
    for ((y, &s), &sign) in y.iter_mut().zip(&action.source).zip(&action.sign) {
        *y = 0.5 * (*y + sign * image[s]);
    }
}

/// The dense form of [`symmetrize`]'s image term for batched rows: the `n × n` matrix `P_aᵀ`
/// (row-major) with `(image · P_aᵀ)_i = s_i image_{π(i)}`, i.e. `P_aᵀ[π(i), i] = s_i`.
pub fn image_matrix(action: &SignedPermutation) -> Vec<f32> {
    let n = action.len();
    let mut p = vec![0.0f32; n * n];
    for (i, (&s, &sign)) in action.source.iter().zip(&action.sign).enumerate() {
        p[s * n + i] = sign;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dense_image_matrix_acts_as_the_signed_permutation() {
        // a 4-entry involution with a fixed negated entry and a swapped pair
        let p = SignedPermutation {
            source: vec![0, 2, 1, 3],
            sign: vec![-1.0, 1.0, 1.0, -1.0],
        };
        assert_eq!(p.defect(4), None);
        let image = [0.25f32, -0.5, 0.75, 0.125];
        let dense = image_matrix(&p);
        let by_matrix: Vec<f32> = (0..4)
            .map(|i| (0..4).map(|j| image[j] * dense[j * 4 + i]).sum())
            .collect();
        let mut by_permutation = [0.0f32; 4];
        p.apply(&image, &mut by_permutation);
        // one non-zero per column: the products are exact, so the two agree bit for bit
        assert_eq!(by_matrix, by_permutation);
        let mut y = [1.0f32, 2.0, 3.0, 4.0];
        symmetrize(&p, &mut y, &image);
        let expected: Vec<f32> = [1.0f32, 2.0, 3.0, 4.0]
            .iter()
            .zip(&by_matrix)
            .map(|(y, m)| 0.5 * (y + m))
            .collect();
        assert_eq!(y.to_vec(), expected);
    }

    #[test]
    fn the_rows_are_the_observations_their_mirror_images_and_the_rest_observation() {
        let m = Mirror {
            observation: SignedPermutation {
                source: vec![1, 0],
                sign: vec![1.0, 1.0],
            },
            action: SignedPermutation {
                source: vec![0],
                sign: vec![1.0],
            },
        };
        let (rows, rest_row) = network_rows(&[1.0, 2.0, 3.0, 4.0], 2, Some(&m), Some(&[9.0, 9.0]));
        assert_eq!(rows, [1.0, 2.0, 3.0, 4.0, 2.0, 1.0, 4.0, 3.0, 9.0, 9.0]);
        assert_eq!(rest_row, 4);
        let (rows, rest_row) = network_rows(&[1.0, 2.0], 2, None, None);
        assert_eq!((rows, rest_row), (vec![1.0, 2.0], 1));
    }
}
