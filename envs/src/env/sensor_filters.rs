//! The sensors' band limits (`observation.noise.*_bandwidth`): each measured signal through its
//! sensor's first-order low-pass before the control-rate sample.
//!
//! Each filter is `τ ẏ = u − y`, `τ = 1/(2π f_c)`, integrated exactly over each control step of
//! `Δt` along the signal's own path within the step:
//! - the body's heave and roll rates are the cubic Hermite interpolants of their values and
//!   accelerations at both ends, the accelerations as the step starts (inputs on) and as it
//!   ends: the path the comfort weighting reads (`crate::metrics::BodyWeighting`). The
//!   accelerometers read those rates' derivatives, the gyro the roll rate itself;
//! - each strut travel is the Hermite cubic of its values and rates at both ends, and the
//!   travel rate its derivative;
//! - the chamber pressures, whose rates the plant does not expose, run linearly between the
//!   ends. So content above half the control rate that the end samples alias stays aliased:
//!   with a bandwidth above Nyquist (a pressure transducer's) that is what the real sensor
//!   does too.
//!
//! For a polynomial input `p(s)` of degree ≤ 3 over `s = t/Δt` the step's exact response is
//! `y(Δt) = Y(1) + (y₀ − Y(0)) e^{−Δt/τ}` with `Y = p − r p' + r² p'' − r³ p'''` (`r = τ/Δt`,
//! derivatives in `s`): `Y` is the particular solution, `τ Ẏ + Y = p`.
use super::plant::Plant;
use crate::corners::PerCorner;
use crate::metrics::BodyRates;

use super::config::ObservationNoise;

/// One sensor's first-order low-pass over a control step.
#[derive(Clone, Copy, Debug)]
struct LowPass {
    /// `τ/Δt` [–].
    r: f64,
    /// `e^{−Δt/τ}` [–].
    decay: f64,
}

impl LowPass {
    /// The filter of bandwidth `hz` [Hz] for steps of `dt` [s]; `None` for 0 (unfiltered).
    fn new(hz: f64, dt: f64) -> Option<Self> {
        (hz > 0.0).then(|| {
            let tau = 1.0 / (2.0 * std::f64::consts::PI * hz);
            Self {
                r: tau / dt,
                decay: (-dt / tau).exp(),
            }
        })
    }

    /// The output at the step's end from `y0` at its start, the input being the cubic
    /// `c₀ + c₁ s + c₂ s² + c₃ s³` over the step.
    fn step(&self, y0: f64, [c0, c1, c2, c3]: [f64; 4]) -> f64 {
        let r = self.r;
        // Y(s) = p − r p' + r² p'' − r³ p''' at s = 0 and s = 1
        let tail = r * r * 2.0 * c2 - r * r * r * 6.0 * c3;
        let at_start = c0 - r * c1 + tail;
        let at_end = c0 + c1 + c2 + c3 - r * (c1 + 2.0 * c2 + 3.0 * c3) + r * r * 6.0 * c3 + tail;
        at_end + (y0 - at_start) * self.decay
    }

    /// `filter` applied to the step's `input` from `y0`, or, without one, the input's value at
    /// the step's end.
    fn apply(filter: Option<Self>, y0: f64, input: [f64; 4]) -> f64 {
        match filter {
            Some(f) => f.step(y0, input),
            None => input.iter().sum(),
        }
    }
}

/// The cubic Hermite interpolant over a step of `dt` [s] of a signal with values `v` and time
/// derivatives `d` at the step's start and end, as coefficients in `s = t/Δt`.
fn hermite(dt: f64, [v0, v1]: [f64; 2], [d0, d1]: [f64; 2]) -> [f64; 4] {
    [
        v0,
        dt * d0,
        3.0 * (v1 - v0) - dt * (2.0 * d0 + d1),
        2.0 * (v0 - v1) + dt * (d0 + d1),
    ]
}

