//! The linear state-space model about static equilibrium, `ẋ = A x + B_u u + B_road r` with
//! `r = [x_gl, x_gr, ẋ_gl, ẋ_gr]`, its modes and frequency responses, and the stiffness bound
//! that sizes the nonlinear integrator's sub-step.
//!
//! Linearisation: bilateral tyres, stops inactive, no Coulomb friction, valves fully open,
//! node pressures `δp_j = −(G_j q − δL_j)/C_j` with the tangent compliance `C_j` at `p₀`
//! (liquid + wall + air + accumulator gas), laminar pipe resistance.
use nalgebra::{Complex, DMatrix, DVector};

use super::model::HalfCarModel;
use crate::error::ConfigError;
use hisrl_linalg::eigenvalues;

/// The linear model of one suspension.
#[derive(Clone, Debug)]
pub struct LinearModel {
    /// State matrix `A` [n × n].
    pub a: DMatrix<f64>,
    /// Actuator input matrix `B_u` [n × 2] (strut forces, N).
    pub b_u: DMatrix<f64>,
    /// Road input matrix `B_road` [n × 4] (`x_gl, x_gr` [m], `ẋ_gl, ẋ_gr` [m/s]).
    pub b_road: DMatrix<f64>,
    /// Lateral-acceleration input column `B_lat` [n] (`a_y` [m/s²]).
    pub b_lat: DVector<f64>,
    /// Node pressure map `δp = P δx` [Pa per state unit], `n_nodes × n` (empty without
    /// hydraulics).
    pub pressure: DMatrix<f64>,
    /// Names of the states, in order.
    pub state_names: Vec<String>,
}

/// One mode of the linear model.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Mode {
    /// Undamped natural frequency `|λ|/2π` [Hz].
    pub freq_hz: f64,
    /// Damping ratio `−Re λ / |λ|` [–] (1 for real, overdamped roots).
    pub damping_ratio: f64,
    /// Dominant degree of freedom by energy share.
    pub label: String,
}

/// Which linearisation to assemble.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Linearisation {
    /// About equilibrium at the nominal compliance: the model users see.
    Nominal,
    /// An upper bound on the nonlinear model's stiffness at the equilibrium volumes:
    /// liquid-only compliance (air and gas only soften), stops engaged, Coulomb friction at
    /// its steepest slope, valves at the given opening.
    StiffBound { opening: f64 },
}

impl LinearModel {
    /// Frequency responses of `[x_s, θ, x_ul, x_ur]` [m/m, rad/m, m/m, m/m] to the road input
    /// `x_g = excitation · e^{jωt}` ([1, 1] in phase, [1, −1] anti-phase), at each frequency
    /// [Hz]; `None` where `jω` is a root of the model.
    pub fn frequency_response(
        &self,
        freqs_hz: &[f64],
        excitation: [f64; 2],
    ) -> Vec<Option<[Complex<f64>; 4]>> {
        let n = self.a.nrows();
        let a = self.a.map(|x| Complex::new(x, 0.0));
        freqs_hz
            .iter()
            .map(|&f| {
                let jw = Complex::new(0.0, 2.0 * std::f64::consts::PI * f);
                let m = DMatrix::<Complex<f64>>::identity(n, n) * jw - &a;
                let mut b = DVector::<Complex<f64>>::zeros(n);
                for r in 0..n {
                    for (i, e) in excitation.iter().enumerate() {
                        b[r] += (self.b_road[(r, i)] + jw * self.b_road[(r, 2 + i)]) * *e;
                    }
                }
                let x = m.lu().solve(&b)?;
                Some([x[0], x[1], x[2], x[3]])
            })
            .collect()
    }
}

impl HalfCarModel {
    /// The linear state-space model about static equilibrium.
    pub fn linear_model(&self) -> LinearModel {
        self.linearise(Linearisation::Nominal)
    }

