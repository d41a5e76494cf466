//! [`Metrics`], the summary of one run, and its values by [`Metric`] name.
use std::collections::BTreeMap;

use serde::Serialize;

use super::Metric;

/// The summary metrics of one run (JSON keys of `docs/evaluation.md#metrics`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// RMS of the Wk-weighted body heave acceleration [m/s²].
    pub rms_acc_w: f64,
    /// RMS of the We-weighted roll acceleration [rad/s²].
    pub rms_roll_acc_w: f64,
    /// RMS of the We-weighted pitch acceleration [rad/s²] (full car; absent on the half car).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_pitch_acc_w: Option<f64>,
    /// Vibration dose value of the Wk-weighted heave acceleration `(∫ a_w⁴ dt)^¼` [m/s^1.75].
    pub vdv_w: f64,
    /// RMS over the tyres of the dynamic tyre load over the static load [–].
    pub rms_tyre_dyn: f64,
    /// Peak |body heave| from equilibrium [m].
    pub peak_body: f64,
    /// Peak |left wheel heave| [m] (full car: of both left wheels).
    pub peak_wheel_l: f64,
    /// Peak |right wheel heave| [m] (full car: of both right wheels).
    pub peak_wheel_r: f64,
    /// Peak |body heave acceleration| [m/s²].
    pub peak_acc: f64,
    /// RMS body heave acceleration [m/s²].
    pub rms_acc: f64,
    /// Peak |roll| [rad].
    pub peak_roll: f64,
    /// RMS roll [rad].
    pub rms_roll: f64,
    /// Peak |pitch| [rad] (full car; absent on the half car).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_pitch: Option<f64>,
    /// Largest |strut travel| [m].
    pub max_travel: f64,
    /// RMS left strut travel [m] (full car: over both left struts).
    pub rms_travel_l: f64,
    /// RMS right strut travel [m] (full car: over both right struts).
    pub rms_travel_r: f64,
    /// Share of steps with a tyre off the road [–].
    pub contact_loss_frac: f64,
    /// Share of steps with any node cavitated [–].
    pub cavitation_frac: f64,
    /// Highest node pressure [Pa absolute] (`None` without hydraulics).
    pub peak_pressure: Option<f64>,
    /// Lowest node pressure [Pa absolute] (`None` without hydraulics).
    pub min_pressure: Option<f64>,
    /// Actuator energy `∫ |P_actuator| dt` [J].
    pub energy_j: f64,
    /// RMS over the struts of the actuator force above 20 Hz ([`CHATTER_HZ`](super::CHATTER_HZ), 2nd-order
    /// Butterworth high-pass; at control rates below 50 Hz from 0.4 × the rate): chatter [N].
    pub rms_force_hf: f64,
    /// CAPS smoothness score of the commanded action (in [-1, 1]), mean over its entries
    /// ([`smoothness`](super::smoothness()); 0 for a constant action or none) [Hz].
    pub smoothness: f64,
    /// |Mean roll| over the last second of the run [rad]: the steady roll of a held turn.
    pub steady_roll: f64,
    /// Peak |roll rate| [rad/s].
    pub peak_roll_rate: f64,
    /// Peak load transfer ratio `|F_R − F_L| / (F_R + F_L)` of the tyre loads [–], each side's
    /// summed (1 = a side's wheels lift off; `contact_loss_frac` says for how long).
    pub peak_ltr: f64,
    /// The episode's cost, minus its return: `scale` times the reward's cost summed over the
    /// steps, with the charge for ending early [–] (an env's episodes only: absent elsewhere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub episode_cost: Option<f64>,
    /// The episode's cost of `w_acc a_w²`, `scale` times its sum over the steps [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_comfort: Option<f64>,
    /// The episode's cost of `w_roll (k_rx θ̈_w)²` (and the full car's pitch), `scale` times its sum over the steps [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_roll: Option<f64>,
    /// The episode's cost of `w_roll_angle θ²`, `scale` times its sum over the steps [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_roll_angle: Option<f64>,
    /// The episode's cost of `w_travel Σ s_i²`, `scale` times its sum over the steps [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_travel: Option<f64>,
    /// The episode's cost of `w_tyre Σ (F_dyn,i/F_t0,i)²`, `scale` times its sum over the steps [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_tyre: Option<f64>,
    /// The episode's cost of `w_force Σ (u_i/F_max)²`, `scale` times its sum over the steps [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_force: Option<f64>,
    /// The episode's cost of `w_rate Σ (Δu_i/F_max)²`, `scale` times its sum over the steps [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_rate: Option<f64>,
    /// The episode's cost of `w_chatter Σ (F_hf,i/F_max)²`, `scale` times its sum over the steps [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_chatter: Option<f64>,
    /// The episode's charge for ending early (`reward.charge_remaining`) [–].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_early_end: Option<f64>,
}

impl Metrics {
    /// The value of `metric` (`None` where this run has none: the pitch on the half car, the
    /// pressures without hydraulics).
    pub fn get(&self, metric: Metric) -> Option<f64> {
        metric.value(self)
    }

    /// Every metric with a finite value, ordered by name: the entries its JSON object has a
    /// number for (an absent metric is left out of it, a non-finite one written `null`).
    pub fn values(&self) -> BTreeMap<Metric, f64> {
        Metric::ALL
            .into_iter()
            .filter_map(|m| self.get(m).filter(|v| v.is_finite()).map(|v| (m, v)))
            .collect()
    }
}
