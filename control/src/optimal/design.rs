//! The design model of the optimal controllers: the linear half car augmented with the ISO 8608
//! road it drives on, sampled at the control interval, and the metrics' own digital ISO 2631-1
//! weighting filters on the sampled accelerations, with the quadratic cost split by term and
//! the stationary response it predicts.
//!
//! ```text
//! continuous, sampled by zero-order hold over Δt (ξ₀ = [δx; r]):
//! ẋ   = A x + B_u u + B_g H r + B_ġ R r      (x_g = H r, ẋ_g = R r)
//! ṙ   = A_r r + G_r w                         (w: unit white noise, docs/road.md)
//! discrete, as the metrics see the signals after each step:
//! a_{k+1} = C_a ξ₀,k+1 + D_a u_k               (body heave / roll acceleration)
//! z_{k+1} = A_z z_k + B_z a_{k+1},  y_{k+1} = C_z z_k + D_z a_{k+1}   (Wk heave, We roll)
//! cost_k = w_acc a_w² + w_roll (k_rx θ̈_w)² + w_θ θ² + ρ_s Σ s_i² + ρ_t Σ (F_dyn,i/F_t0,i)²
//!          + ρ_u Σ (F_i/F_max)² + w_rate Σ (ΔF_i/F_max)² + ρ_hf Σ (F_hf,i/F_max)²
//! ```
//! `F_hf,i` is the force above 20 Hz as `rms_force_hf` measures it (the metrics' own digital
//! Butterworth high-pass on the acting force, its states appended to the model), modelled only
//! by [`DesignModel::with_chatter`]: the chatter penalty `ρ_hf` of a smooth design.
//! With an actuator model (`action.lag`, `action.latency_steps`) or a force-rate weight, the
//! input is the command `c_k` and the acting force `F_k` held over step `k` follows the env's
//! actuator, `F_k = (1 − α) F_{k−1} + α c'_k` with `α = 1 − e^{−Δt/τ}` (1 without a lag) and
//! `c'_k = c_{k−1}` under one step of latency (`c_k` otherwise); `F_{k−1}` (and `c_{k−1}`) join
//! the state. The rate limit, a saturation, is left out of the linear design.
//! On envs with driver manoeuvres the lateral acceleration joins `ξ₀` as a Gauss–Markov
//! disturbance through the model's `B_lat` (`lateral_load`).
//! with every signal taken at `k+1`, `s_i` the strut travels and
//! `F_dyn,i = k_t (x_g,i − x_u,i) + c_t (ẋ_g,i − ẋ_u,i)`. Each closed circuit's total content
//! (conserved in the plant, so never driven) leaks at `ε = 2π·0.05 rad/s` so the design model is
//! stable. The comfort and roll-angle weights are the env's reward weights; `ρ` are the swept penalties
//! ([`Penalties`]). States are balanced by their open-loop rms before the Riccati and Lyapunov
//! solves.
use nalgebra::{DMatrix, DVector};

use hisrl_envs::env::{ActionMode, HalfCarEnv, RoadKind};
use hisrl_envs::iso2631::{HighPass, Weighting, WeightingFilter};
use hisrl_envs::metrics::CHATTER_HZ;
use hisrl_envs::roads::{Iso8608Class, Iso8608Config, RoadShaping};
use hisrl_linalg::{dlyap, lq_gain, sample, spectral_radius, RiccatiError, StateSpace};

/// Leak of each circuit's content and decay of nothing else [1/s].
const CONTENT_LEAK: f64 = 2.0 * std::f64::consts::PI * 0.05;

/// Rows of the cost and prediction outputs: a_w, θ̈_w, s_l, s_r, tyre_l, tyre_r, F_l, F_r, θ,
/// ΔF_l, ΔF_r, F_hf,l, F_hf,r.
const OUTPUTS: usize = 13;

/// The first force row `F_l/F_max`.
const FORCE_ROW: usize = 6;

/// The first force-rate row `ΔF_l/F_max`.
const RATE_ROW: usize = 9;

/// The first chatter row `F_hf,l/F_max` (zero without the chatter filter).
const CHATTER_ROW: usize = 11;

/// Weight on the squared relative command that keeps the input weight positive definite when
/// one step of latency takes the command out of every output of its own step [–] (1e-6 of
/// the force penalty's scale: no measurable effect on a design).
const COMMAND_REGULARISER: f64 = 1e-6;