    pub(crate) fn linearise(&self, how: Linearisation) -> LinearModel {
        let lay = self.layout();
        let (n, nq) = (lay.len(), lay.n_q);
        let stiff = matches!(how, Linearisation::StiffBound { .. });
        // generalised stiffness K and damping D over q, so that M q̈ = −K q − D q̇ + …
        let mut k = DMatrix::<f64>::zeros(nq, nq);
        let mut d = DMatrix::<f64>::zeros(nq, nq);
        let mut b_u = DMatrix::<f64>::zeros(n, 2);
        let mut b_road = DMatrix::<f64>::zeros(n, 4);
        let k_spring = self.strut.spring
            + if stiff {
                self.strut.stop_stiffness
            } else {
                0.0
            };
        for i in 0..2 {
            let j = &self.strut_jacobian[i];
            for r in 0..4 {
                for c in 0..4 {
                    k[(r, c)] += k_spring * j[r] * j[c];
                    d[(r, c)] += self.strut.damper * j[r] * j[c];
                }
                b_u[(nq + r, i)] = -j[r] / self.mass[r];
            }
            let (kt, ct) = (self.vehicle.tyre.stiffness, self.vehicle.tyre.damping);
            k[(2 + i, 2 + i)] += kt;
            d[(2 + i, 2 + i)] += ct;
            b_road[(nq + 2 + i, i)] = kt / self.mass[2 + i];
            b_road[(nq + 2 + i, 2 + i)] = ct / self.mass[2 + i];
        }
        // the raised centre of gravity: gravity on the rolled body destabilises roll
        k[(1, 1)] -= self.vehicle.gravity_roll_stiffness();
        let mut b_lat = DVector::<f64>::zeros(n);
        b_lat[nq + 1] = self.vehicle.lateral_roll_moment() / self.mass[1];
        let direct = self.vehicle.direct_load_transfer();
        b_lat[nq + 2] = -direct / self.mass[2];
        b_lat[nq + 3] = direct / self.mass[3];
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut pressure = DMatrix::<f64>::zeros(lay.n_nodes, n);
        if let Some(net) = &self.network {
            let compliance: Vec<f64> = net
                .nodes
                .iter()
                .map(|node| {
                    if stiff {
                        node.law.compliance
                    } else {
                        node.law.tangent_compliance(node.p0)
                    }
                })
                .collect();
            for cyl in &self.coupling.cylinders {
                let viscous = cyl.viscous
                    + if stiff {
                        cyl.coulomb / cyl.friction_velocity
                    } else {
                        0.0
                    };
                let k_stop = match cyl.stop {
                    Some((_, k_stop)) if stiff => k_stop,
                    _ => 0.0,
                };
                for &(r, cr) in &cyl.coefs {
                    for &(s, cs) in &cyl.coefs {
                        d[(r, s)] += viscous * cr * cs;
                        k[(r, s)] += k_stop * cr * cs;
                    }
                }
            }
            // δp = P_q q + P_L δL
            let nn = lay.n_nodes;
            let mut p_q = DMatrix::<f64>::zeros(nn, nq);
            let mut p_l = DMatrix::<f64>::zeros(nn, nn);
            for &(node, kk, g) in &self.coupling.area_matrix {
                p_q[(node, kk)] -= g / compliance[node];
            }
            for j in 0..nn {
                p_l[(j, j)] = 1.0 / compliance[j];
                pressure[(j, lay.content() + j)] = p_l[(j, j)];
            }
            pressure.view_mut((0, 0), (nn, nq)).copy_from(&p_q);
            // generalised forces Gᵀ δp
            for &(node, kk, g) in &self.coupling.area_matrix {
                for c in 0..nq {
                    a[(nq + kk, c)] += g * p_q[(node, c)] / self.mass[kk];
                }
                a[(nq + kk, lay.content() + node)] += g * p_l[(node, node)] / self.mass[kk];
            }
            // pipes
            let opening = match how {
                Linearisation::Nominal => 1.0,
                Linearisation::StiffBound { opening } => opening,
            };
            let mut fi = 0;
            for pipe in &net.pipes {
                let r_valve = pipe
                    .valve
                    .as_ref()
                    .map_or(0.0, |(_, v)| v.linear / opening.clamp(v.min_opening, 1.0));
                let r = pipe.resistance + r_valve;
                // Δp row over the state: (P_from − P_to)
                let mut dp = DVector::<f64>::zeros(n);
                for c in 0..nq {
                    dp[c] = p_q[(pipe.from, c)] - p_q[(pipe.to, c)];
                }
                dp[lay.content() + pipe.from] += p_l[(pipe.from, pipe.from)];
                dp[lay.content() + pipe.to] -= p_l[(pipe.to, pipe.to)];
                match pipe.inertance {
                    Some(inertance) => {
                        let row = lay.flow() + fi;
                        for c in 0..n {
                            a[(row, c)] += dp[c] / inertance;
                        }
                        a[(row, row)] -= r / inertance;
                        a[(lay.content() + pipe.from, row)] -= 1.0;
                        a[(lay.content() + pipe.to, row)] += 1.0;
                        fi += 1;
                    }
                    None => {
                        for c in 0..n {
                            a[(lay.content() + pipe.from, c)] -= dp[c] / r;
                            a[(lay.content() + pipe.to, c)] += dp[c] / r;
                        }
                    }
                }
            }
        }
        for r in 0..nq {
            a[(r, nq + r)] = 1.0;
            for c in 0..nq {
                a[(nq + r, c)] -= k[(r, c)] / self.mass[r];
                a[(nq + r, nq + c)] -= d[(r, c)] / self.mass[r];
            }
        }
        LinearModel {
            a,
            b_u,
            b_road,
            b_lat,
            pressure,
            state_names: self.state_names(),
        }
    }

    /// Spectral-radius bound of the Jacobian [1/s] at the equilibrium node volumes, for any
    /// pressure. Hydraulic stiffness scales with `1/V`, so at volumes `V ≥ s V₀` the bound is
    /// at most this value over `s`.
    pub(crate) fn stiffness_bound(&self) -> Result<f64, ConfigError> {
        let openings: &[f64] = if self.n_valves() > 0 {
            &[1.0, 0.0]
        } else {
            &[1.0]
        };
        let mut bound: f64 = 0.0;
        for &o in openings {
            let a = self.linearise(Linearisation::StiffBound { opening: o }).a;
            let eig = eigenvalues(&a).ok_or(ConfigError::Eigenvalues {
                what: "the stiffness linearisation",
            })?;
            bound = eig.iter().map(|l| l.norm()).fold(bound, f64::max);
        }
        Ok(bound)
    }

