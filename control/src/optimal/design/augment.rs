//! The design model grown by the states of what acts between the command and the metrics: the
//! env's actuator (lag, latency and the force-rate rows) and the chatter filter on the acting
//! force.
use nalgebra::DMatrix;

use super::rows::{CHATTER, FORCE, OUTPUTS, RATE};
use hisrl_envs::env::SuspensionEnv;
use hisrl_linalg::StateSpace;

/// The env's actuator as the design models it: the share `α` of the way to its command the
/// force moves per step and whether the command waits one step.
#[derive(Clone, Copy, Debug)]
pub(super) struct Actuator {
    /// `α = 1 − e^{−Δt/τ}`, 1 without a lag [–].
    follow: f64,
    /// Whether the command acts one step late.
    pub(super) latency: bool,
}

impl Actuator {
    /// The actuator of `env`, `None` when the force is the command at once and no force-rate
    /// weight asks for the previous force (the design is then the plain model).
    pub(super) fn of(env: &SuspensionEnv) -> Option<Self> {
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
    pub(super) fn augment(&self, model: &Augmented, fmax: f64) -> Augmented {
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
            let r = RATE + i;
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
pub(super) fn augment_chatter(hp: &StateSpace, model: &Augmented) -> Augmented {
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
        let o_x = outputs.view((FORCE + i, 0), (1, m));
        let o_u = outputs.view((FORCE + i, m), (1, 2));
        a2.view_mut((off, 0), (nz, m)).copy_from(&(&hp.b * o_x));
        a2.view_mut((off, off), (nz, nz)).copy_from(&hp.a);
        b2.view_mut((off, 0), (nz, 2)).copy_from(&(&hp.b * o_u));
        let r = CHATTER + i;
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
pub(super) struct Augmented {
    /// State transition.
    pub(super) a: DMatrix<f64>,
    /// Input matrix.
    pub(super) b: DMatrix<f64>,
    /// Process noise covariance.
    pub(super) noise: DMatrix<f64>,
    /// Output rows over `[x; u]`.
    pub(super) outputs: DMatrix<f64>,
}