/// The time derivative of the cubic `c` in `s = t/Δt`, as coefficients in `s`.
fn derivative(dt: f64, [_, c1, c2, c3]: [f64; 4]) -> [f64; 4] {
    [c1 / dt, 2.0 * c2 / dt, 3.0 * c3 / dt, 0.0]
}

/// What the filtered sensors read: the half car's sensor signals.
#[derive(Clone, Debug)]
pub(super) struct Sensed {
    /// Body heave [m/s²] and roll [rad/s²] accelerations.
    pub acc: [f64; 2],
    /// Roll rate [rad/s].
    pub roll_rate: f64,
    /// Strut travels [m].
    pub travel: PerCorner<f64>,
    /// Strut travel rates [m/s].
    pub travel_rate: PerCorner<f64>,
    /// Chamber pressures relative to equilibrium [MPa], `[lower, upper]` per corner.
    pub pressure: PerCorner<f64, 8>,
}

/// The sensors' filters of one episode, their outputs and the raw signals at the last step's
/// end.
#[derive(Clone, Debug)]
pub(super) struct SensorFilters {
    /// The accelerometers', the gyro's, the ride-height sensors' and the pressure sensors'.
    accel: Option<LowPass>,
    gyro: Option<LowPass>,
    travel: Option<LowPass>,
    pressure: Option<LowPass>,
    /// The control interval [s].
    dt: f64,
    /// The body's heave [m/s] and roll [rad/s] rates at the last step's end.
    rates: [f64; 2],
    /// The raw travels, travel rates and pressures at the last step's end.
    raw: Sensed,
    /// The filters' outputs.
    out: Sensed,
}

impl SensorFilters {
    /// The filters of `noise` at control steps of `dt` [s] for the car `plant` at rest with
    /// chamber pressures `pressure` [MPa]; `None` when no sensor has a bandwidth.
    pub fn start(
        noise: &ObservationNoise,
        dt: f64,
        plant: &Plant,
        pressure: PerCorner<f64, 8>,
    ) -> Option<Self> {
        let [accel, gyro, travel, pressure_filter] = [
            noise.accel_bandwidth,
            noise.gyro_bandwidth,
            noise.travel_bandwidth,
            noise.pressure_bandwidth,
        ]
        .map(|hz| LowPass::new(hz, dt));
        if [accel, gyro, travel, pressure_filter]
            .iter()
            .all(Option::is_none)
        {
            return None;
        }
        let rates = plant.sample().body_rates().rate;
        let raw = Self::raw(plant, pressure);
        Some(Self {
            accel,
            gyro,
            travel,
            pressure: pressure_filter,
            dt,
            rates: [rates[0], rates[1]],
            out: raw.clone(),
            raw,
        })
    }

    /// The signals of `plant` now, unfiltered.
    fn raw(plant: &Plant, pressure: PerCorner<f64, 8>) -> Sensed {
        let acc = plant.body_acc();
        Sensed {
            acc: [acc[0], acc[1]],
            roll_rate: plant.state()[plant.n_q() + 1],
            travel: PerCorner::from_slice(plant.travel()),
            travel_rate: PerCorner::from_slice(plant.travel_rate()),
            pressure,
        }
    }