/// Decay rate of the lateral-acceleration model [1/s]: `2π·0.2 Hz`, the 1–5 s over which a
/// driver's ramp, hold and reversal change `a_y` (a judgement, 0.1–0.5 Hz).
const LATERAL_RATE: f64 = 2.0 * std::f64::consts::PI * 0.2;

/// Why an optimal controller could not be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// Only active forces can be state feedback.
    #[error("{0} needs an active-force environment (action.mode = active)")]
    NotActive(&'static str),
    /// The design model is the half car's.
    #[error(transparent)]
    HalfCar(#[from] crate::HalfCarOnly),
    /// A Riccati or Lyapunov equation did not solve.
    #[error(transparent)]
    Riccati(#[from] RiccatiError),
    /// The designed closed loop is not stable on the design model.
    #[error("the closed loop of the design model is unstable (spectral radius {radius})")]
    Unstable {
        /// Largest closed-loop eigenvalue modulus.
        radius: f64,
    },
    /// No chatter penalty searched brings the predicted force above 20 Hz down to the cap.
    #[error("no chatter penalty up to 1e8 holds the predicted force above 20 Hz to {cap} N (reached {reached} N)")]
    ChatterCap {
        /// The cap [N].
        cap: f64,
        /// The least predicted force above 20 Hz reached [N].
        reached: f64,
    },
    /// A chatter penalty that is not a finite number ≥ 0.
    #[error("chatter = {0} is not accepted: a finite number >= 0")]
    ChatterPenalty(f64),
    /// A chatter penalty on a design model without the chatter filter.
    #[error("a chatter penalty needs the design model with the chatter filter (DesignModel::with_chatter)")]
    NoChatterFilter,
    /// A penalty is not a finite positive number.
    #[error("{field} = {value} is not accepted: a finite number > 0")]
    Penalty {
        /// Which penalty.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

/// The penalties a design trades comfort against, in the reward's units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Penalties {
    /// `ρ_s` on the squared strut travels [1/m²].
    pub travel: f64,
    /// `ρ_t` on the squared relative dynamic tyre loads [–].
    pub tyre: f64,
    /// `ρ_u` on the squared relative actuator forces [–].
    pub force: f64,
    /// `ρ_hf` on the squared relative actuator forces above 20 Hz [–] (0: none; > 0 needs
    /// [`DesignModel::with_chatter`]).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub chatter: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl Penalties {
    fn check(&self) -> Result<(), DesignError> {
        for (field, value) in [
            ("travel", self.travel),
            ("tyre", self.tyre),
            ("force", self.force),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(DesignError::Penalty { field, value });
            }
        }
        if !(self.chatter.is_finite() && self.chatter >= 0.0) {
            return Err(DesignError::ChatterPenalty(self.chatter));
        }
        Ok(())
    }
}

/// The stationary rms response the design model predicts for a gain (at the control
/// instants, as the metrics sample it).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Predicted {
    /// RMS of the Wk-weighted body heave acceleration [m/s²].
    pub rms_acc_w: f64,
    /// RMS of the We-weighted roll acceleration [rad/s²].
    pub rms_roll_acc_w: f64,
    /// RMS strut travel over both struts [m].
    pub rms_travel: f64,
    /// RMS relative dynamic tyre load over both tyres [–].
    pub rms_tyre_dyn: f64,
    /// RMS actuator force over both struts [N].
    pub rms_force: f64,
    /// RMS actuator force above 20 Hz over both struts [N] (design models with the chatter
    /// filter only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_force_hf: Option<f64>,
}

/// Where each block of the design state sits.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Blocks {
    /// Plant states.
    pub n: usize,
    /// Road states.
    pub nr: usize,
    /// The lateral-acceleration state, after the road's, when the env has driver manoeuvres.
    pub lateral: Option<usize>,
    /// The actuator's states `[F_l, F_r]` of the previous step (then `[c_l, c_r]` under
    /// latency), after the filters', when the design models an actuator.
    pub actuator: Option<usize>,
    /// The chatter filter's states (two per strut), last, in [`DesignModel::with_chatter`].
    pub chatter: Option<usize>,
    /// All states.
    pub m: usize,
}

