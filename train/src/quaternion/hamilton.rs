//! The Hamilton block weight of a quaternion layer (`docs/learning.md`): rows are input
//! components, columns output components, blocks `[n_in, n_out]`:
//!
//! ```text
//!         out_r  out_i  out_j  out_k
//! in_r  [  r      i      j      k  ]
//! in_i  [ −i      r      k     −j  ]
//! in_j  [ −j     −k      r      i  ]
//! in_k  [ −k      j     −i      r  ]
//! ```
//!
//! so that `y = x W` computes `y_o = Σ_a w_{a,o} ⊗ x_a` on component-blocked features. Two
//! constructions with identical values: `cat` of the sixteen signed blocks, and one matmul of
//! the stacked components by a constant ±1 selection matrix (measured faster, see the bench).
use burn::tensor::{Device, Tensor, TensorData};

/// `(component, sign)` of block `(input component, output component)`; 0 = r … 3 = k.
const BLOCKS: [[(usize, f32); 4]; 4] = [
    [(0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0)],
    [(1, -1.0), (0, 1.0), (3, 1.0), (2, -1.0)],
    [(2, -1.0), (3, -1.0), (0, 1.0), (1, 1.0)],
    [(3, -1.0), (2, 1.0), (1, -1.0), (0, 1.0)],
];

/// The constant `[16, 4]` matrix mapping stacked components `[r; i; j; k]` to the sixteen
/// signed blocks, row `4·in_component + out_component`.
pub fn selection_matrix(device: &Device) -> Tensor<2> {
    let mut m = vec![0.0f32; 64];
    for bi in 0..4 {
        for bo in 0..4 {
            let (c, sign) = BLOCKS[bi][bo];
            m[(4 * bi + bo) * 4 + c] = sign;
        }
    }
    Tensor::from_data(TensorData::new(m, [16, 4]), device)
}

/// `W` `[4 n_in, 4 n_out]` by one matmul with `selection` ([`selection_matrix`]).
pub fn hamilton_weight(
    r: Tensor<2>,
    i: Tensor<2>,
    j: Tensor<2>,
    k: Tensor<2>,
    selection: Tensor<2>,
) -> Tensor<2> {
    let [n_in, n_out] = r.dims();
    let stacked: Tensor<3> = Tensor::stack(vec![r, i, j, k], 0);
    let blocks = selection.matmul(stacked.reshape([4, n_in * n_out]));
    blocks
        .reshape([4, 4, n_in, n_out])
        .permute([0, 2, 1, 3])
        .reshape([4 * n_in, 4 * n_out])
}

/// `W` by concatenating the sixteen signed blocks (the reference construction).
pub fn hamilton_weight_cat(r: Tensor<2>, i: Tensor<2>, j: Tensor<2>, k: Tensor<2>) -> Tensor<2> {
    let comps = [r, i, j, k];
    let rows: Vec<Tensor<2>> = BLOCKS
        .iter()
        .map(|row| {
            let blocks = row
                .iter()
                .map(|&(c, sign)| {
                    if sign < 0.0 {
                        comps[c].clone().neg()
                    } else {
                        comps[c].clone()
                    }
                })
                .collect();
            Tensor::cat(blocks, 1)
        })
        .collect();
    Tensor::cat(rows, 0)
}