    /// Advances every filter over the step `plant` has just taken, its chamber pressures now
    /// `pressure` [MPa].
    pub fn step(&mut self, plant: &Plant, pressure: PerCorner<f64, 8>) {
        let dt = self.dt;
        let BodyRates {
            rate,
            start_acc,
            end_acc,
        } = plant.sample().body_rates();
        let now = Self::raw(plant, pressure);
        let out = &mut self.out;
        for axis in 0..2 {
            let path = hermite(
                dt,
                [self.rates[axis], rate[axis]],
                [start_acc[axis], end_acc[axis]],
            );
            out.acc[axis] = LowPass::apply(self.accel, out.acc[axis], derivative(dt, path));
            if axis == 1 {
                out.roll_rate = LowPass::apply(self.gyro, out.roll_rate, path);
            }
        }
        self.rates = [rate[0], rate[1]];
        let before = &self.raw;
        for c in 0..now.travel.len() {
            let path = hermite(
                dt,
                [before.travel[c], now.travel[c]],
                [before.travel_rate[c], now.travel_rate[c]],
            );
            out.travel[c] = LowPass::apply(self.travel, out.travel[c], path);
            out.travel_rate[c] =
                LowPass::apply(self.travel, out.travel_rate[c], derivative(dt, path));
        }
        for (k, (o, p)) in out.pressure.iter_mut().zip(now.pressure.iter()).enumerate() {
            let p0 = before.pressure[k];
            *o = LowPass::apply(self.pressure, *o, [p0, p - p0, 0.0, 0.0]);
        }
        self.raw = now;
    }

    /// What the sensors read now.
    pub fn sensed(&self) -> &Sensed {
        &self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The gain of the `hz` filter on a unit sine of `f` Hz stepped at `dt` along its exact
    /// Hermite path: the rms of the step-end outputs over the second of two seconds (a whole
    /// number of periods, so the samples' mean square is half the amplitude's square) × √2.
    fn gain(hz: f64, f: f64, dt: f64) -> f64 {
        let lp = LowPass::new(hz, dt).unwrap();
        let w = 2.0 * PI * f;
        let steps = (2.0 / dt).round() as usize;
        let (mut y, mut sum) = (0.0, 0.0);
        for k in 0..steps {
            let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
            let values = [(w * t0).sin(), (w * t1).sin()];
            let rates = [w * (w * t0).cos(), w * (w * t1).cos()];
            y = lp.step(y, hermite(dt, values, rates));
            if k >= steps / 2 {
                sum += y * y;
            }
        }
        (2.0 * sum / (steps - steps / 2) as f64).sqrt()
    }

    #[test]
    fn a_sine_well_below_the_step_rate_passes_the_first_order_gain() {
        // |H| = 1/√(1 + (f/f_c)²); 2e-3: the Hermite path of a 20 Hz sine over 5 ms steps is
        // off by (Δt⁴/384) ω⁴ ≈ 4e-4, and the start-up transient has decayed to < 1e-6
        for (hz, f) in [(47.0f64, 10.0f64), (50.0, 20.0), (200.0, 10.0)] {
            let want = 1.0 / (1.0 + (f / hz).powi(2)).sqrt();
            let got = gain(hz, f, 0.005);
            assert!(
                (got - want).abs() < 2e-3 * want,
                "{hz} Hz on {f} Hz: {got} vs {want}"
            );
        }
    }

    #[test]
    fn a_polynomial_input_gives_the_exact_response() {
        // u = t (a ramp) from y = 0: y(Δt) = Δt − τ (1 − e^{−Δt/τ})
        let (hz, dt) = (50.0, 0.005);
        let tau = 1.0 / (2.0 * PI * hz);
        let lp = LowPass::new(hz, dt).unwrap();
        let got = lp.step(0.0, [0.0, dt, 0.0, 0.0]);
        let want = dt - tau * (1.0 - (-dt / tau).exp());
        // 1e-15: rounding of a handful of products of O(dt) terms
        assert!((got - want).abs() < 1e-15, "{got} vs {want}");
        // a constant input stays put, however long the filter
        let slow = LowPass::new(1.0, dt).unwrap();
        assert!((slow.step(0.3, [0.3, 0.0, 0.0, 0.0]) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn without_a_filter_the_step_end_value_passes() {
        let c = hermite(0.005, [1.0, 2.5], [3.0, -4.0]);
        assert!((LowPass::apply(None, 0.0, c) - 2.5).abs() < 1e-15);
        assert!((LowPass::apply(None, 0.0, derivative(0.005, c)) + 4.0).abs() < 1e-9);
    }
}