/// The sampled design model of one env.
#[derive(Clone, Debug)]
pub struct DesignModel {
    /// State transition (balanced coordinates).
    pub(crate) a: DMatrix<f64>,
    /// Input matrix (balanced, per N).
    pub(crate) b: DMatrix<f64>,
    /// Road noise covariance per step (balanced).
    pub(crate) noise: DMatrix<f64>,
    /// Physical design state per balanced unit: `ξ_phys = t ∘ ξ`.
    pub(crate) t: DVector<f64>,
    /// Output rows at `k+1` over `[ξ_k; u_k]` (balanced): a_w, θ̈_w, s_l, s_r, tyre_l, tyre_r,
    /// u_l, u_r, θ.
    outputs: DMatrix<f64>,
    /// Their noise part over the step's noise `w₀` (pre-scaled coordinates of `ξ₀`).
    outputs_noise: DMatrix<f64>,
    /// Step noise covariance of `ξ₀` (pre-scaled).
    noise0: DMatrix<f64>,
    /// Cost weights of the reward's own rows: a_w, θ̈_w, θ, ΔF.
    comfort: [f64; 4],
    /// The continuous plant-and-road model `[A₀ | B₀]` over `ξ₀` in physical units
    /// (measurement rows of the filters).
    pub(crate) continuous: StateSpace,
    pub(crate) blocks: Blocks,
    /// Road model in physical coordinates.
    pub(crate) road: RoadShaping,
    /// Largest force per strut [N].
    pub(crate) max_force: f64,
    /// Weight of the squared relative command in the input weight (non-zero only under
    /// latency, [`COMMAND_REGULARISER`]).
    command_weight: f64,
}

impl DesignModel {
    /// The design model of `env` with the metrics' weightings (Wk heave, We roll).
    pub fn new(env: &HalfCarEnv) -> Result<Self, DesignError> {
        Self::build(env, Self::weightings(env), false)
    }

    /// The design model of `env` with the metrics' weightings and the chatter filter: the
    /// high-pass `rms_force_hf` reads the acting force through ([`CHATTER_HZ`]), so a design can
    /// penalise and predict the force above 20 Hz.
    pub fn with_chatter(env: &HalfCarEnv) -> Result<Self, DesignError> {
        Self::build(env, Self::weightings(env), true)
    }

    /// The design model with the given discrete heave and roll weighting filters (a test can
    /// hand it a wrong one).
    pub fn with_weightings(
        env: &HalfCarEnv,
        weightings: [StateSpace; 2],
    ) -> Result<Self, DesignError> {
        Self::build(env, weightings, false)
    }

    /// The metrics' Wk heave and We roll weightings at the env's control rate.
    fn weightings(env: &HalfCarEnv) -> [StateSpace; 2] {
        let fs = 1.0 / env.config().episode.control_dt;
        [
            WeightingFilter::new(Weighting::Wk, fs).state_space(),
            WeightingFilter::new(Weighting::We, fs).state_space(),
        ]
    }

