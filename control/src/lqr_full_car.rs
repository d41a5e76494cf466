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
use super::lqr::{CarDesign, Lqr, LqrError};
use hisrl_envs::env::{SuspensionEnv, K_RY};
use hisrl_envs::physics::full_car::FullCarModel;

impl Lqr {
    /// The LQR of `env`'s full car `model` (its reward weights and control interval).
    pub(super) fn full_car(env: &SuspensionEnv, model: &FullCarModel) -> Result<Self, LqrError> {
        let lin = model
            .linear_model()
            .map_err(|e| LqrError::Model(e.to_string()))?;
        let w = &env.config().reward;
        // scaling for conditioning: the model's state scales, road 1 cm
        let mut scale = model.tangent_error_scales();
        scale.extend([1e-2; 4]);
        let vehicle = model.vehicle();
        Self::design(
            env,
            CarDesign {
                linear: (&lin.a, lin.b_road.columns(0, 4).into_owned(), &lin.b_u),
                circuits: model.circuit_nodes(),
                layout: model.layout(),
                scale,
                x_eq: model.equilibrium(),
                acc_weights: vec![w.w_acc, w.w_roll * w.k_rx * w.k_rx, w.w_roll * K_RY * K_RY],
                // travel s_i = x_ui − z − y_i θ − x_i φ
                travel: vehicle
                    .corner_positions()
                    .iter()
                    .enumerate()
                    .map(|(i, &(x, y))| vec![(0, -1.0), (1, -y), (2, -x), (3 + i, 1.0)])
                    .collect(),
                first_wheel: 3,
                static_tyre: model.static_tyre_loads().to_vec(),
                tyre_stiffness: vehicle.tyre.stiffness,
            },
        )
    }
}
