//! The LQR oracle of the full car: the half car's design (`lqr.rs`) on the 7-DOF linear model.
//!
//! Design state `ξ = [δx; h_fl, h_fr, h_rl, h_rr]`: the linear model's state about equilibrium
//! and the four road heights under the wheels as slowly decaying measured disturbances
//! (`ḣ = −ε h`), each circuit's total content leaking at ε. Inputs: the four strut forces.
//! Cost per step
//!
//! ```text
//! w_acc z̈² + w_roll ((k_rx θ̈)² + (k_ry φ̈)²) + w_roll_angle θ²
//!   + Σ_i [ w_travel s_i² + w_tyre (k_t (h_i − x_ui)/F_t0,i)² ] + w_force Σ_i (u_i/F_max)²
//! ```
//!
//! with `s_i = x_ui − z − y_i θ − x_i φ` at the corner `(x_i, y_i)` — the full car's reward
//! without its ISO weighting filters, tyre damping and force-rate term, as on the half car.
use nalgebra::{DMatrix, DVector};

use super::lqr::{held_design, stabilising_gain, HeldDesign, Lqr, LqrError};
use crate::env::{HalfCarEnv, K_RY};
use crate::physics::full_car::FullCarModel;

impl Lqr {
    /// The LQR of `env`'s full car `model` (its reward weights and control interval).
    pub(super) fn full_car(env: &HalfCarEnv, model: &FullCarModel) -> Result<Self, LqrError> {
        let cfg = env.config();
        let lin = model
            .linear_model()
            .map_err(|e| LqrError::Model(e.to_string()))?;
        let lay = model.layout().clone();
        let n = lin.a.nrows();
        let m = n + 4;
        let nq = lay.n_q;
        // scaling for conditioning: the model's state scales, road 1 cm
        let mut scale = model.tangent_error_scales();
        scale.extend([1e-2; 4]);
        let HeldDesign { t, f, g, a, b } = held_design(
            (&lin.a, &lin.b_road.columns(0, 4).into_owned(), &lin.b_u),
            (&model.circuit_nodes(), lay.content()),
            &scale,
            cfg.episode.control_dt,
        );
        // cost outputs y = C ξ̃ + D u: heave, roll and pitch accelerations, four travels, four
        // tyre deflections, the roll angle
        let w = &cfg.reward;
        let vehicle = model.vehicle();
        let f0 = model.static_tyre_loads();
        let kt = vehicle.tyre.stiffness;
        let fmax = cfg.action.max_force;
        let rows = 12;
        let mut c = DMatrix::<f64>::zeros(rows, m);
        let mut d = DMatrix::<f64>::zeros(rows, 4);
        let mut weights = vec![w.w_acc, w.w_roll * w.k_rx * w.k_rx, w.w_roll * K_RY * K_RY];
        weights.extend([w.w_travel; 4]);
        weights.extend([w.w_tyre; 4]);
        weights.push(w.w_roll_angle);
        // accelerations: physical rows nq.. of F and G (the row scaling undone)
        for (row, state) in (nq..nq + 3).enumerate() {
            for col in 0..m {
                c[(row, col)] = f[(state, col)] * t[state];
            }
            for u in 0..4 {
                d[(row, u)] = g[(state, u)] * t[state];
            }
        }
        for (i, &(x, y)) in vehicle.corner_positions().iter().enumerate() {
            // travel s_i = x_ui − z − y_i θ − x_i φ (scaled)
            for (k, coef) in [(0, -1.0), (1, -y), (2, -x), (3 + i, 1.0)] {
                c[(3 + i, k)] = coef * t[k];
            }
            // tyre deflection k_t (h_i − x_ui) / F_t0,i
            c[(7 + i, n + i)] = kt / f0[i] * t[n + i];
            c[(7 + i, 3 + i)] = -kt / f0[i] * t[3 + i];
        }
        c[(11, 1)] = t[1];
        let gain = stabilising_gain(&a, &b, &c, &d, weights, w.w_force.max(1e-6) / (fmax * fmax))?;
        Ok(Self {
            gain,
            scale,
            x_eq: model.equilibrium(),
            max_force: fmax,
            xi: DVector::zeros(m),
        })
    }
}
