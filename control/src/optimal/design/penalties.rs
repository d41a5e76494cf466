//! The penalties a design trades comfort against.
use super::DesignError;
use hisrl_envs::env::RewardConfig;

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

/// The least travel, tyre and force penalty the reward's design takes [–]: 1e-9, far below
/// any weight in use (the reward's defaults are 0.1–1000), so a zero weight stays negligible
/// while the Riccati equation keeps a positive definite input weight.
pub const MIN_REWARD_PENALTY: f64 = 1e-9;

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl Penalties {
    /// The reward's own weights as penalties: `w_travel`, `w_tyre`, `w_force`, `w_chatter` (its
    /// comfort, roll, roll-angle and rate weights the design model takes itself), so that the
    /// design's cost is the reward's step cost term by term. A zero travel, tyre or force weight
    /// (the reward accepts one) becomes [`MIN_REWARD_PENALTY`], which the design needs positive.
    pub fn of_reward(w: &RewardConfig) -> Self {
        Self {
            travel: w.w_travel.max(MIN_REWARD_PENALTY),
            tyre: w.w_tyre.max(MIN_REWARD_PENALTY),
            force: w.w_force.max(MIN_REWARD_PENALTY),
            chatter: w.w_chatter,
        }
    }

    /// `Ok` when every penalty is a finite number > 0 and the chatter one ≥ 0; otherwise the
    /// error naming the first that is not.
    pub(super) fn check(&self) -> Result<(), DesignError> {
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
