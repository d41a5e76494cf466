//! LQR: full-state feedback from the linear model and the reward's quadratic weights, by the
//! discrete algebraic Riccati equation (structure-preserving doubling), saturated to the action
//! bounds. It reads the true state: an oracle, the model-based reference.
//!
//! Design model, about equilibrium at the control interval `dt` (zero-order hold):
//! `ξ = [δx; x_g]` with the road heights as slowly decaying states (`ẋ_g = −ε x_g`,
//! ε = 2π·0.05 rad/s: unknown, measured disturbances), and each closed circuit's total content
//! leaking at ε (it is conserved in the plant, so its zero root is left undriven). Cost per step
//! `Σ_k w_acc ẍ_s² + w_roll (k_rx θ̈)² + w_roll_angle θ² + w_travel Σ s_i² +
//! w_tyre Σ (k_t (x_gi − x_ui)/F_t0)² + w_force Σ (u_i/F_max)²` — the reward without its ISO
//! weighting filters, tyre damping and force-rate term (that one would need the previous force
//! as a state).
//!
//! On the full car (`lqr_full_car.rs`) the same design on its 7-DOF linear model: four road
//! heights, four forces, and the pitch acceleration beside the roll's, weighted by `k_ry`.
use nalgebra::{DMatrix, DVector};

use super::{half_car, Controller, HalfCarOnly, PlantView};
use hisrl_envs::env::{ActionMode, SuspensionEnv};
use hisrl_envs::physics::StateLayout;
use hisrl_linalg::{lq_gain, spectral_radius, RiccatiError};

/// Why an LQR could not be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LqrError {
    /// Only active forces can be state feedback.
    #[error("lqr needs an active-force environment (action.mode = active)")]
    NotActive,
    /// It is designed on the half car's linear model.
    #[error(transparent)]
    HalfCar(#[from] HalfCarOnly),
    /// The full car's linear model could not be built.
    #[error("the linear model: {0}")]
    Model(String),
    /// The Riccati iteration did not converge.
    #[error("the Riccati iteration did not converge (residual {residual:e})")]
    NoConvergence {
        /// Relative change at the last iteration.
        residual: f64,
    },
    /// The closed loop of the design model is not stable.
    #[error("the LQR closed loop is unstable (spectral radius {radius})")]
    Unstable {
        /// Largest closed-loop eigenvalue modulus.
        radius: f64,
    },
}

/// The saturated state-feedback law `u = −K ξ`.
#[derive(Clone, Debug)]
pub struct Lqr {
    /// Gain on the scaled design state, `struts × (n + road heights)`.
    pub(super) gain: DMatrix<f64>,
    pub(super) scale: Vec<f64>,
    pub(super) x_eq: Vec<f64>,
    pub(super) max_force: f64,
    pub(super) xi: DVector<f64>,
}

/// Decay rate of the design model's road heights and circuit contents ε [rad/s].
const ROAD_DECAY: f64 = 2.0 * std::f64::consts::PI * 0.05;

impl Lqr {
    /// Designs the LQR for `env` (its suspension, reward weights and control interval).
    pub fn new(env: &SuspensionEnv) -> Result<Self, LqrError> {
        let cfg = env.config();
        if cfg.action.mode != ActionMode::Active {
            return Err(LqrError::NotActive);
        }
        if let Some(full) = env.plant().full_car() {
            return Self::full_car(env, full.model());
        }
        let model = half_car(env, "lqr")?.model();
        let lin = model.linear_model();
        let vehicle = &model.config().vehicle;
        let (ll, lr) = (vehicle.half_track_left, vehicle.half_track_right);
        let w = &cfg.reward;
        // scaling ξ = T ξ̃ for conditioning: the model's natural state scales, road 1 cm
        let mut scale = model.error_scales();
        scale.extend([1e-2, 1e-2]);
        let j = [[-1.0, ll, 1.0, 0.0], [-1.0, -lr, 0.0, 1.0]];
        Self::design(
            env,
            CarDesign {
                linear: (&lin.a, lin.b_road.columns(0, 2).into_owned(), &lin.b_u),
                circuits: model.circuit_nodes(),
                layout: model.layout(),
                scale,
                x_eq: model.equilibrium(),
                acc_weights: vec![w.w_acc, w.w_roll * w.k_rx * w.k_rx],
                travel: j.map(|row| row.into_iter().enumerate().collect()).to_vec(),
                first_wheel: 2,
                static_tyre: vehicle.static_tyre_loads().to_vec(),
                tyre_stiffness: vehicle.tyre.stiffness,
            },
        )
    }

