//! The running accumulator of one run's [`Metrics`], fed one [`RideSample`] a control step:
//! the ISO 2631-1 weighted accelerations ([`BodyWeighting`]), the sums, peaks and counts, the
//! last second of roll and the commanded actions.
use crate::corners::PerCorner;
use crate::iso2631::HighPass;
use crate::physics::full_car::FullSignals;
use crate::physics::Signals;

use super::smoothness::SmoothnessFft;
use super::weighting::{BodyRates, BodyWeighting, Weighted};

use super::Metrics;

/// What one step's signals give the reward.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepSignals {
    /// The ISO 2631-1 weighted accelerations.
    pub weighted: Weighted,
    /// `Σ_i F_hf,i²` over the struts of the acting force above 20 Hz [N²] (`rms_force_hf`'s).
    pub force_hf_square: f64,
}

/// Running accumulator of one run's metrics.
#[derive(Clone, Debug)]
pub struct MetricsAccumulator {
    weighting: BodyWeighting,
    /// Whether the car is the full car (its pitch weighted and summarised).
    full_car: bool,
    static_load: PerCorner<f64>,
    sum_acc_w2: f64,
    sum_roll_acc_w2: f64,
    sum_pitch_acc_w2: f64,
    sum_acc_w4: f64,
    sum_tyre_dyn2: f64,
    n: usize,
    peak_body: f64,
    /// Per side (left, right): the largest wheel heave of its corners.
    peak_wheel: [f64; 2],
    peak_acc: f64,
    sum_acc2: f64,
    peak_roll: f64,
    sum_roll2: f64,
    peak_pitch: f64,
    max_travel: f64,
    /// Per side (left, right): the sum of its corners' squared travels.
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
    force_hf: Vec<HighPass>,
    sum_force_hf2: f64,
    /// The commanded actions, step-major (`action_width` entries a step).
    actions: Vec<f64>,
    /// Entries of one commanded action (0 before the first).
    action_width: usize,
}

/// Lower edge of the band counted as actuator chatter [Hz]: above the wheel hop (≈ 10–15 Hz),
/// where a suspension force only shakes the body and wears the actuator.
pub const CHATTER_HZ: f64 = 20.0;

impl MetricsAccumulator {
    /// An empty accumulator for steps of `dt` [s] of a run that starts at `start` (its body
    /// rates start the weighted accelerations, [`BodyWeighting`]) on a car with static tyre
    /// loads `static_load` [N], one per corner (2: half car; 4: full car, whose pitch is then
    /// weighted and summarised too).
    pub fn new(dt: f64, static_load: &[f64], start: &RideSample) -> Self {
        let full_car = start.acc_pitch.is_some();
        Self {
            weighting: BodyWeighting::new(dt, start.body_rates().rate, full_car),
            full_car,
            static_load: PerCorner::from_slice(static_load),
            sum_acc_w2: 0.0,
            sum_roll_acc_w2: 0.0,
            sum_pitch_acc_w2: 0.0,
            sum_acc_w4: 0.0,
            sum_tyre_dyn2: 0.0,
            n: 0,
            peak_body: 0.0,
            peak_wheel: [0.0; 2],
            peak_acc: 0.0,
            sum_acc2: 0.0,
            peak_roll: 0.0,
            sum_roll2: 0.0,
            peak_pitch: 0.0,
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
            force_hf: static_load
                .iter()
                .map(|_| HighPass::new(CHATTER_HZ.min(0.4 / dt), 1.0 / dt))
                .collect(),
            sum_force_hf2: 0.0,
            actions: Vec::new(),
            action_width: 0,
        }
    }

    /// Room for `steps` commanded actions of `width` entries, so that
    /// [`MetricsAccumulator::push_action`] does not allocate in the step loop.
    pub fn with_action_capacity(mut self, steps: usize, width: usize) -> Self {
        self.actions.reserve_exact(steps * width);
        self
    }

