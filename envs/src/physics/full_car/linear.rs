//! The full car's linear model about static equilibrium, `ẋ = A x + B_road r` with
//! `r = [x_g (4 corners), ẋ_g (4 corners)]`, by central differences of the nonlinear
//! right-hand side; its modes, labelled bounce, pitch, roll and warp; the frequency response to
//! a two-track road whose rear wheels follow the front ones `L / v` later; and the stiffness
//! bound that sizes the integrator's sub-step.
//!
//! Linearisation: as the half car's (bilateral tyres about their static loads, stops inactive,
//! valves fully open) — the right-hand side is smooth there once the Coulomb seal friction is
//! left out, so the differences are exact to rounding. Each state is stepped by `10⁻³` of its
//! scale ([`FullCarModel::tangent_error_scales`]).
use nalgebra::{Complex, DMatrix, DVector};

use super::config::FullCarConfig;
use super::model::{CornerRoad, FullCarModel, FullInputs};
use crate::error::ConfigError;
use crate::physics::linear::modes_of;
use crate::physics::Mode;
use hisrl_linalg::eigenvalues;

/// Relative finite-difference step of each state, in units of its scale.
const STEP: f64 = 1e-3;

/// The full car's linear model.
#[derive(Clone, Debug)]
pub struct FullLinearModel {
    /// State matrix `A` [n × n], states in [`FullCarModel::state_names`] order.
    pub a: DMatrix<f64>,
    /// Road input matrix `B_road` [n × 8] (corner heights [m], then their rates [m/s]).
    pub b_road: DMatrix<f64>,
    /// Actuator input matrix `B_u` [n × 4] (strut forces [N], corner order).
    pub b_u: DMatrix<f64>,
}

/// The four patterns of the wheels relative to the body (corner order fl, fr, rl, rr): the
/// labels of wheel modes and the patterns of [`FullCarModel::pattern_stiffness`].
pub const PATTERNS: [(&str, [f64; 4]); 4] = [
    ("bounce", [1.0, 1.0, 1.0, 1.0]),
    ("pitch", [1.0, 1.0, -1.0, -1.0]),
    ("roll", [-1.0, 1.0, -1.0, 1.0]),
    ("warp", [1.0, -1.0, -1.0, 1.0]),
];

impl FullCarModel {
    /// The linear state-space model about static equilibrium.
    pub fn linear_model(&self) -> Result<FullLinearModel, ConfigError> {
        let smooth = FullCarModel::new(&without_coulomb(self.config()))?;
        Ok(smooth.linearise(&FullInputs::default()))
    }

