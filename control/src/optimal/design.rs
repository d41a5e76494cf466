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
//! ā_k = (v_{k+1} − v_k)/Δt = C_v (ξ₀,k+1 − ξ₀,k)/Δt   (body heave / roll: the step's mean acceleration)
//! z_{k+1} = A_z z_k + B_z ā_k,  y_{k+1} = C_z z_k + D_z ā_k   (Wk heave, We roll)
//! cost_k = w_acc a_w² + w_roll (k_rx θ̈_w)² + w_θ θ² + ρ_s Σ s_i² + ρ_t Σ (F_dyn,i/F_t0,i)²
//!          + ρ_u Σ (F_i/F_max)² + w_rate Σ (ΔF_i/F_max)² + ρ_hf Σ (F_hf,i/F_max)²
//! ```
//! with every signal taken at `k+1` (the rows of [`rows`]), `s_i` the strut travels and
//! `F_dyn,i = k_t (x_g,i − x_u,i) + c_t (ẋ_g,i − ẋ_u,i)`. The comfort and roll-angle weights are
//! the env's reward weights; `ρ` are the swept penalties ([`Penalties`]).
//!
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
//! Each closed circuit's total content (conserved in the plant, so never driven) leaks at
//! `ε = 2π·0.05 rad/s` so the design model is stable. States are balanced by their open-loop
//! rms before the Riccati and Lyapunov solves.
//!
//! With band-limited sensors (`observation.noise.*_bandwidth`) each filtered signal's
//! first-order low-pass joins `ξ₀` as a state (`sensors.rs`), and `lqg` reads it.
//! The parts: the continuous model (`continuous.rs`), its sampled form with the weighting
//! filters and the output rows (`outputs.rs`, `rows.rs`), the actuator's and the chatter
//! filter's states (`augment.rs`), the prediction (`predict.rs`), the penalties and the errors.
use nalgebra::{DMatrix, DVector};

pub use error::DesignError;
pub use penalties::Penalties;
pub use predict::Predicted;
pub(crate) use sensors::{SensedSignal, SensorStates};

use augment::{augment_chatter, Actuator, Augmented};
use continuous::Continuous;
use hisrl_envs::env::{ActionMode, SuspensionEnv};
use hisrl_envs::iso2631::{HighPass, Weighting, WeightingFilter};
use hisrl_envs::metrics::CHATTER_HZ;
use hisrl_envs::roads::RoadShaping;
use hisrl_linalg::{dlyap, lq_gain, spectral_radius, StateSpace};

mod augment;
mod continuous;
mod error;
mod outputs;
mod penalties;
mod predict;
mod rows;
mod sensors;

/// Weight on the squared relative command that keeps the input weight positive definite when
/// one step of latency takes the command out of every output of its own step [–] (1e-6 of
/// the force penalty's scale: no measurable effect on a design).
const COMMAND_REGULARISER: f64 = 1e-6;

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
    /// Output rows at `k+1` over `[ξ_k; u_k]` (balanced), [`rows`].
    outputs: DMatrix<f64>,
    /// Their noise part over the step's noise `w₀` (pre-scaled coordinates of `ξ₀`).
    outputs_noise: DMatrix<f64>,
    /// Step noise covariance of `ξ₀` (pre-scaled).
    noise0: DMatrix<f64>,
    /// Cost weights of the reward's own rows: a_w, θ̈_w, θ, ΔF.
    comfort: [f64; 4],
    /// The env reward's weight on each output row (its step cost, [`Predicted::step_cost`]).
    reward_weights: [f64; rows::OUTPUTS],
    /// The continuous plant-and-road model `[A₀ | B₀]` over `ξ₀` in physical units
    /// (measurement rows of the filters).
    pub(crate) continuous: StateSpace,
    pub(crate) blocks: Blocks,
    /// Road model in physical coordinates.
    pub(crate) road: RoadShaping,
    /// The sensors' filter states in `ξ₀` (`None`: the env filters no sensor).
    pub(crate) sensors: Option<SensorStates>,
    /// Largest force per strut [N].
    pub(crate) max_force: f64,
    /// Weight of the squared relative command in the input weight (non-zero only under
    /// latency, [`COMMAND_REGULARISER`]).
    command_weight: f64,
}

impl DesignModel {
    /// The design model of `env` with the metrics' weightings (Wk heave, We roll).
    pub fn new(env: &SuspensionEnv) -> Result<Self, DesignError> {
        Self::build(env, Self::weightings(env), false)
    }

    /// The design model of `env` with the metrics' weightings and the chatter filter: the
    /// high-pass `rms_force_hf` reads the acting force through ([`CHATTER_HZ`]), so a design can
    /// penalise and predict the force above 20 Hz.
    pub fn with_chatter(env: &SuspensionEnv) -> Result<Self, DesignError> {
        Self::build(env, Self::weightings(env), true)
    }

    /// The design model with the given discrete heave and roll weighting filters (a test can
    /// hand it a wrong one).
    pub fn with_weightings(
        env: &SuspensionEnv,
        weightings: [StateSpace; 2],
    ) -> Result<Self, DesignError> {
        Self::build(env, weightings, false)
    }