    /// The LQR of one car's design `car` for `env`'s reward weights and control interval.
    /// Cost outputs `y = C ξ̃ + D u`, in this order: the body accelerations (the physical rows
    /// `n_q..` of F and G, the row scaling undone), each strut's travel `s_i`, each tyre's
    /// deflection `k_t (x_gi − x_ui)/F_t0,i` and the roll angle θ = q_1, all scaled.
    pub(super) fn design(env: &SuspensionEnv, car: CarDesign) -> Result<Self, LqrError> {
        let cfg = env.config();
        let (a_lin, b_heights, b_u) = car.linear;
        let n = a_lin.nrows();
        let corners = b_heights.ncols();
        let m = n + corners;
        let nq = car.layout.n_q;
        let HeldDesign { t, f, g, a, b } = held_design(
            (a_lin, &b_heights, b_u),
            (&car.circuits, car.layout.content()),
            &car.scale,
            cfg.episode.control_dt,
        );
        let w = &cfg.reward;
        let fmax = cfg.action.max_force;
        let n_acc = car.acc_weights.len();
        let (travel_row, tyre_row, roll_row) = (n_acc, n_acc + corners, n_acc + 2 * corners);
        let mut c = DMatrix::<f64>::zeros(roll_row + 1, m);
        let mut d = DMatrix::<f64>::zeros(roll_row + 1, corners);
        let mut weights = car.acc_weights;
        weights.extend(std::iter::repeat_n(w.w_travel, corners));
        weights.extend(std::iter::repeat_n(w.w_tyre, corners));
        weights.push(w.w_roll_angle);
        // roll angle θ = q_1 (scaled)
        c[(roll_row, 1)] = t[1];
        // accelerations: physical rows nq.. of F and G (the row scaling undone)
        for (row, state) in (nq..nq + n_acc).enumerate() {
            for col in 0..m {
                c[(row, col)] = f[(state, col)] * t[state];
            }
            for u in 0..corners {
                d[(row, u)] = g[(state, u)] * t[state];
            }
        }
        let (kt, f0) = (car.tyre_stiffness, &car.static_tyre);
        for (i, coefs) in car.travel.iter().enumerate() {
            // travel s_i = J_i q (scaled)
            for &(k, coef) in coefs {
                c[(travel_row + i, k)] = coef * t[k];
            }
            // tyre deflection k_t (x_gi − x_ui) / F_t0,i
            let wheel = car.first_wheel + i;
            c[(tyre_row + i, n + i)] = kt / f0[i] * t[n + i];
            c[(tyre_row + i, wheel)] = -kt / f0[i] * t[wheel];
        }
        let force_weight = w.w_force.max(1e-6) / (fmax * fmax);
        let gain = stabilising_gain(&a, &b, &c, &d, weights, force_weight)?;
        Ok(Self {
            gain,
            scale: car.scale,
            x_eq: car.x_eq,
            max_force: fmax,
            xi: DVector::zeros(m),
        })
    }
}

/// What one car brings to the LQR design ([`Lqr::design`]).
pub(super) struct CarDesign<'a> {
    /// The linear model's `A`, its road-height columns of `B_road` and `B_u`.
    pub linear: (&'a DMatrix<f64>, DMatrix<f64>, &'a DMatrix<f64>),
    /// Node indices of each closed circuit.
    pub circuits: Vec<Vec<usize>>,
    /// The state layout.
    pub layout: &'a StateLayout,
    /// The design-state scales `T`: the model's state scales, then 1 cm per road height.
    pub scale: Vec<f64>,
    /// The equilibrium state.
    pub x_eq: Vec<f64>,
    /// Weights of the body-acceleration cost rows (heave, roll and, full car, pitch).
    pub acc_weights: Vec<f64>,
    /// Each strut's travel `s_i = Σ_k coef q_k` as `(k, coef)`, in corner order.
    pub travel: Vec<Vec<(usize, f64)>>,
    /// Index of the first wheel coordinate in `q` (the wheels follow in corner order).
    pub first_wheel: usize,
    /// Static tyre loads `F_t0,i` [N].
    pub static_tyre: Vec<f64>,
    /// Tyre stiffness `k_t` [N/m].
    pub tyre_stiffness: f64,
}

/// A car's design model held over the control interval, in the scaled state `ξ = T ξ̃`.
struct HeldDesign {
    /// The scales `T` (diagonal).
    pub t: DVector<f64>,
    /// Scaled continuous `F`.
    pub f: DMatrix<f64>,
    /// Scaled continuous `G`.
    pub g: DMatrix<f64>,
    /// Held `A`.
    pub a: DMatrix<f64>,
    /// Held `B`.
    pub b: DMatrix<f64>,
}