    /// Adds one control step's commanded action (as applied: clipped to [-1, 1]), for
    /// [`Metrics::smoothness`]; every step's has the same length.
    pub fn push_action(&mut self, action: impl IntoIterator<Item = f64>) {
        let before = self.actions.len();
        self.actions.extend(action);
        let width = self.actions.len() - before;
        debug_assert!(
            self.action_width == 0 || width == self.action_width,
            "an action of {width} entries after ones of {}",
            self.action_width
        );
        self.action_width = width;
    }

    /// Adds the signals of one control step. Returns this step's weighted accelerations and
    /// force above 20 Hz, the signals the environment's reward uses.
    pub fn push(&mut self, s: &RideSample) -> StepSignals {
        self.n += 1;
        let weighted = self.weighting.step(s.body_rates());
        self.sum_acc_w2 += weighted.mean_square[0];
        self.sum_acc_w4 += weighted.heave_fourth;
        self.sum_roll_acc_w2 += weighted.mean_square[1];
        self.sum_pitch_acc_w2 += weighted.mean_square[2];
        for (load, f0) in s.tyre_load.iter().zip(self.static_load.iter()) {
            let d = (load - f0) / f0;
            self.sum_tyre_dyn2 += d * d;
        }
        self.peak_body = self.peak_body.max(s.heave.abs());
        self.peak_roll = self.peak_roll.max(s.roll.abs());
        self.peak_pitch = self.peak_pitch.max(s.pitch.abs());
        self.sum_roll2 += s.roll * s.roll;
        for (i, (w, t)) in s.wheel.iter().zip(s.travel).enumerate() {
            let side = i % 2;
            self.peak_wheel[side] = self.peak_wheel[side].max(w.abs());
            self.max_travel = self.max_travel.max(t.abs());
            self.sum_travel2[side] += t * t;
        }
        self.peak_acc = self.peak_acc.max(s.acc_heave.abs());
        self.sum_acc2 += s.acc_heave * s.acc_heave;
        if s.tyre_load.iter().any(|&f| f <= 0.0) {
            self.contact_lost += 1;
        }
        if s.cavitated_nodes > 0 {
            self.cavitated += 1;
        }
        for &p in s.pressure {
            self.has_pressure = true;
            self.peak_pressure = self.peak_pressure.max(p);
            self.min_pressure = self.min_pressure.min(p);
        }
        self.energy += s.actuator_power.abs() * self.dt;
        let mut force_hf_square = 0.0;
        for (hp, &f) in self.force_hf.iter_mut().zip(s.force) {
            let hf = hp.process(f);
            self.sum_force_hf2 += hf * hf;
            force_hf_square += hf * hf;
        }
        self.peak_roll_rate = self.peak_roll_rate.max(s.roll_rate.abs());
        let (left, right) = side_sums(s.tyre_load);
        let total = left + right;
        if total > 0.0 {
            let ltr = (right - left).abs() / total;
            self.peak_ltr = self.peak_ltr.max(ltr);
        }
        let cap = self.recent_len;
        if self.recent_roll.len() < cap {
            self.recent_roll.push(s.roll);
        } else {
            self.recent_roll[(self.n - 1) % cap] = s.roll;
        }
        StepSignals {
            weighted,
            force_hf_square,
        }
    }