    /// Central differences of the right-hand side about equilibrium at `inputs`.
    fn linearise(&self, inputs: &FullInputs) -> FullLinearModel {
        let n = self.layout().len();
        let x0 = self.equilibrium();
        let scales = self.tangent_error_scales();
        let mut sc = self.scratch();
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        let mut column = |x: &[f64], u: &FullInputs, r: &CornerRoad, out: &mut Vec<f64>| {
            self.derivative(x, u, r, out, &mut sc);
        };
        let mut a = DMatrix::zeros(n, n);
        let road0 = CornerRoad::default();
        for j in 0..n {
            let h = STEP * scales[j];
            let mut x = x0.clone();
            x[j] = x0[j] + h;
            column(&x, inputs, &road0, &mut fp);
            x[j] = x0[j] - h;
            column(&x, inputs, &road0, &mut fm);
            for i in 0..n {
                a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let mut b_road = DMatrix::zeros(n, 8);
        for c in 0..8 {
            let h = if c < 4 { 1e-6 } else { 1e-5 }; // 1 µm, 10 µm/s
            let (mut rp, mut rm) = (road0, road0);
            if c < 4 {
                rp.height[c] += h;
                rm.height[c] -= h;
            } else {
                rp.rate[c - 4] += h;
                rm.rate[c - 4] -= h;
            }
            column(&x0, inputs, &rp, &mut fp);
            column(&x0, inputs, &rm, &mut fm);
            for i in 0..n {
                b_road[(i, c)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        // the forces enter linearly: a 1 N difference is exact
        let mut b_u = DMatrix::zeros(n, 4);
        for c in 0..4 {
            let (mut up, mut um) = (inputs.clone(), inputs.clone());
            up.force[c] += 1.0;
            um.force[c] -= 1.0;
            column(&x0, &up, &road0, &mut fp);
            column(&x0, &um, &road0, &mut fm);
            for i in 0..n {
                b_u[(i, c)] = (fp[i] - fm[i]) / 2.0;
            }
        }
        FullLinearModel { a, b_road, b_u }
    }

    /// Spectral-radius bound of the Jacobian [1/s] for the integrator's sub-step: the
    /// linearisation with every stop engaged (its stiffness added to the springs), Coulomb
    /// friction at its steepest (the smoothing ramp's slope) and valves fully open and at
    /// their smallest opening.
    pub(crate) fn stiffness_bound(&self) -> Result<f64, ConfigError> {
        // the preset's checks bound a spring, not a spring with its stop: adjusted in place
        let mut stiff = self.clone();
        for axle in [&mut stiff.config.front, &mut stiff.config.rear] {
            axle.strut.spring += axle.strut.stop_stiffness;
        }
        let mut bound: f64 = 0.0;
        for closed in [false, true] {
            let inputs = FullInputs {
                valve_opening: if closed {
                    vec![0.0; self.n_valves()]
                } else {
                    Vec::new()
                },
                ..FullInputs::default()
            };
            let a = stiff.linearise(&inputs).a;
            let eig = eigenvalues(&a).ok_or(ConfigError::Eigenvalues {
                what: "the full car's stiffness linearisation",
            })?;
            bound = eig.iter().map(|l| l.norm()).fold(bound, f64::max);
        }
        Ok(bound)
    }

    /// Modes of the linear model sorted by frequency, complex pairs counted once and the zero
    /// roots of conserved circuit contents left out; labelled by the coordinate holding most
    /// of the mode's kinetic energy (body bounce, pitch, roll) or, for the wheels, by the
    /// pattern they move in (wheel hop in bounce, pitch, roll or warp).
    pub fn modes(&self) -> Result<Vec<Mode>, ConfigError> {
        let lin = self.linear_model()?;
        modes_of(
            &lin.a,
            self.n_circuits(),
            "the full car's linear model",
            |vec| self.mode_label(vec),
        )
    }

    /// The label of the mode whose unit eigenvector is `vec`.
    fn mode_label(&self, vec: &DVector<Complex<f64>>) -> String {
        let nq = self.layout().n_q;
        let kinetic: Vec<f64> = (0..nq)
            .map(|k| self.mass[k] * vec[nq + k].norm_sqr())
            .collect();
        let body: f64 = kinetic[..3].iter().sum();
        let wheels: f64 = kinetic[3..].iter().sum();
        // the fluid's kinetic energy in the pipes, against the mechanics'
        if let Some(net) = &self.network {
            let off = self.layout().flow();
            let pipes: Vec<(f64, String)> = net
                .pipes
                .iter()
                .filter_map(|p| p.inertance.map(|i| (i, p)))
                .enumerate()
                .map(|(f, (i, p))| {
                    let name = format!("{}-{}", net.nodes[p.from].name, net.nodes[p.to].name);
                    (i * vec[off + f].norm_sqr(), name)
                })
                .collect();
            let fluid: f64 = pipes.iter().map(|(e, _)| e).sum();
            if fluid > body + wheels {
                let (_, name) = pipes
                    .iter()
                    .fold(&pipes[0], |b, p| if p.0 > b.0 { p } else { b });
                return format!("pipe flow {name}");
            }
        }
        if body >= wheels {
            let best = (0..3).fold(0, |b, k| if kinetic[k] > kinetic[b] { k } else { b });
            return ["body bounce", "body roll", "body pitch"][best].to_string();
        }
        // one axle's wheels alone: in phase or against each other
        for (axle, name) in [(0, "front"), (1, "rear")] {
            let own = kinetic[3 + 2 * axle] + kinetic[4 + 2 * axle];
            if own > 0.8 * wheels {
                let (l, r) = (vec[nq + 3 + 2 * axle], vec[nq + 4 + 2 * axle]);
                let phase = if (l * r.conj()).re > 0.0 {
                    "in phase"
                } else {
                    "anti-phase"
                };
                return format!("{name} wheel hop {phase}");
            }
        }
        // the wheels' velocities projected on the four patterns, weighted by their masses
        let share = |p: &[f64; 4]| -> f64 {
            let mut dot = Complex::new(0.0, 0.0);
            for (i, &pi) in p.iter().enumerate() {
                dot += vec[nq + 3 + i] * Complex::new(pi * self.mass[3 + i].sqrt(), 0.0);
            }
            dot.norm_sqr()
        };
        let (name, _) = PATTERNS.iter().fold(("", -1.0), |best, (name, p)| {
            let s = share(p);
            if s > best.1 {
                (name, s)
            } else {
                best
            }
        });
        format!("wheel hop in {name}")
    }
}

/// The suspension's static stiffness in one wheel pattern: the wheels displaced by `p_i δ`
/// against the body held still, the fluid settled (each circuit at one pressure).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PatternStiffness {
    /// `bounce`, `pitch`, `roll` or `warp` ([`PATTERNS`]).
    pub pattern: &'static str,
    /// Springs and anti-roll bars, per wheel [N/m]: `pᵀ K p / pᵀ p`.
    pub mechanical: f64,
    /// The hydraulic network, per wheel [N/m].
    pub hydraulic: f64,
    /// Their sum [N/m].
    pub total: f64,
}

impl FullCarModel {
    /// The suspension's static stiffness per wheel in each of the four [`PATTERNS`].
    ///
    /// Springs `k_s,i` and bars `k_arb/t²` on `s_r − s_l` give `K_mech`; the settled network
    /// gives `K_fluid = Σ_c g_c g_cᵀ / C_c`, where `g_c = Σ_{j∈c} G_j` is the circuit's volume
    /// change per wheel displacement and `C_c = Σ_{j∈c} C_j` its tangent compliance at `p₀`
    /// (contents are conserved per circuit, so `δp_c = −g_c·δ / C_c`). A pattern no circuit's
    /// volume sees (`g_c · p = 0`) adds nothing: warp with an anti-roll HIS.
    pub fn pattern_stiffness(&self) -> Vec<PatternStiffness> {
        let mut g = vec![[0.0; 4]; self.n_circuits()];
        let mut compliance = vec![0.0; self.n_circuits()];
        if let Some(net) = &self.network {
            for (j, node) in net.nodes.iter().enumerate() {
                compliance[node.circuit] += node.law.tangent_compliance(node.p0);
                for &(nd, k, area) in &self.coupling.area_matrix {
                    if nd == j && (3..7).contains(&k) {
                        g[node.circuit][k - 3] += area;
                    }
                }
            }
        }
        let cfg = self.config();
        PATTERNS
            .iter()
            .map(|(name, p)| {
                let pp: f64 = p.iter().map(|x| x * x).sum();
                let mut mechanical: f64 =
                    (0..4).map(|i| cfg.axle(i).strut.spring * p[i] * p[i]).sum();
                for (axle, &k) in self.bar.iter().enumerate() {
                    let d = p[2 * axle + 1] - p[2 * axle];
                    mechanical += k * d * d;
                }
                let hydraulic = g.iter().zip(&compliance).fold(0.0, |acc, (gc, c)| {
                    let dv: f64 = gc.iter().zip(p).map(|(a, b)| a * b).sum();
                    acc + dv * dv / c
                });
                PatternStiffness {
                    pattern: name,
                    mechanical: mechanical / pp,
                    hydraulic: hydraulic / pp,
                    total: (mechanical + hydraulic) / pp,
                }
            })
            .collect()
    }
}

impl FullLinearModel {
    /// Frequency responses of the body `[z, θ, φ]` [m/m, rad/m, rad/m] to a road whose left
    /// and right tracks are `excitation · e^{jωt}` under the front wheels and the same
    /// `L / v` s later under the rear ones (`speed` ≤ 0: no delay), at each frequency [Hz];
    /// `None` where `jω` is a root.
    pub fn frequency_response(
        &self,
        freqs_hz: &[f64],
        excitation: [f64; 2],
        wheelbase: f64,
        speed: f64,
    ) -> Vec<Option<[Complex<f64>; 3]>> {
        let n = self.a.nrows();
        let a = self.a.map(|x| Complex::new(x, 0.0));
        let delay = if speed > 0.0 { wheelbase / speed } else { 0.0 };
        freqs_hz
            .iter()
            .map(|&f| {
                let w = 2.0 * std::f64::consts::PI * f;
                let jw = Complex::new(0.0, w);
                let rear = Complex::new(0.0, -w * delay).exp();
                let corner: [Complex<f64>; 4] = [
                    Complex::new(excitation[0], 0.0),
                    Complex::new(excitation[1], 0.0),
                    rear * excitation[0],
                    rear * excitation[1],
                ];
                let m = DMatrix::<Complex<f64>>::identity(n, n) * jw - &a;
                let mut b = DVector::<Complex<f64>>::zeros(n);
                for r in 0..n {
                    for (i, e) in corner.iter().enumerate() {
                        b[r] += (self.b_road[(r, i)] + jw * self.b_road[(r, 4 + i)]) * *e;
                    }
                }
                let x = m.lu().solve(&b)?;
                Some([x[0], x[1], x[2]])
            })
            .collect()
    }
}

/// The preset with its seal friction's Coulomb part left out (the linear model's).
fn without_coulomb(config: &FullCarConfig) -> FullCarConfig {
    let mut cfg = config.clone();
    if let Some(h) = &mut cfg.hydraulics {
        for c in &mut h.cylinders {
            c.coulomb_friction = 0.0;
        }
    }
    cfg
}