    /// The metrics' Wk heave and We roll weightings at the env's control rate.
    fn weightings(env: &SuspensionEnv) -> [StateSpace; 2] {
        let fs = 1.0 / env.config().episode.control_dt;
        [
            WeightingFilter::new(Weighting::Wk, fs).state_space(),
            WeightingFilter::new(Weighting::We, fs).state_space(),
        ]
    }

    /// The continuous model sampled, the weighting filters, the actuator's and (with
    /// `chatter`) the chatter filter's states appended, then balanced.
    fn build(
        env: &SuspensionEnv,
        [wk, we]: [StateSpace; 2],
        chatter: bool,
    ) -> Result<Self, DesignError> {
        let cfg = env.config();
        if cfg.action.mode != ActionMode::Active {
            return Err(DesignError::NotActive("an optimal controller"));
        }
        let model = crate::half_car(env, "an optimal controller")?.model();
        let plant = Continuous::of(env, model);
        let sampled = plant.sample(cfg.episode.control_dt);
        let fmax = cfg.action.max_force;
        let (mut discrete, outputs_noise) = outputs::discretise(
            &plant,
            &sampled,
            model,
            [&wk, &we],
            (cfg.episode.control_dt, fmax),
        );
        let filtered = discrete.a.nrows();
        let actuator = Actuator::of(env);
        if let Some(act) = actuator {
            discrete = act.augment(&discrete, fmax);
        }
        let chatter = chatter.then_some(discrete.a.nrows());
        if chatter.is_some() {
            let fs = 1.0 / cfg.episode.control_dt;
            let hp = HighPass::new(CHATTER_HZ.min(0.4 * fs), fs).state_space();
            discrete = augment_chatter(&hp, &discrete);
        }
        let (
            Augmented {
                a,
                b,
                noise,
                outputs,
            },
            t,
        ) = balance(discrete, &plant.pre)?;
        let m = a.nrows();
        let w = &cfg.reward;
        let comfort = [
            w.w_acc,
            w.w_roll * w.k_rx * w.k_rx,
            w.w_roll_angle,
            w.w_rate,
        ];
        let Continuous {
            f,
            g,
            n,
            nr,
            lateral,
            m0,
            road,
            sensors,
            ..
        } = plant;
        Ok(Self {
            a,
            b,
            noise,
            t,
            outputs,
            outputs_noise,
            noise0: sampled.noise,
            comfort,
            reward_weights: row_weights(comfort, &Penalties::of_reward(w)),
            continuous: StateSpace {
                a: f,
                b: g,
                c: DMatrix::zeros(0, m0),
                d: DMatrix::zeros(0, 2),
            },
            blocks: Blocks {
                n,
                nr,
                lateral: lateral.then_some(n + nr),
                actuator: actuator.map(|_| filtered),
                chatter,
                m,
            },
            road,
            sensors,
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
        let weights = row_weights(self.comfort, penalties);
        let q = (0..rows::OUTPUTS).fold(DMatrix::<f64>::zeros(m + 2, m + 2), |acc, r| {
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

    /// The zero gain (the uncontrolled suspension).
    pub fn zero_gain(&self) -> DMatrix<f64> {
        DMatrix::zeros(2, self.blocks.m)
    }
}

/// The cost weight of each output row: the reward's `comfort` weights (a_w, θ̈_w, θ, ΔF) and
/// the design's `penalties`.
fn row_weights(comfort: [f64; 4], penalties: &Penalties) -> [f64; rows::OUTPUTS] {
    let mut weights = [0.0; rows::OUTPUTS];
    weights[rows::ACC_W] = comfort[0];
    weights[rows::ROLL_ACC_W] = comfort[1];
    weights[rows::ROLL_ANGLE] = comfort[2];
    for i in 0..2 {
        weights[rows::TRAVEL + i] = penalties.travel;
        weights[rows::TYRE + i] = penalties.tyre;
        weights[rows::FORCE + i] = penalties.force;
        weights[rows::RATE + i] = comfort[3];
        weights[rows::CHATTER + i] = penalties.chatter;
    }
    weights
}

/// `model` in balanced coordinates, each state divided by its open-loop rms (unexcited states
/// keep scale 1, none below 1e-9 of the largest), and the physical unit of each balanced state
/// (`pre`: the pre-scaling of the states of `ξ₀`, which come first).
fn balance(model: Augmented, pre: &DVector<f64>) -> Result<(Augmented, DVector<f64>), DesignError> {
    let Augmented {
        a,
        b,
        noise,
        outputs,
    } = model;
    let m = a.nrows();
    let m0 = pre.len();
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
    let outputs = DMatrix::from_fn(rows::OUTPUTS, m + 2, |r, c| {
        outputs[(r, c)] * if c < m { bal[c] } else { 1.0 }
    });
    let mut t = DVector::from_element(m, 1.0);
    for i in 0..m {
        t[i] = bal[i] * if i < m0 { pre[i] } else { 1.0 };
    }
    let model = Augmented {
        a,
        b,
        noise,
        outputs,
    };
    Ok((model, t))
}