/// The design model of a linear model `(a, b_heights, b_u)` and its `(circuits, content)`
/// ([`design_model`]), scaled by `scale` ([`scaled`]) and held over `dt` [s] ([`hold`]).
fn held_design(
    (a, b_heights, b_u): (&DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>),
    (circuits, content): (&[Vec<usize>], usize),
    scale: &[f64],
    dt: f64,
) -> HeldDesign {
    let (f, g) = design_model(a, b_heights, b_u, circuits, content);
    let t = DVector::from_column_slice(scale);
    let (f, g) = scaled(&f, &g, &t);
    let (a, b) = hold(&f, &g, dt);
    HeldDesign { t, f, g, a, b }
}

/// The continuous design model `ξ̇ = F ξ + G u` of `ξ = [δx; road heights]`: the linear model
/// `(a, b_u)` with the road heights entering through `b_heights` and decaying at ε, and each
/// closed circuit's total content (its nodes' contents from `content`) leaking at ε.
fn design_model(
    a: &DMatrix<f64>,
    b_heights: &DMatrix<f64>,
    b_u: &DMatrix<f64>,
    circuits: &[Vec<usize>],
    content: usize,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, roads, inputs) = (a.nrows(), b_heights.ncols(), b_u.ncols());
    let m = n + roads;
    let mut f = DMatrix::<f64>::zeros(m, m);
    f.view_mut((0, 0), (n, n)).copy_from(a);
    f.view_mut((0, n), (n, roads)).copy_from(b_heights);
    for k in 0..roads {
        f[(n + k, n + k)] = -ROAD_DECAY;
    }
    for circuit in circuits {
        let k = circuit.len() as f64;
        for &i in circuit {
            for &j in circuit {
                f[(content + i, content + j)] -= ROAD_DECAY / k;
            }
        }
    }
    let mut g = DMatrix::<f64>::zeros(m, inputs);
    g.view_mut((0, 0), (n, inputs)).copy_from(b_u);
    (f, g)
}

/// `F` and `G` of the design state `ξ = T ξ̃` scaled by `t` for conditioning.
fn scaled(f: &DMatrix<f64>, g: &DMatrix<f64>, t: &DVector<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let (m, k) = (f.nrows(), g.ncols());
    (
        DMatrix::from_fn(m, m, |r, c| f[(r, c)] * t[c] / t[r]),
        DMatrix::from_fn(m, k, |r, c| g[(r, c)] / t[r]),
    )
}

/// The zero-order hold of `ξ̇ = F ξ + G u` over `dt` [s]: `(A, B)`.
fn hold(f: &DMatrix<f64>, g: &DMatrix<f64>, dt: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (m, k) = (f.nrows(), g.ncols());
    let mut aug = DMatrix::<f64>::zeros(m + k, m + k);
    aug.view_mut((0, 0), (m, m)).copy_from(f);
    aug.view_mut((0, m), (m, k)).copy_from(g);
    let e = (aug * dt).exp();
    (
        e.view((0, 0), (m, m)).into_owned(),
        e.view((0, m), (m, k)).into_owned(),
    )
}

/// The LQ gain of `(A, B)` for the cost outputs `y = C ξ + D u` weighted by `weights` and
/// `force_weight` on each force squared [1/N²], checked stable.
fn stabilising_gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    weights: Vec<f64>,
    force_weight: f64,
) -> Result<DMatrix<f64>, LqrError> {
    let k = b.ncols();
    let wm = DMatrix::from_diagonal(&DVector::from_vec(weights));
    let q = c.transpose() * &wm * c;
    let r = d.transpose() * &wm * d + DMatrix::<f64>::identity(k, k) * force_weight;
    let nn = c.transpose() * &wm * d;
    let gain = lq_gain(a, b, &q, &r, &nn)
        .map_err(|RiccatiError::NoConvergence { residual }| LqrError::NoConvergence { residual })?;
    let radius = spectral_radius(&(a - b * &gain));
    if radius >= 1.0 {
        return Err(LqrError::Unstable { radius });
    }
    Ok(gain)
}

impl Controller for Lqr {
    fn name(&self) -> String {
        "lqr".into()
    }
    fn reset(&mut self) {}
    fn act(&mut self, _obs: &[f32], plant: &PlantView, action: &mut [f32]) {
        let n = self.x_eq.len();
        for i in 0..n {
            self.xi[i] = (plant.state[i] - self.x_eq[i]) / self.scale[i];
        }
        // a road height not given is taken as level (never a stale value)
        for k in 0..self.xi.len() - n {
            let h = plant.road.get(k).copied().unwrap_or(0.0);
            self.xi[n + k] = h / self.scale[n + k];
        }
        let u = -(&self.gain * &self.xi);
        for (a, u) in action.iter_mut().zip(u.iter()) {
            *a = (u / self.max_force).clamp(-1.0, 1.0) as f32;
        }
    }
    fn is_oracle(&self) -> bool {
        true
    }
}