    fn build(
        env: &HalfCarEnv,
        [wk, we]: [StateSpace; 2],
        chatter: bool,
    ) -> Result<Self, DesignError> {
        let cfg = env.config();
        if cfg.action.mode != ActionMode::Active {
            return Err(DesignError::NotActive("an optimal controller"));
        }
        let model = crate::half_car(env, "an optimal controller")?.model();
        let lin = model.linear_model();
        let lay = model.layout().clone();
        let (n, nq) = (lin.a.nrows(), lay.n_q);
        let road = road_model(env);
        let nr = road.a.nrows();
        let lateral = lateral_load(env, model.config().vehicle.gravity);
        let m0 = n + nr + usize::from(lateral.is_some());
        let (nk, ne) = (wk.a.nrows(), we.a.nrows());
        let m = m0 + nk + ne;
        // continuous plant and road, physical units
        let mut f = DMatrix::<f64>::zeros(m0, m0);
        f.view_mut((0, 0), (n, n)).copy_from(&lin.a);
        let road_in =
            lin.b_road.columns(0, 2) * &road.height + lin.b_road.columns(2, 2) * &road.rate;
        f.view_mut((0, n), (n, nr)).copy_from(&road_in);
        for circuit in model.circuit_nodes() {
            let k = circuit.len() as f64;
            for &i in &circuit {
                for &j in &circuit {
                    f[(lay.content() + i, lay.content() + j)] -= CONTENT_LEAK / k;
                }
            }
        }
        f.view_mut((n, n), (nr, nr)).copy_from(&road.a);
        let mut g = DMatrix::<f64>::zeros(m0, 2);
        g.view_mut((0, 0), (n, 2)).copy_from(&lin.b_u);
        let nw = road.g.ncols();
        let mut gw = DMatrix::<f64>::zeros(m0, nw + usize::from(lateral.is_some()));
        gw.view_mut((n, 0), (nr, nw)).copy_from(&road.g);
        if let Some(sigma) = lateral {
            let l = n + nr;
            for r in 0..n {
                f[(r, l)] = lin.b_lat[r];
            }
            f[(l, l)] = -LATERAL_RATE;
            gw[(l, nw)] = sigma * (2.0 * LATERAL_RATE).sqrt();
        }
        // pre-scale: the plant by its natural scales, the road by 1 cm, a_y by 1 m/s²
        let mut pre = model.error_scales();
        pre.extend(std::iter::repeat_n(1e-2, nr));
        pre.extend(lateral.map(|_| 1.0));
        let pre = DVector::from_vec(pre);
        let fs = DMatrix::from_fn(m0, m0, |r, c| f[(r, c)] * pre[c] / pre[r]);
        let gs = DMatrix::from_fn(m0, 2, |r, c| g[(r, c)] / pre[r]);
        let gws = DMatrix::from_fn(m0, gw.ncols(), |r, c| gw[(r, c)] / pre[r]);
        let sampled = sample(&fs, &gs, &gws, cfg.episode.control_dt);
        let (phi, gamma) = (&sampled.a, &sampled.b);
        // a row over physical ξ₀ at k+1 as (over pre-scaled ξ₀,k, over u_k, over w₀)
        let next = |row: &[f64], direct: [f64; 2]| {
            let o = DMatrix::from_fn(1, m0, |_, c| row[c] * pre[c]);
            let mut over_u = &o * gamma;
            over_u[(0, 0)] += direct[0];
            over_u[(0, 1)] += direct[1];
            (&o * phi, over_u, o)
        };
        // the discrete augmented model (pre-scaled plant and road, filter states as they are)
        let mut a = DMatrix::<f64>::zeros(m, m);
        let mut b = DMatrix::<f64>::zeros(m, 2);
        let mut spread = DMatrix::<f64>::zeros(m, m0);
        a.view_mut((0, 0), (m0, m0)).copy_from(phi);
        b.view_mut((0, 0), (m0, 2)).copy_from(gamma);
        spread.view_mut((0, 0), (m0, m0)).fill_with_identity();
        let mut outputs = DMatrix::<f64>::zeros(OUTPUTS, m + 2);
        let mut outputs_noise = DMatrix::<f64>::zeros(OUTPUTS, m0);
        for (k, (off, sys, row)) in [(m0, &wk, nq), (m0 + nk, &we, nq + 1)]
            .into_iter()
            .enumerate()
        {
            let acc: Vec<f64> = f.row(row).iter().copied().collect();
            let (ax, au, aw) = next(&acc, [g[(row, 0)], g[(row, 1)]]);
            let nz = sys.a.nrows();
            a.view_mut((off, 0), (nz, m0)).copy_from(&(&sys.b * &ax));
            a.view_mut((off, off), (nz, nz)).copy_from(&sys.a);
            b.view_mut((off, 0), (nz, 2)).copy_from(&(&sys.b * &au));
            spread
                .view_mut((off, 0), (nz, m0))
                .copy_from(&(&sys.b * &aw));
            let d = sys.d[(0, 0)];
            outputs.view_mut((k, 0), (1, m0)).copy_from(&(&ax * d));
            outputs.view_mut((k, off), (1, nz)).copy_from(&sys.c);
            outputs.view_mut((k, m), (1, 2)).copy_from(&(&au * d));
            outputs_noise.row_mut(k).copy_from(&(&aw * d));
        }
        let vehicle = &model.config().vehicle;
        let f0 = vehicle.static_tyre_loads();
        let (kt, ct) = (vehicle.tyre.stiffness, vehicle.tyre.damping);
        let fmax = cfg.action.max_force;
        for i in 0..2 {
            let mut travel = vec![0.0; m0];
            for (k, jk) in model.strut_jacobian()[i].iter().enumerate() {
                travel[k] = *jk;
            }
            let mut tyre = vec![0.0; m0];
            for c in 0..nr {
                tyre[n + c] = (kt * road.height[(i, c)] + ct * road.rate[(i, c)]) / f0[i];
            }
            tyre[2 + i] -= kt / f0[i];
            tyre[nq + 2 + i] -= ct / f0[i];
            for (r, row) in [(2 + i, travel), (4 + i, tyre)] {
                let (ox, ou, ow) = next(&row, [0.0; 2]);
                outputs.view_mut((r, 0), (1, m0)).copy_from(&ox);
                outputs.view_mut((r, m), (1, 2)).copy_from(&ou);
                outputs_noise.row_mut(r).copy_from(&ow);
            }
            outputs[(FORCE_ROW + i, m + i)] = 1.0 / fmax;
        }
        let mut roll = vec![0.0; m0];
        roll[1] = 1.0;
        let (ox, ou, ow) = next(&roll, [0.0; 2]);
        outputs.view_mut((8, 0), (1, m0)).copy_from(&ox);
        outputs.view_mut((8, m), (1, 2)).copy_from(&ou);
        outputs_noise.row_mut(8).copy_from(&ow);
        let noise = &spread * &sampled.noise * spread.transpose();
        let actuator = Actuator::of(env);
        let mut model = Augmented {
            a,
            b,
            noise,
            outputs,
        };
        if let Some(act) = actuator {
            model = act.augment(&model, fmax);
        }
        let chatter = chatter.then_some(model.a.nrows());
        if chatter.is_some() {
            let fs = 1.0 / cfg.episode.control_dt;
            let hp = HighPass::new(CHATTER_HZ.min(0.4 * fs), fs).state_space();
            model = augment_chatter(&hp, &model);
        }
        let Augmented {
            a,
            b,
            noise,
            outputs,
        } = model;
        let m = a.nrows();
        // balance by the open-loop rms of each state (unexcited states keep scale 1)
        let open = dlyap(&a, &noise)?;
        let bal = DVector::from_fn(m, |i, _| {
            let v = open[(i, i)];
            if v > 0.0 && v.is_finite() {
                v.sqrt()
            } else {
                1.0
            }
        });
        let peak = bal.max();
        let bal = bal.map(|v| v.max(peak * 1e-9));
        let a = DMatrix::from_fn(m, m, |r, c| a[(r, c)] * bal[c] / bal[r]);
        let b = DMatrix::from_fn(m, 2, |r, c| b[(r, c)] / bal[r]);
        let noise = DMatrix::from_fn(m, m, |r, c| noise[(r, c)] / (bal[r] * bal[c]));
        let outputs = DMatrix::from_fn(OUTPUTS, m + 2, |r, c| {
            outputs[(r, c)] * if c < m { bal[c] } else { 1.0 }
        });
        let mut t = DVector::from_element(m, 1.0);
        for i in 0..m {
            t[i] = bal[i] * if i < m0 { pre[i] } else { 1.0 };
        }
        let w = &cfg.reward;
        Ok(Self {
            a,
            b,
            noise,
            t,
            outputs,
            outputs_noise,
            noise0: sampled.noise.clone(),
            comfort: [
                w.w_acc,
                w.w_roll * w.k_rx * w.k_rx,
                w.w_roll_angle,
                w.w_rate,
            ],
            continuous: StateSpace {
                a: f,
                b: g,
                c: DMatrix::zeros(0, m0),
                d: DMatrix::zeros(0, 2),
            },
            blocks: Blocks {
                n,
                nr,
                lateral: lateral.map(|_| n + nr),
                actuator: actuator.map(|_| m0 + nk + ne),
                chatter,
                m,
            },
            road,
            max_force: fmax,
            command_weight: if actuator.is_some_and(|a| a.latency) {
                COMMAND_REGULARISER
            } else {
                0.0
            },
        })
    }

