//! Episode metrics of `road.md` that need no ISO filter: peaks, RMS values, contact loss and
//! cavitation shares, pressure extremes, accumulated step by step from [`Signals`].
use serde::Serialize;

use crate::physics::Signals;

/// Running accumulator of one run's metrics.
#[derive(Clone, Debug, Default)]
pub struct MetricsAccumulator {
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
}

/// The summary metrics of one run (JSON keys of `road.md`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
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
}

impl MetricsAccumulator {
    /// Adds the signals of one control step of length `dt` [s]; `heave` holds
    /// `[x_s, θ, x_ul, x_ur]` at that step.
    pub fn push(&mut self, heave: [f64; 4], s: &Signals, dt: f64) {
        if self.n == 0 {
            self.min_pressure = f64::INFINITY;
        }
        self.n += 1;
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
        self.energy += s.actuator_power.abs() * dt;
    }

    /// The metrics so far (zeros before the first step).
    pub fn finish(&self) -> Metrics {
        let n = self.n.max(1) as f64;
        Metrics {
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
        }
    }
}