    /// Modes of the linear model, sorted by frequency; complex pairs counted once, and the
    /// zero roots of conserved circuit contents left out. Errs when the eigenvalues do not
    /// converge (a malformed preset).
    pub fn modes(&self) -> Result<Vec<Mode>, ConfigError> {
        let lin = self.linear_model();
        modes_of(&lin.a, self.n_circuits(), "the linear model", |vec| {
            self.mode_label(vec)
        })
    }

    /// Names the dominant degree of freedom of the mode whose unit eigenvector is `vec` by its
    /// energy share (kinetic energy per coordinate; fluid energy per node and pipe).
    fn mode_label(&self, vec: &DVector<Complex<f64>>) -> String {
        let lay = self.layout();
        let nq = lay.n_q;
        let mut names = vec![
            "body bounce",
            "body roll",
            "wheel hop left",
            "wheel hop right",
        ];
        let mut energy: Vec<f64> = (0..nq)
            .map(|k| self.mass[k] * vec[nq + k].norm_sqr())
            .collect();
        let mut extra: Vec<String> = Vec::new();
        if let Some(net) = &self.network {
            for p in &net.pistons {
                extra.push(format!("free piston {}", p.name));
            }
            for (j, node) in net.nodes.iter().enumerate() {
                let c = node.law.tangent_compliance(node.p0);
                let mut dp = vec[lay.content() + j] / Complex::new(c, 0.0);
                for &(nd, k, g) in &self.coupling.area_matrix {
                    if nd == j {
                        dp -= vec[k] * Complex::new(g / c, 0.0);
                    }
                }
                energy.push(c * dp.norm_sqr());
                extra.push(format!("fluid node {}", node.name));
            }
            let mut fi = 0;
            for p in &net.pipes {
                if let Some(inertance) = p.inertance {
                    energy.push(inertance * vec[lay.flow() + fi].norm_sqr());
                    extra.push(format!(
                        "pipe flow {}-{}",
                        net.nodes[p.from].name, net.nodes[p.to].name
                    ));
                    fi += 1;
                }
            }
        }
        let extra_refs: Vec<&str> = extra.iter().map(String::as_str).collect();
        names.extend(extra_refs);
        let (best, _) =
            energy.iter().enumerate().fold(
                (0, -1.0),
                |acc, (i, &e)| if e > acc.1 { (i, e) } else { acc },
            );
        let base = names[best];
        // symmetric cars: wheels move together or against each other
        if best == 2 || best == 3 {
            let (l, r) = (vec[nq + 2], vec[nq + 3]);
            if r.norm() > 0.3 * l.norm() && l.norm() > 0.3 * r.norm() {
                let phase = (l * r.conj()).re;
                return if phase > 0.0 {
                    "wheel hop in phase".into()
                } else {
                    "wheel hop anti-phase".into()
                };
            }
        }
        base.to_string()
    }
}

/// The modes of `a`: eigenvalues sorted by magnitude, the `n_circuits` zero roots of
/// conserved circuit contents left out (each closed fluid circuit conserves its content:
/// exactly one zero root per circuit, computed as ~1e-6 next to entries of ~1e13), complex
/// pairs counted once, each labelled by `label(eigenvector)`; sorted by frequency. `what`
/// names the model in the error when the eigenvalues do not converge.
pub(crate) fn modes_of(
    a: &DMatrix<f64>,
    n_circuits: usize,
    what: &'static str,
    label: impl Fn(&DVector<Complex<f64>>) -> String,
) -> Result<Vec<Mode>, ConfigError> {
    let mut eig = eigenvalues(a).ok_or(ConfigError::Eigenvalues { what })?;
    eig.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    let mut modes = Vec::new();
    for l in eig.iter().skip(n_circuits) {
        if l.im < 0.0 {
            continue;
        }
        let damping = if l.im == 0.0 { 1.0 } else { -l.re / l.norm() };
        modes.push(Mode {
            freq_hz: l.norm() / (2.0 * std::f64::consts::PI),
            damping_ratio: damping,
            label: label(&eigenvector(a, *l)),
        });
    }
    modes.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
    Ok(modes)
}

/// The unit eigenvector of `a` at eigenvalue `l`, by three steps of inverse iteration shifted
/// just off `l`.
fn eigenvector(a: &DMatrix<f64>, l: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = l + Complex::new(1e-7 * l.norm().max(1.0), 0.0);
    let m: DMatrix<Complex<f64>> =
        a.map(|x| Complex::new(x, 0.0)) - DMatrix::<Complex<f64>>::identity(n, n) * shift;
    let lu = m.lu();
    let mut vec = DVector::<Complex<f64>>::from_element(n, Complex::new(1.0, 0.3));
    for _ in 0..3 {
        match lu.solve(&vec) {
            Some(v) => {
                let norm = v.norm();
                vec = v / Complex::new(norm, 0.0);
            }
            None => break,
        }
    }
    vec
}
