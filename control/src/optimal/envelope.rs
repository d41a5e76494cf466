//! The LQ performance envelope (Hrovat 1997, Automatica 33(10); Tseng & Hrovat 2015, VSD
//! 53(7)): `h2` designs over the travel and tyre penalties with the comfort, travel and tyre load
//! the design model predicts for each (estimator included), and the design `compare` runs as
//! `h2` — the lowest predicted `rms_acc_w` whose travel matches the uncontrolled suspension's
//! and whose tyre load is at most [`TYRE_CAP`] of it. The targets are the design model's own
//! uncontrolled figures, or ([`Envelope::with_targets`]) the uncontrolled suspension's simulated
//! on validation roads (the nonlinear HIS travels ~10 % less than its linear model).
use super::design::{DesignError, DesignModel, Penalties, Predicted};
use super::h2::H2;
use hisrl_envs::env::SuspensionEnv;

/// Largest tyre load of the matched design over the uncontrolled suspension's [–] (+10 %, the
/// project's cap: road holding is not given away for comfort).
pub const TYRE_CAP: f64 = 1.10;

/// The force penalty of every design: the reward's default `w_force` (a judgement; the
/// predicted rms force of the matched designs stays below a quarter of the 2 kN bound).
pub const FORCE_PENALTY: f64 = 0.1;

/// The tyre penalties the matched design is sought over [–].
pub const TYRE_PENALTIES: [f64; 7] = [0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0];

/// Bounds of the travel penalty searched [1/m²].
const TRAVEL_RANGE: [f64; 2] = [1.0, 1e8];

/// Bounds of the chatter penalty searched [–]: from a thousandth of the force penalty's scale
/// to where the force above 20 Hz is priced 10⁸ times the comfort term.
const CHATTER_RANGE: [f64; 2] = [1e-3, 1e8];

/// One design of the envelope.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct EnvelopePoint {
    /// Its penalties.
    pub penalties: Penalties,
    /// What the design model predicts for it.
    pub predicted: Predicted,
}

/// The envelope of one env's design model, with the uncontrolled suspension's prediction.
#[derive(Clone, Debug)]
pub struct Envelope<'a> {
    design: &'a DesignModel,
    probe: H2,
    /// The uncontrolled suspension on the design model.
    pub uncontrolled: Predicted,
    /// The travel [m] and tyre load [–] the matched design is held to.
    targets: [f64; 2],
    /// The chatter penalty of every design ([`Envelope::with_chatter`]).
    chatter: f64,
}

impl<'a> Envelope<'a> {
    /// The envelope of `design` (built from `env`).
    pub fn new(env: &SuspensionEnv, design: &'a DesignModel) -> Result<Self, DesignError> {
        let start = Penalties {
            travel: 1e3,
            tyre: 1.0,
            force: FORCE_PENALTY,
            chatter: 0.0,
        };
        let probe = H2::from_design(env, design, design.gain(&start)?, start)?;
        let uncontrolled = design.predict(&design.zero_gain())?;
        Ok(Self {
            targets: [uncontrolled.rms_travel, uncontrolled.rms_tyre_dyn],
            uncontrolled,
            design,
            probe,
            chatter: 0.0,
        })
    }

    /// The same envelope with chatter penalty `rho` on every design (`rho > 0` needs a design
    /// model [`DesignModel::with_chatter`]).
    pub fn with_chatter(mut self, rho: f64) -> Self {
        self.chatter = rho;
        self
    }

    /// The same envelope matched to these uncontrolled figures instead of the design model's:
    /// rms travel [m] and rms relative dynamic tyre load [–] (e.g. simulated on validation
    /// roads).
    pub fn with_targets(mut self, travel: f64, tyre: f64) -> Self {
        self.targets = [travel, tyre];
        self
    }

    /// The design for `penalties`, predicted with the oracle's estimator.
    pub fn point(&self, penalties: Penalties) -> Result<EnvelopePoint, DesignError> {
        let gain = self.design.gain(&penalties)?;
        Ok(EnvelopePoint {
            penalties,
            predicted: self.probe.predict_with(self.design, &gain)?,
        })
    }

