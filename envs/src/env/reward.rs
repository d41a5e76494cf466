//! The reward: `r = −scale · cost` with the step's cost of ride (ISO-weighted heave, roll and
//! the full car's pitch accelerations, roll angle), travel, tyre load and actuator effort, term
//! by term, and the charge for ending early (`docs/env.md#rewards`).
use super::config::{ActionConfig, ActionMode, EpisodeConfig, RewardConfig};
use super::plant::{CarKind, Plant, K_RY};
use crate::metrics::StepSignals;

/// One step's cost (or an episode's, summed), term by term [–].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CostTerms {
    /// `w_acc a_w²`: the weighted heave acceleration.
    pub comfort: f64,
    /// `w_roll (k_rx θ̈_w)² [+ w_roll (k_ry φ̈_w)²]`: the weighted roll (and pitch) acceleration.
    pub roll: f64,
    /// `w_roll_angle θ²`.
    pub roll_angle: f64,
    /// `w_travel Σ s_i²`.
    pub travel: f64,
    /// `w_tyre Σ (F_dyn,i/F_t0,i)²`.
    pub tyre: f64,
    /// `w_force Σ (u_i/F_max)²`.
    pub force: f64,
    /// `w_rate Σ (Δu_i/F_max)²`.
    pub rate: f64,
    /// `w_chatter Σ (F_hf,i/F_max)²`.
    pub chatter: f64,
}

impl CostTerms {
    /// Their sum, the step's cost.
    pub fn total(&self) -> f64 {
        self.comfort
            + self.roll
            + self.roll_angle
            + self.travel
            + self.tyre
            + self.force
            + self.rate
            + self.chatter
    }

    /// Adds `scale` times `other`, term by term.
    pub fn add_scaled(&mut self, other: &Self, scale: f64) {
        self.comfort += scale * other.comfort;
        self.roll += scale * other.roll;
        self.roll_angle += scale * other.roll_angle;
        self.travel += scale * other.travel;
        self.tyre += scale * other.tyre;
        self.force += scale * other.force;
        self.rate += scale * other.rate;
        self.chatter += scale * other.chatter;
    }
}

/// The step's cost by term: `w_acc a_w² + w_roll (k_rx θ̈_w)² [+ w_roll (k_ry φ̈_w)²] +
/// w_roll_angle θ²` plus, per strut, `w_travel s_i² + w_tyre (F_dyn,i/F_t0,i)²` and, for active
/// actions only, `w_force (u_i/F_max)² + w_rate (Δu_i/F_max)² + w_chatter (F_hf,i/F_max)²`;
/// `signals` are the step's ISO-weighted accelerations (their squares' means over the step) and
/// its force above 20 Hz, `static_load` the static tyre loads [N] and `previous_force` the
/// acting forces before the step [N].
pub(super) fn step_cost(
    w: &RewardConfig,
    action: &ActionConfig,
    plant: &Plant,
    signals: &StepSignals,
    static_load: &[f64],
    previous_force: &[f64],
) -> CostTerms {
    let roll = plant.state()[1];
    let [heave2, roll2, pitch2] = signals.weighted.mean_square;
    let mut cost = CostTerms {
        comfort: w.w_acc * heave2,
        roll: w.w_roll * w.k_rx * w.k_rx * roll2,
        roll_angle: w.w_roll_angle * roll * roll,
        ..CostTerms::default()
    };
    if plant.kind() == CarKind::FullCar {
        cost.roll += w.w_roll * K_RY * K_RY * pitch2;
    }
    let (travel, tyre_load) = (plant.travel(), plant.tyre_load());
    let force = plant.acting_force();
    for i in 0..plant.corners() {
        let tyre = (tyre_load[i] - static_load[i]) / static_load[i];
        cost.travel += w.w_travel * travel[i].powi(2);
        cost.tyre += w.w_tyre * tyre * tyre;
        if action.mode == ActionMode::Active {
            let u = force[i] / action.max_force;
            let du = (force[i] - previous_force[i]) / action.max_force;
            cost.force += w.w_force * u * u;
            cost.rate += w.w_rate * du * du;
        }
    }
    if action.mode == ActionMode::Active {
        cost.chatter = w.w_chatter * signals.force_hf_square / action.max_force.powi(2);
    }
    cost
}

/// What ending after `steps` of `max_steps` costs in reward: `scale · max(cost, w_travel ·
/// limit²)` per step left (0 without `reward.charge_remaining`).
pub(super) fn remaining_charge(
    w: &RewardConfig,
    episode: &EpisodeConfig,
    max_steps: usize,
    steps: usize,
    cost: f64,
) -> f64 {
    if !w.charge_remaining {
        return 0.0;
    }
    let floor = w.w_travel * episode.travel_limit.powi(2);
    let left = max_steps.saturating_sub(steps) as f64;
    w.scale * cost.max(floor) * left
}
