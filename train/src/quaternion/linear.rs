//! `QuaternionLinear`: four parameter matrices `r, i, j, k` `[in/4, out/4]` (never one expanded
//! matrix: that would lose the weight sharing) and a real bias `[out]`; `y = x W + b` with the
//! Hamilton block weight. Features are component-blocked: `[r (n) | i (n) | j (n) | k (n)]`.
use burn::module::{Module, Param};
use burn::tensor::module::linear;
use burn::tensor::{Device, Tensor, TensorData};
use hisrl_envs::policy::LayerFile;

use super::hamilton::{hamilton_weight, selection_matrix};

/// A quaternion dense layer.
#[derive(Module, Debug)]
pub struct QuaternionLinear {
    /// Real parts `[d_input/4, d_output/4]`.
    pub r: Param<Tensor<2>>,
    /// i parts.
    pub i: Param<Tensor<2>>,
    /// j parts.
    pub j: Param<Tensor<2>>,
    /// k parts.
    pub k: Param<Tensor<2>>,
    /// Real bias `[d_output]`.
    pub bias: Param<Tensor<1>>,
}

fn matrix(m: &[Vec<f32>], device: &Device) -> Tensor<2> {
    let (rows, cols) = (m.len(), m.first().map_or(0, Vec::len));
    Tensor::from_data(TensorData::new(m.concat(), [rows, cols]), device)
}

impl QuaternionLinear {
    /// A layer holding the weights of a policy-file layer.
    pub fn from_layer_file(l: &LayerFile, device: &Device) -> Self {
        Self {
            r: Param::from_tensor(matrix(&l.r, device)),
            i: Param::from_tensor(matrix(&l.i, device)),
            j: Param::from_tensor(matrix(&l.j, device)),
            k: Param::from_tensor(matrix(&l.k, device)),
            bias: Param::from_tensor(Tensor::from_data(
                TensorData::new(l.bias.clone(), [l.bias.len()]),
                device,
            )),
        }
    }

    /// The Hamilton block weight `[d_input, d_output]`.
    pub fn weight(&self) -> Tensor<2> {
        let r = self.r.val();
        let device = r.device();
        hamilton_weight(
            r,
            self.i.val(),
            self.j.val(),
            self.k.val(),
            selection_matrix(&device),
        )
    }

    /// `y = x W + b` for `x` `[batch, d_input]`.
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        linear(x, self.weight(), Some(self.bias.val()))
    }

    /// The layer as a policy-file layer.
    pub fn to_layer_file(&self) -> LayerFile {
        let rows = |t: Tensor<2>| -> Vec<Vec<f32>> {
            let [_, cols] = t.dims();
            let v: Vec<f32> = t.into_data().try_into_vec::<f32>().unwrap_or_default();
            v.chunks(cols.max(1)).map(<[f32]>::to_vec).collect()
        };
        let [ni, no] = self.r.val().dims();
        LayerFile {
            d_input: 4 * ni,
            d_output: 4 * no,
            r: rows(self.r.val()),
            i: rows(self.i.val()),
            j: rows(self.j.val()),
            k: rows(self.k.val()),
            bias: self
                .bias
                .val()
                .into_data()
                .try_into_vec::<f32>()
                .unwrap_or_default(),
        }
    }
}