    /// The design at tyre penalty `tyre` whose predicted travel is `ratio` of the target
    /// (bisection in log ρ_s; travel falls as ρ_s rises), or the nearest bound.
    pub fn at_travel(&self, tyre: f64, ratio: f64) -> Result<EnvelopePoint, DesignError> {
        let target = ratio * self.targets[0];
        let at = |log_travel: f64| {
            self.point(Penalties {
                travel: log_travel.exp(),
                tyre,
                force: FORCE_PENALTY,
                chatter: self.chatter,
            })
        };
        let (mut lo, mut hi) = (TRAVEL_RANGE[0].ln(), TRAVEL_RANGE[1].ln());
        let mut best = at(hi)?;
        if best.predicted.rms_travel > target {
            return Ok(best);
        }
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            let p = at(mid)?;
            if p.predicted.rms_travel > target {
                lo = mid;
            } else {
                hi = mid;
                best = p;
            }
            if hi - lo < 1e-3 {
                break;
            }
        }
        Ok(best)
    }

    /// The design `compare` runs as `h2`: matched travel, tyre load within [`TYRE_CAP`], the
    /// best predicted comfort — over [`TYRE_PENALTIES`], then by bisection in log ρ_t between
    /// the best design within the cap and its cheaper-tyre-penalty neighbour beyond it (comfort
    /// improves as ρ_t falls, tyre load worsens); the least tyre load when none is within the cap.
    pub fn matched(&self) -> Result<EnvelopePoint, DesignError> {
        let cap = TYRE_CAP * self.targets[1];
        let points = TYRE_PENALTIES
            .iter()
            .map(|&t| self.at_travel(t, 1.0))
            .collect::<Result<Vec<_>, _>>()?;
        let Some(first) = points.iter().position(|p| p.predicted.rms_tyre_dyn <= cap) else {
            return Ok(*points
                .iter()
                .min_by(|a, b| {
                    a.predicted
                        .rms_tyre_dyn
                        .total_cmp(&b.predicted.rms_tyre_dyn)
                })
                .unwrap_or_else(|| unreachable!("TYRE_PENALTIES is not empty")));
        };
        let mut best = points[first];
        if first > 0 {
            let (mut lo, mut hi) = (TYRE_PENALTIES[first - 1].ln(), TYRE_PENALTIES[first].ln());
            for _ in 0..6 {
                let mid = 0.5 * (lo + hi);
                let p = self.at_travel(mid.exp(), 1.0)?;
                if p.predicted.rms_tyre_dyn <= cap {
                    hi = mid;
                    best = p;
                } else {
                    lo = mid;
                }
            }
        }
        Ok(best)
    }

    /// The smooth design: [`Envelope::matched`] under the least chatter penalty whose predicted
    /// force above 20 Hz is at most `cap` [N] (bisection in log ρ_hf to within 5 % of the cap;
    /// the force above 20 Hz falls as ρ_hf rises). Needs a design model
    /// [`DesignModel::with_chatter`]; the matched design itself when it is within the cap, and
    /// an error when even the largest penalty searched is not.
    pub fn smooth(&self, cap: f64) -> Result<EnvelopePoint, DesignError> {
        let hf = |p: &EnvelopePoint| p.predicted.rms_force_hf.unwrap_or(f64::INFINITY);
        let at = |log_rho: f64| self.clone().with_chatter(log_rho.exp()).matched();
        if self.design.blocks.chatter.is_none() {
            return Err(DesignError::NoChatterFilter);
        }
        let plain = self.clone().with_chatter(0.0).matched()?;
        if hf(&plain) <= cap {
            return Ok(plain);
        }
        let (mut lo, mut hi) = (CHATTER_RANGE[0].ln(), CHATTER_RANGE[1].ln());
        let mut best = at(hi)?;
        if hf(&best) > cap {
            return Err(DesignError::ChatterCap {
                cap,
                reached: hf(&best),
            });
        }
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let p = at(mid)?;
            if hf(&p) > cap {
                lo = mid;
            } else {
                hi = mid;
                best = p;
                if hf(&p) >= 0.95 * cap {
                    break;
                }
            }
            // the matched design's discrete tyre choice can jump across the 5 % window
            if hi - lo < 1e-3 {
                break;
            }
        }
        Ok(best)
    }
}