    /// The metrics so far (zeros before the first step).
    pub fn finish(&self) -> Metrics {
        let n = self.n.max(1) as f64;
        let corners = self.static_load.len() as f64;
        // struts per side: 1 on the half car, 2 on the full car
        let per_side = 0.5 * corners;
        let full_car = self.full_car;
        Metrics {
            rms_acc_w: (self.sum_acc_w2 / n).sqrt(),
            rms_roll_acc_w: (self.sum_roll_acc_w2 / n).sqrt(),
            vdv_w: (self.sum_acc_w4 * self.dt).powf(0.25),
            rms_pitch_acc_w: full_car.then(|| (self.sum_pitch_acc_w2 / n).sqrt()),
            rms_tyre_dyn: (self.sum_tyre_dyn2 / (corners * n)).sqrt(),
            peak_body: self.peak_body,
            peak_wheel_l: self.peak_wheel[0],
            peak_wheel_r: self.peak_wheel[1],
            peak_acc: self.peak_acc,
            rms_acc: (self.sum_acc2 / n).sqrt(),
            peak_roll: self.peak_roll,
            rms_roll: (self.sum_roll2 / n).sqrt(),
            peak_pitch: full_car.then_some(self.peak_pitch),
            max_travel: self.max_travel,
            rms_travel_l: (self.sum_travel2[0] / (per_side * n)).sqrt(),
            rms_travel_r: (self.sum_travel2[1] / (per_side * n)).sqrt(),
            contact_loss_frac: self.contact_lost as f64 / n,
            cavitation_frac: self.cavitated as f64 / n,
            peak_pressure: self.has_pressure.then_some(self.peak_pressure),
            min_pressure: self.has_pressure.then_some(self.min_pressure),
            energy_j: self.energy,
            rms_force_hf: (self.sum_force_hf2 / (corners * n)).sqrt(),
            smoothness: self.smoothness(),
            steady_roll: if self.recent_roll.is_empty() {
                0.0
            } else {
                (self.recent_roll.iter().sum::<f64>() / self.recent_roll.len() as f64).abs()
            },
            peak_roll_rate: self.peak_roll_rate,
            peak_ltr: self.peak_ltr,
            episode_cost: None,
            cost_comfort: None,
            cost_roll: None,
            cost_roll_angle: None,
            cost_travel: None,
            cost_tyre: None,
            cost_force: None,
            cost_rate: None,
            cost_chatter: None,
            cost_early_end: None,
        }
    }

    /// [`smoothness`](super::smoothness()) of each entry of the commanded actions, averaged over the entries.
    fn smoothness(&self) -> f64 {
        let width = self.action_width;
        let steps = self.actions.len() / width.max(1);
        if steps < 2 {
            return 0.0;
        }
        let mut fft = SmoothnessFft::new(steps);
        let mut signal = vec![0.0; steps];
        let total: f64 = (0..width)
            .map(|j| {
                for (t, x) in signal.iter_mut().enumerate() {
                    *x = self.actions[t * width + j];
                }
                fft.score(&signal, 1.0 / self.dt)
            })
            .sum();
        total / width as f64
    }
}

/// One control step of a car as the metrics read it; per-corner slices in corner order (half
/// car `[l, r]`, full car `[fl, fr, rl, rr]`: the left corners are the even indices).
#[derive(Clone, Copy, Debug)]
pub struct RideSample<'a> {
    /// Body heave from equilibrium [m].
    pub heave: f64,
    /// Roll [rad].
    pub roll: f64,
    /// Pitch [rad] (0 on the half car).
    pub pitch: f64,
    /// Body heave acceleration [m/s²].
    pub acc_heave: f64,
    /// Roll acceleration [rad/s²].
    pub acc_roll: f64,
    /// Pitch acceleration [rad/s²] (`None` on the half car).
    pub acc_pitch: Option<f64>,
    /// Heave [m/s²], roll and pitch [rad/s²] accelerations as the step started, its inputs
    /// on (pitch 0 on the half car).
    pub start_acc: [f64; 3],
    /// Body heave rate [m/s].
    pub heave_rate: f64,
    /// Roll rate [rad/s].
    pub roll_rate: f64,
    /// Pitch rate [rad/s] (0 on the half car).
    pub pitch_rate: f64,
    /// Wheel heaves from equilibrium [m].
    pub wheel: &'a [f64],
    /// Strut travels [m].
    pub travel: &'a [f64],
    /// Tyre loads [N].
    pub tyre_load: &'a [f64],
    /// Active forces [N].
    pub force: &'a [f64],
    /// Node pressures [Pa absolute] (empty without hydraulics).
    pub pressure: &'a [f64],
    /// Nodes holding a cavity.
    pub cavitated_nodes: usize,
    /// Mechanical power the actuators deliver [W].
    pub actuator_power: f64,
}

impl<'a> RideSample<'a> {
    /// The body's heave, roll and pitch rates and accelerations over the step.
    pub fn body_rates(&self) -> BodyRates {
        BodyRates {
            rate: [self.heave_rate, self.roll_rate, self.pitch_rate],
            start_acc: self.start_acc,
            end_acc: [self.acc_heave, self.acc_roll, self.acc_pitch.unwrap_or(0.0)],
        }
    }

