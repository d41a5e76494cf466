//! The metrics of `docs/evaluation.md#metrics`, accumulated step by step from [`Signals`]: ISO 2631-1 weighted
//! comfort figures (Wk, We, VDV), peaks and RMS values, dynamic tyre load, contact loss and
//! cavitation shares, pressure extremes and actuator energy; under lateral load the steady and
//! peak roll, the peak roll rate and the load transfer ratio.
use serde::Serialize;

use crate::iso2631::{HighPass, Weighting, WeightingFilter};
use crate::physics::Signals;

/// Running accumulator of one run's metrics.
#[derive(Clone, Debug)]
pub struct MetricsAccumulator {
    wk: WeightingFilter,
    we: WeightingFilter,
    static_load: [f64; 2],
    sum_acc_w2: f64,
    sum_roll_acc_w2: f64,
    sum_acc_w4: f64,
    sum_tyre_dyn2: f64,
    n: usize,
    peak_body: f64,
    peak_wheel: [f64; 2],
    peak_acc: f64,
    sum_acc2: f64,
    peak_roll: f64,
    sum_roll2: f64,
    max_travel: f64,
    sum_travel2: [f64; 2],
    contact_lost: usize,
    cavitated: usize,
    peak_pressure: f64,
    min_pressure: f64,
    has_pressure: bool,
    energy: f64,
    dt: f64,
    peak_roll_rate: f64,
    peak_ltr: f64,
    /// Roll angles of the last second (a ring of `recent_len` entries) [rad].
    recent_roll: Vec<f64>,
    /// Steps in one second.
    recent_len: usize,
    /// The actuator forces above [`CHATTER_HZ`], per strut.
    force_hf: [HighPass; 2],
    sum_force_hf2: f64,
}

/// Lower edge of the band counted as actuator chatter [Hz]: above the wheel hop (≈ 10–15 Hz),
/// where a suspension force only shakes the body and wears the actuator.
pub const CHATTER_HZ: f64 = 20.0;

/// The summary metrics of one run (JSON keys of `docs/evaluation.md#metrics`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// RMS of the Wk-weighted body heave acceleration [m/s²].
    pub rms_acc_w: f64,
    /// RMS of the We-weighted roll acceleration [rad/s²].
    pub rms_roll_acc_w: f64,
    /// Vibration dose value of the Wk-weighted heave acceleration `(∫ a_w⁴ dt)^¼` [m/s^1.75].
    pub vdv_w: f64,
    /// RMS over both tyres of the dynamic tyre load over the static load [–].
    pub rms_tyre_dyn: f64,
    /// Peak |body heave| from equilibrium [m].
    pub peak_body: f64,
    /// Peak |left wheel heave| [m].
    pub peak_wheel_l: f64,
    /// Peak |right wheel heave| [m].
    pub peak_wheel_r: f64,
    /// Peak |body heave acceleration| [m/s²].
    pub peak_acc: f64,
    /// RMS body heave acceleration [m/s²].
    pub rms_acc: f64,
    /// Peak |roll| [rad].
    pub peak_roll: f64,
    /// RMS roll [rad].
    pub rms_roll: f64,
    /// Largest |strut travel| [m].
    pub max_travel: f64,
    /// RMS left strut travel [m].
    pub rms_travel_l: f64,
    /// RMS right strut travel [m].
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
    /// RMS over both struts of the actuator force above 20 Hz ([`CHATTER_HZ`], 2nd-order
    /// Butterworth high-pass; at control rates below 50 Hz from 0.4 × the rate): chatter [N].
    pub rms_force_hf: f64,
    /// |Mean roll| over the last second of the run [rad]: the steady roll of a held turn.
    pub steady_roll: f64,
    /// Peak |roll rate| [rad/s].
    pub peak_roll_rate: f64,
    /// Peak load transfer ratio `|F_R − F_L| / (F_R + F_L)` of the tyre loads [–] (1 = a wheel
    /// lifts off; `contact_loss_frac` says for how long).
    pub peak_ltr: f64,
}

impl MetricsAccumulator {
    /// An empty accumulator for steps of `dt` [s] (the ISO filters run at 1/dt) on a car with
    /// static tyre loads `static_load` [N].
    pub fn new(dt: f64, static_load: [f64; 2]) -> Self {
        Self {
            wk: WeightingFilter::new(Weighting::Wk, 1.0 / dt),
            we: WeightingFilter::new(Weighting::We, 1.0 / dt),
            static_load,
            sum_acc_w2: 0.0,
            sum_roll_acc_w2: 0.0,
            sum_acc_w4: 0.0,
            sum_tyre_dyn2: 0.0,
            n: 0,
            peak_body: 0.0,
            peak_wheel: [0.0; 2],
            peak_acc: 0.0,
            sum_acc2: 0.0,
            peak_roll: 0.0,
            sum_roll2: 0.0,
            max_travel: 0.0,
            sum_travel2: [0.0; 2],
            contact_lost: 0,
            cavitated: 0,
            peak_pressure: 0.0,
            min_pressure: f64::INFINITY,
            has_pressure: false,
            energy: 0.0,
            dt,
            peak_roll_rate: 0.0,
            peak_ltr: 0.0,
            recent_roll: Vec::new(),
            recent_len: (1.0 / dt).round().max(1.0) as usize,
            force_hf: std::array::from_fn(|_| HighPass::new(CHATTER_HZ.min(0.4 / dt), 1.0 / dt)),
            sum_force_hf2: 0.0,
        }
    }