    /// The optimal gain `u = −K ξ` (balanced coordinates, `2 × m`) for `penalties`.
    pub fn gain(&self, penalties: &Penalties) -> Result<DMatrix<f64>, DesignError> {
        penalties.check()?;
        if penalties.chatter > 0.0 && self.blocks.chatter.is_none() {
            return Err(DesignError::NoChatterFilter);
        }
        let m = self.blocks.m;
        let weights = [
            self.comfort[0],
            self.comfort[1],
            penalties.travel,
            penalties.travel,
            penalties.tyre,
            penalties.tyre,
            penalties.force,
            penalties.force,
            self.comfort[2],
            self.comfort[3],
            self.comfort[3],
            penalties.chatter,
            penalties.chatter,
        ];
        let q = (0..OUTPUTS).fold(DMatrix::<f64>::zeros(m + 2, m + 2), |acc, r| {
            let o = self.outputs.row(r);
            acc + o.transpose() * o * weights[r]
        });
        let r = q.view((m, m), (2, 2)).into_owned()
            + DMatrix::<f64>::identity(2, 2)
                * (self.command_weight * penalties.force / self.max_force.powi(2));
        let gain = lq_gain(
            &self.a,
            &self.b,
            &q.view((0, 0), (m, m)).into_owned(),
            &r,
            &q.view((0, m), (m, 2)).into_owned(),
        )?;
        let radius = spectral_radius(&(&self.a - &self.b * &gain));
        if radius >= 1.0 {
            return Err(DesignError::Unstable { radius });
        }
        Ok(gain)
    }