    /// The half car's sample: its state `[x_s, θ, x_ul, x_ur, …]` with `n_q` positions (the
    /// heave and roll rates at `n_q`, `n_q + 1`), its signals and its accelerations as the
    /// step started.
    pub fn half_car(x: &'a [f64], n_q: usize, s: &'a Signals, start_acc: [f64; 3]) -> Self {
        Self {
            heave: x[0],
            roll: x[1],
            pitch: 0.0,
            acc_heave: s.acc_heave,
            acc_roll: s.acc_roll,
            acc_pitch: None,
            start_acc,
            heave_rate: x[n_q],
            roll_rate: s.roll_rate,
            pitch_rate: 0.0,
            wheel: &x[2..4],
            travel: &s.travel,
            tyre_load: &s.tyre_load,
            force: &s.force,
            pressure: &s.pressure,
            cavitated_nodes: s.cavitated_nodes,
            actuator_power: s.actuator_power,
        }
    }

    /// The full car's sample: its state `[z, θ, φ, x_u,fl … x_u,rr, …]` with `n_q` positions
    /// (the heave, roll and pitch rates from `n_q`), its signals and its accelerations as the
    /// step started.
    pub fn full_car(x: &'a [f64], n_q: usize, s: &'a FullSignals, start_acc: [f64; 3]) -> Self {
        Self {
            heave: x[0],
            roll: x[1],
            pitch: x[2],
            acc_heave: s.acc_heave,
            acc_roll: s.acc_roll,
            acc_pitch: Some(s.acc_pitch),
            start_acc,
            heave_rate: x[n_q],
            roll_rate: x[n_q + 1],
            pitch_rate: x[n_q + 2],
            wheel: &x[3..7],
            travel: &s.travel,
            tyre_load: &s.tyre_load,
            force: &s.force,
            pressure: &s.pressure,
            cavitated_nodes: s.cavitated_nodes,
            actuator_power: s.actuator_power,
        }
    }
}

#[cfg(test)]
impl RideSample<'static> {
    /// A body at rest on `corners` corners (the full car's on 4), all signals 0.
    pub(crate) fn at_rest(corners: usize) -> Self {
        const ZEROS: [f64; 4] = [0.0; 4];
        Self {
            heave: 0.0,
            roll: 0.0,
            pitch: 0.0,
            acc_heave: 0.0,
            acc_roll: 0.0,
            acc_pitch: (corners == 4).then_some(0.0),
            start_acc: [0.0; 3],
            heave_rate: 0.0,
            roll_rate: 0.0,
            pitch_rate: 0.0,
            wheel: &ZEROS[..corners],
            travel: &ZEROS[..corners],
            tyre_load: &ZEROS[..corners],
            force: &ZEROS[..corners],
            pressure: &[],
            cavitated_nodes: 0,
            actuator_power: 0.0,
        }
    }
}

/// The sums of the left (even) and right (odd) corners' values.
fn side_sums(v: &[f64]) -> (f64, f64) {
    let mut sums = [0.0; 2];
    for (i, x) in v.iter().enumerate() {
        sums[i % 2] += x;
    }
    (sums[0], sums[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 200 Hz, the control rate of every shipped env.
    const FS: f64 = 200.0;

    #[test]
    fn the_accumulator_scores_the_mean_over_the_action_entries() {
        let mut acc = MetricsAccumulator::new(1.0 / FS, &[3000.0; 2], &RideSample::at_rest(2))
            .with_action_capacity(800, 2);
        let capacity = acc.actions.capacity();
        for t in 0..800 {
            let sine = (2.0 * std::f64::consts::PI * 5.0 * t as f64 / FS).sin();
            acc.push_action([sine, 0.25]);
        }
        assert_eq!(acc.actions.capacity(), capacity, "no reallocation");
        // 5 Hz and a constant: (5 + 0) / 2, exact bins
        let m = acc.finish();
        assert!((m.smoothness - 2.5).abs() < 1e-9, "{}", m.smoothness);
        let none =
            MetricsAccumulator::new(1.0 / FS, &[3000.0; 2], &RideSample::at_rest(2)).finish();
        assert_eq!(none.smoothness, 0.0);
    }
}
