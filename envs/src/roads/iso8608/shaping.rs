//! The road in time as a linear system driven by white noise, for the model-based designs.
use std::f64::consts::PI;

use nalgebra::DMatrix;

use super::{Coherence, Iso8608Config};

/// The road in time as a continuous linear system driven by unit white noise `w`:
/// `ṙ = A r + G w`, heights under the wheels `x_g = H r`, their rates `ẋ_g = R r`.
#[derive(Clone, Debug)]
pub struct RoadShaping {
    /// `A` [nr × nr].
    pub a: DMatrix<f64>,
    /// `G` [nr × nw].
    pub g: DMatrix<f64>,
    /// `H` [2 × nr]: left and right heights [m].
    pub height: DMatrix<f64>,
    /// `R` [2 × nr]: left and right height rates [m/s].
    pub rate: DMatrix<f64>,
}

impl Iso8608Config {
    /// The generator's processes in time at `speed` [m/s] (the optimal controllers' road
    /// model): each spatial OU `dz/dx = −a z + σ w(x)` becomes `ż = −a v z + σ √v w(t)`
    /// (`x = v t`: white noise in space of unit intensity has intensity `1/v` in time), the
    /// common part `γ (u − v)` keeps its shared noise, and the grid's one-pole low-pass
    /// `e^{−2π n_lp dx}` becomes `ẋ_g = 2π n_lp v (z − x_g)`. States: the OU processes, then
    /// the two low-passed heights. Interpolation and the grid are left out.
    pub fn shaping(&self, speed: f64) -> RoadShaping {
        let s = (self.sigma2() * speed).sqrt();
        let a1 = 2.0 * PI * self.low_cutoff * speed;
        let a2 = 2.0 * PI * self.coherence_corner * speed;
        // raw track processes: (state rates, noise columns, raw rows [left, right])
        let (decay, noise, raw): (Vec<f64>, Vec<Vec<f64>>, [Vec<f64>; 2]) = match self.coherence {
            Coherence::Identical => (vec![a1], vec![vec![s]], [vec![1.0], vec![1.0]]),
            Coherence::Independent => (
                vec![a1, a1],
                vec![vec![s, 0.0], vec![0.0, s]],
                [vec![1.0, 0.0], vec![0.0, 1.0]],
            ),
            Coherence::Model => {
                let gamma = ((a2 + a1) / (a2 - a1)).sqrt();
                (
                    vec![a1, a2, a2, a2],
                    vec![
                        vec![s, 0.0, 0.0],
                        vec![s, 0.0, 0.0],
                        vec![0.0, s, 0.0],
                        vec![0.0, 0.0, s],
                    ],
                    [vec![gamma, -gamma, 1.0, 0.0], vec![gamma, -gamma, 0.0, 1.0]],
                )
            }
        };
        let k = decay.len();
        let nw = noise[0].len();
        let nr = k + 2;
        let lp = 2.0 * PI * self.lowpass_cutoff * speed;
        let mut a = DMatrix::<f64>::zeros(nr, nr);
        let mut g = DMatrix::<f64>::zeros(nr, nw);
        let mut height = DMatrix::<f64>::zeros(2, nr);
        let mut rate = DMatrix::<f64>::zeros(2, nr);
        for i in 0..k {
            a[(i, i)] = -decay[i];
            for j in 0..nw {
                g[(i, j)] = noise[i][j];
            }
        }
        for t in 0..2 {
            for i in 0..k {
                a[(k + t, i)] = lp * raw[t][i];
                rate[(t, i)] = lp * raw[t][i];
            }
            a[(k + t, k + t)] = -lp;
            rate[(t, k + t)] = -lp;
            height[(t, k + t)] = 1.0;
        }
        RoadShaping { a, g, height, rate }
    }
}