    /// The stationary response under `u = −K ξ` with the true state (`K = 0`: uncontrolled).
    pub fn predict(&self, gain: &DMatrix<f64>) -> Result<Predicted, DesignError> {
        self.predict_estimated(gain, None)
    }

    /// The stationary response under `u = −K ξ̂`, `ξ̂` the current estimate of a Kalman filter
    /// of gain `L` on measurement rows `C` (normalised to unit noise), or the true state. With
    /// the estimation error `e = ξ − ξ̂`:
    /// `ξ' = (A − BK) ξ + BK e + w`, `e' = (I − LC)(A e + w) − L v'`, and every output at
    /// `k+1` is `(O_x − O_u K) ξ + O_u K e` plus its part of the step's noise.
    pub(crate) fn predict_estimated(
        &self,
        gain: &DMatrix<f64>,
        filter: Option<(&DMatrix<f64>, &DMatrix<f64>)>,
    ) -> Result<Predicted, DesignError> {
        let m = self.blocks.m;
        let closed = &self.a - &self.b * gain;
        let (p, mm) = match filter {
            None => (dlyap(&closed, &self.noise)?, m),
            Some((l, c)) => {
                let eye = DMatrix::<f64>::identity(m, m);
                let ilc = &eye - l * c;
                let mut s = DMatrix::<f64>::zeros(2 * m, 2 * m);
                s.view_mut((0, 0), (m, m)).copy_from(&closed);
                s.view_mut((0, m), (m, m)).copy_from(&(&self.b * gain));
                s.view_mut((m, m), (m, m)).copy_from(&(&ilc * &self.a));
                let mut spread = DMatrix::<f64>::zeros(2 * m, m);
                spread.view_mut((0, 0), (m, m)).copy_from(&eye);
                spread.view_mut((m, 0), (m, m)).copy_from(&ilc);
                let noise = &spread * &self.noise * spread.transpose() + {
                    let mut lv = DMatrix::<f64>::zeros(2 * m, l.ncols());
                    lv.view_mut((m, 0), (m, l.ncols())).copy_from(l);
                    &lv * lv.transpose()
                };
                (dlyap(&s, &noise)?, 2 * m)
            }
        };
        let var = |row: usize| {
            let o = self.outputs.row(row);
            let ou_k = o.columns(m, 2) * gain;
            let mut eff = DMatrix::<f64>::zeros(1, mm);
            eff.view_mut((0, 0), (1, m))
                .copy_from(&(o.columns(0, m) - &ou_k));
            if mm > m {
                eff.view_mut((0, m), (1, m)).copy_from(&ou_k);
            }
            let ow = self.outputs_noise.row(row);
            ((&eff * &p * eff.transpose())[(0, 0)] + (ow * &self.noise0 * ow.transpose())[(0, 0)])
                .max(0.0)
        };
        let pair = |r: usize| (0.5 * (var(r) + var(r + 1))).sqrt();
        Ok(Predicted {
            rms_acc_w: var(0).sqrt(),
            rms_roll_acc_w: var(1).sqrt(),
            rms_travel: pair(2),
            rms_tyre_dyn: pair(4),
            rms_force: pair(FORCE_ROW) * self.max_force,
            rms_force_hf: self
                .blocks
                .chatter
                .map(|_| pair(CHATTER_ROW) * self.max_force),
        })
    }