    /// Adds the signals of one control step; `heave` holds `[x_s, θ, x_ul, x_ur]` at that
    /// step. Returns this step's weighted accelerations `(a_w [m/s²], θ̈_w [rad/s²])`, the
    /// signals the environment's reward uses.
    pub fn push(&mut self, heave: [f64; 4], s: &Signals) -> (f64, f64) {
        self.n += 1;
        let a_w = self.wk.process(s.acc_body);
        let r_w = self.we.process(s.acc_roll);
        self.sum_acc_w2 += a_w * a_w;
        self.sum_acc_w4 += a_w.powi(4);
        self.sum_roll_acc_w2 += r_w * r_w;
        for i in 0..2 {
            let d = (s.tyre_load[i] - self.static_load[i]) / self.static_load[i];
            self.sum_tyre_dyn2 += d * d;
        }
        self.peak_body = self.peak_body.max(heave[0].abs());
        self.peak_roll = self.peak_roll.max(heave[1].abs());
        self.sum_roll2 += heave[1] * heave[1];
        for i in 0..2 {
            self.peak_wheel[i] = self.peak_wheel[i].max(heave[2 + i].abs());
            self.max_travel = self.max_travel.max(s.travel[i].abs());
            self.sum_travel2[i] += s.travel[i] * s.travel[i];
        }
        self.peak_acc = self.peak_acc.max(s.acc_body.abs());
        self.sum_acc2 += s.acc_body * s.acc_body;
        if s.tyre_load.iter().any(|&f| f <= 0.0) {
            self.contact_lost += 1;
        }
        if s.cavitated_nodes > 0 {
            self.cavitated += 1;
        }
        for &p in &s.pressure {
            self.has_pressure = true;
            self.peak_pressure = self.peak_pressure.max(p);
            self.min_pressure = self.min_pressure.min(p);
        }
        self.energy += s.actuator_power.abs() * self.dt;
        for i in 0..2 {
            let hf = self.force_hf[i].process(s.force[i]);
            self.sum_force_hf2 += hf * hf;
        }
        self.peak_roll_rate = self.peak_roll_rate.max(s.roll_rate.abs());
        let total = s.tyre_load[0] + s.tyre_load[1];
        if total > 0.0 {
            let ltr = (s.tyre_load[1] - s.tyre_load[0]).abs() / total;
            self.peak_ltr = self.peak_ltr.max(ltr);
        }
        let cap = self.recent_len;
        if self.recent_roll.len() < cap {
            self.recent_roll.push(heave[1]);
        } else {
            self.recent_roll[(self.n - 1) % cap] = heave[1];
        }
        (a_w, r_w)
    }

    /// The metrics so far (zeros before the first step).
    pub fn finish(&self) -> Metrics {
        let n = self.n.max(1) as f64;
        Metrics {
            rms_acc_w: (self.sum_acc_w2 / n).sqrt(),
            rms_roll_acc_w: (self.sum_roll_acc_w2 / n).sqrt(),
            vdv_w: (self.sum_acc_w4 * self.dt).powf(0.25),
            rms_tyre_dyn: (self.sum_tyre_dyn2 / (2.0 * n)).sqrt(),
            peak_body: self.peak_body,
            peak_wheel_l: self.peak_wheel[0],
            peak_wheel_r: self.peak_wheel[1],
            peak_acc: self.peak_acc,
            rms_acc: (self.sum_acc2 / n).sqrt(),
            peak_roll: self.peak_roll,
            rms_roll: (self.sum_roll2 / n).sqrt(),
            max_travel: self.max_travel,
            rms_travel_l: (self.sum_travel2[0] / n).sqrt(),
            rms_travel_r: (self.sum_travel2[1] / n).sqrt(),
            contact_loss_frac: self.contact_lost as f64 / n,
            cavitation_frac: self.cavitated as f64 / n,
            peak_pressure: self.has_pressure.then_some(self.peak_pressure),
            min_pressure: self.has_pressure.then_some(self.min_pressure),
            energy_j: self.energy,
            rms_force_hf: (self.sum_force_hf2 / (2.0 * n)).sqrt(),
            steady_roll: if self.recent_roll.is_empty() {
                0.0
            } else {
                (self.recent_roll.iter().sum::<f64>() / self.recent_roll.len() as f64).abs()
            },
            peak_roll_rate: self.peak_roll_rate,
            peak_ltr: self.peak_ltr,
        }
    }
}
