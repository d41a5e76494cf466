//! The reward's weights (`docs/env.md#rewards`).
use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive, ConfigError};

/// Reward `r = −scale (w_acc a_w² + w_roll (k_rx θ̈_w)² + w_roll_angle θ² + w_travel Σ s_i² +
/// w_tyre Σ (F_dyn,i/F_t0)² + w_force Σ (u_i/F_max)² + w_rate Σ (Δu_i/F_max)² +
/// w_chatter Σ (F_hf,i/F_max)²)`, ISO-weighted signals and the force above 20 Hz from the
/// metrics' filters.
///
/// Defaults put each term of the passive car on a class-C road at 15 m/s near 0.05–0.4 per
/// step, comfort first: `a_w` ≈ 0.6 m/s² → 0.36; roll `k_rx θ̈_w` ≈ 0.25 → 0.06; travel
/// ≈ 11 mm per strut → 0.24; dynamic tyre load ≈ 0.17 → 0.06.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardConfig {
    /// Weight of the Wk-weighted heave acceleration squared [1/(m/s²)²].
    pub w_acc: f64,
    /// Weight of the We-weighted roll acceleration (times `k_rx`) squared [1/(m/s²)²].
    pub w_roll: f64,
    /// ISO 2631-1 roll multiplying factor `k_rx` [m/rad].
    pub k_rx: f64,
    /// Weight of the squared strut travels [1/m²].
    pub w_travel: f64,
    /// Weight of the squared relative dynamic tyre loads [–].
    pub w_tyre: f64,
    /// Weight of the squared relative actuator forces [–].
    pub w_force: f64,
    /// Weight of the squared roll angle [1/rad²]: the body's lean under lateral load, which
    /// the weighted roll acceleration barely sees in a held turn.
    pub w_roll_angle: f64,
    /// Weight of the squared change of the relative actuator forces per control step,
    /// `Σ ((u_t − u_{t−1})/F_max)²` [–]: against chattering actuators.
    pub w_rate: f64,
    /// Weight of the squared relative actuator force above 20 Hz, `Σ (F_hf,i/F_max)²` [–], with
    /// `F_hf` the acting force through the `rms_force_hf` metric's own high-pass
    /// ([`crate::metrics::CHATTER_HZ`]): chatter priced inside the objective (0, the default:
    /// not priced, and the config serialises as before).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub w_chatter: f64,
    /// Overall scale [–].
    pub scale: f64,
    /// On termination, charge the terminating step's cost — at least that of one strut at
    /// `episode.travel_limit`, `w_travel · limit²` — once more for every step the episode had
    /// left, so that ending early never pays (all rewards are ≤ 0). Off: termination is free.
    pub charge_remaining: bool,
}

impl Default for RewardConfig {
    fn default() -> Self {
        Self {
            w_acc: 1.0,
            w_roll: 1.0,
            k_rx: 0.63,
            w_travel: 1000.0,
            w_tyre: 1.0,
            w_force: 0.1,
            w_roll_angle: 0.0,
            w_rate: 0.0,
            w_chatter: 0.0,
            scale: 1.0,
            charge_remaining: true,
        }
    }
}

impl RewardConfig {
    /// Checks that every weight is non-negative and the scale positive.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        let w = self;
        for (f, v) in [
            ("reward.w_acc", w.w_acc),
            ("reward.w_roll", w.w_roll),
            ("reward.k_rx", w.k_rx),
            ("reward.w_travel", w.w_travel),
            ("reward.w_tyre", w.w_tyre),
            ("reward.w_force", w.w_force),
            ("reward.w_roll_angle", w.w_roll_angle),
            ("reward.w_rate", w.w_rate),
            ("reward.w_chatter", w.w_chatter),
        ] {
            non_negative(f, v)?;
        }
        positive("reward.scale", w.scale)?;
        Ok(())
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}