    /// The zero gain (the uncontrolled suspension).
    pub fn zero_gain(&self) -> DMatrix<f64> {
        DMatrix::zeros(2, self.blocks.m)
    }
}

/// The env's actuator as the design models it: the share `α` of the way to its command the
/// force moves per step and whether the command waits one step.
#[derive(Clone, Copy, Debug)]
struct Actuator {
    follow: f64,
    latency: bool,
}

impl Actuator {
    /// The actuator of `env`, `None` when the force is the command at once and no force-rate
    /// weight asks for the previous force (the design is then the plain model).
    fn of(env: &HalfCarEnv) -> Option<Self> {
        let cfg = env.config();
        let latency = cfg.action.latency_steps > 0;
        if cfg.action.lag.is_none() && !latency && cfg.reward.w_rate == 0.0 {
            return None;
        }
        let follow = cfg
            .action
            .lag
            .map_or(1.0, |tau| 1.0 - (-cfg.episode.control_dt / tau).exp());
        Some(Self { follow, latency })
    }

    /// States it adds: the previous force, and the previous command under latency.
    fn states(&self) -> usize {
        if self.latency {
            4
        } else {
            2
        }
    }

    /// `model` over `[ξ; F_{k−1}; (c_{k−1})]` and the command, from
    /// the one over `ξ` and the acting force: `F_k = E x_act + e c_k`, then every row's force
    /// columns `O_u` become `O_u E` on the actuator states and `O_u e` on the command, and the
    /// rate rows `(F_k − F_{k−1})/F_max` are added (`fmax` [N]).
    fn augment(&self, model: &Augmented, fmax: f64) -> Augmented {
        let Augmented {
            a,
            b,
            noise,
            outputs,
        } = model;
        let m = a.nrows();
        let na = self.states();
        let mm = m + na;
        let alpha = self.follow;
        // F_k = e_x x_act + e_c c_k
        let mut e_x = DMatrix::<f64>::zeros(2, na);
        let mut e_c = DMatrix::<f64>::zeros(2, 2);
        for i in 0..2 {
            e_x[(i, i)] = 1.0 - alpha;
            if self.latency {
                e_x[(i, 2 + i)] = alpha;
            } else {
                e_c[(i, i)] = alpha;
            }
        }
        let mut a2 = DMatrix::<f64>::zeros(mm, mm);
        let mut b2 = DMatrix::<f64>::zeros(mm, 2);
        a2.view_mut((0, 0), (m, m)).copy_from(a);
        a2.view_mut((0, m), (m, na)).copy_from(&(b * &e_x));
        a2.view_mut((m, m), (2, na)).copy_from(&e_x);
        b2.view_mut((0, 0), (m, 2)).copy_from(&(b * &e_c));
        b2.view_mut((m, 0), (2, 2)).copy_from(&e_c);
        if self.latency {
            b2.view_mut((m + 2, 0), (2, 2)).fill_with_identity();
        }
        let mut noise2 = DMatrix::<f64>::zeros(mm, mm);
        noise2.view_mut((0, 0), (m, m)).copy_from(noise);
        let mut out = DMatrix::<f64>::zeros(OUTPUTS, mm + 2);
        for r in 0..outputs.nrows() {
            let o_u = outputs.view((r, m), (1, 2));
            out.view_mut((r, 0), (1, m))
                .copy_from(&outputs.view((r, 0), (1, m)));
            out.view_mut((r, m), (1, na)).copy_from(&(o_u * &e_x));
            out.view_mut((r, mm), (1, 2)).copy_from(&(o_u * &e_c));
        }
        for i in 0..2 {
            let r = RATE_ROW + i;
            for k in 0..na {
                out[(r, m + k)] = e_x[(i, k)] / fmax;
            }
            out[(r, m + i)] -= 1.0 / fmax;
            for k in 0..2 {
                out[(r, mm + k)] = e_c[(i, k)] / fmax;
            }
        }
        Augmented {
            a: a2,
            b: b2,
            noise: noise2,
            outputs: out,
        }
    }
}

/// `model` with the chatter filter `hp` on each strut's acting force
/// appended: `z_{k+1} = A_h z_k + B_h y_k`, `F_hf,k = C_h z_k + D_h y_k` with `y_k = F_k/F_max`
/// the force row over `[ξ_k; u_k]`, and the chatter rows filled.
fn augment_chatter(hp: &StateSpace, model: &Augmented) -> Augmented {
    let Augmented {
        a,
        b,
        noise,
        outputs,
    } = model;
    let m = a.nrows();
    let nz = hp.a.nrows();
    let mm = m + 2 * nz;
    let mut a2 = DMatrix::<f64>::zeros(mm, mm);
    let mut b2 = DMatrix::<f64>::zeros(mm, 2);
    let mut noise2 = DMatrix::<f64>::zeros(mm, mm);
    a2.view_mut((0, 0), (m, m)).copy_from(a);
    b2.view_mut((0, 0), (m, 2)).copy_from(b);
    noise2.view_mut((0, 0), (m, m)).copy_from(noise);
    let mut out = DMatrix::<f64>::zeros(OUTPUTS, mm + 2);
    out.view_mut((0, 0), (OUTPUTS, m))
        .copy_from(&outputs.view((0, 0), (OUTPUTS, m)));
    out.view_mut((0, mm), (OUTPUTS, 2))
        .copy_from(&outputs.view((0, m), (OUTPUTS, 2)));
    let d = hp.d[(0, 0)];
    for i in 0..2 {
        let off = m + nz * i;
        let o_x = outputs.view((FORCE_ROW + i, 0), (1, m));
        let o_u = outputs.view((FORCE_ROW + i, m), (1, 2));
        a2.view_mut((off, 0), (nz, m)).copy_from(&(&hp.b * o_x));
        a2.view_mut((off, off), (nz, nz)).copy_from(&hp.a);
        b2.view_mut((off, 0), (nz, 2)).copy_from(&(&hp.b * o_u));
        let r = CHATTER_ROW + i;
        out.view_mut((r, 0), (1, m)).copy_from(&(o_x * d));
        out.view_mut((r, off), (1, nz)).copy_from(&hp.c);
        out.view_mut((r, mm), (1, 2)).copy_from(&(o_u * d));
    }
    Augmented {
        a: a2,
        b: b2,
        noise: noise2,
        outputs: out,
    }
}

/// The discrete design model before balancing, as it grows by the actuator's and the chatter
/// filter's states: `x_{k+1} = a x_k + b u_k + w` (`cov w = noise`), outputs
/// `outputs · [x_k; u_k]` (`OUTPUTS` rows); its states are `a.nrows()`.
struct Augmented {
    /// State transition.
    a: DMatrix<f64>,
    /// Input matrix.
    b: DMatrix<f64>,
    /// Process noise covariance.
    noise: DMatrix<f64>,
    /// Output rows over `[x; u]`.
    outputs: DMatrix<f64>,
}

/// The rms lateral acceleration [m/s²] the design models when the env's episodes carry driver
/// manoeuvres, as a Gauss–Markov process `ȧ_y = −λ a_y + σ √(2λ) w`: the mean of the drawn
/// peak `g` range (or the steady `lateral_g`) times √(share of episodes that turn) — a
/// judgement of its size, not a model of a manoeuvre's shape. `None`: no lateral load.
fn lateral_load(env: &HalfCarEnv, g: f64) -> Option<f64> {
    let r = &env.config().road;
    let sigma = match r.kind {
        RoadKind::Cornering | RoadKind::Fishhook => g * r.lateral_g,
        RoadKind::Road if r.manoeuvre_probability > 0.0 => {
            g * 0.5 * (r.manoeuvre_g[0] + r.manoeuvre_g[1]) * r.manoeuvre_probability.sqrt()
        }
        _ => return None,
    };
    (sigma > 0.0).then_some(sigma)
}

/// The road the env's episodes drive on as a linear model: its first class, mean speed and
/// coherence (bump and flat envs: class C at their speed). The state-feedback gain does not
/// depend on the road's intensity; the Kalman filters' gains and the predictions do (the road
/// noise against the sensors' and the model error).
fn road_model(env: &HalfCarEnv) -> RoadShaping {
    let r = &env.config().road;
    let class = match r.kind {
        RoadKind::Road => r.classes.first().copied().unwrap_or(Iso8608Class::C),
        _ => Iso8608Class::C,
    };
    let speed = 0.5 * (r.speed[0] + r.speed[1]);
    Iso8608Config {
        class,
        coherence: r.coherence,
        ..Iso8608Config::default()
    }
    .shaping(speed)
}
