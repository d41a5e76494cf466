//! `lqg`: the `h2` gain on a Kalman estimate from the policy's own observation — the same
//! information the network gets, with the sensors' noise in the filter — the fair classical
//! comparison.
//!
//! Sensor noise of the filter (standard deviation per sample, white at the control rate
//! `f_s`: `σ = density · √(f_s/2)`): accelerometer 150 µg/√Hz = 1.47e-3 (m/s²)/√Hz (Analog
//! Devices ADXL313 data sheet Rev. C, Table 1, an automotive-qualified MEMS accelerometer); roll
//! acceleration from two of them at the half tracks, `σ_θ̈ = √2 σ_a / track`; roll-rate gyro
//! 1.75e-4 (rad/s)/√Hz (judgement, 0.7–3.5e-4 for automotive MEMS gyros; the env's
//! `observation.noise.gyro_density` where larger, e.g. the ADXRS150's 8.7e-4 of
//! `HisClassic-Realistic-v0`); body heave rate (an
//! integrated accelerometer) 0.01 m/s (judgement, 0.005–0.02); travel 0.2 mm (judgement for a
//! ride-height sensor, 0.1–0.5 mm); travel rate 0.01 m/s (judgement, a differentiated travel
//! sensor, 0.005–0.02); chamber pressure 0.05 MPa (judgement: ±0.5 % of a 10 MPa transducer).
//! The nonlinear plant departs from the design model: white process noise of
//! [`MODEL_ERROR_ACC`] on every plant velocity (a judgement, tuned on nothing).
use nalgebra::DMatrix;

use super::design::{DesignError, DesignModel, Penalties, Predicted, SensedSignal};
use super::feedback::{Feedback, Measurement};
use crate::{half_car, Controller, HalfCarOnly, PlantView};
use hisrl_envs::env::{GroupKind, ObservationMode, Quantity, SuspensionEnv, MPA_PER_PA};

/// Sensor noise of the observation entries, per sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorNoise {
    /// Accelerometer noise density [(m/s²)/√Hz].
    pub accel_density: f64,
    /// Gyro noise density [(rad/s)/√Hz].
    pub gyro_density: f64,
    /// Body heave rate [m/s].
    pub heave_rate: f64,
    /// Strut travel [m].
    pub travel: f64,
    /// Strut travel rate [m/s].
    pub travel_rate: f64,
    /// Chamber pressure [Pa].
    pub pressure: f64,
}

impl SensorNoise {
    /// The filter's noise for `env`: its `observation.noise` accelerometer density where set
    /// (at least [`MIN_DENSITY`]: a noiseless sensor leaves the filter singular), and its gyro
    /// density and travel rounding (`q/√12`, its rate `q/(√6 Δt)`) where they exceed the
    /// defaults; the defaults otherwise. (An accelerometer's constant offset is not white noise: the
    /// filter does not model it, so a biased car is an off-nominal plant to it.)
    pub fn for_env(env: &SuspensionEnv) -> Self {
        let mut noise = Self::default();
        if let Some(n) = &env.config().observation.noise {
            let dt = env.config().episode.control_dt;
            noise.accel_density = n.accel_density.max(MIN_DENSITY);
            noise.gyro_density = noise.gyro_density.max(n.gyro_density);
            // the rounding error of the travel, and of its difference over one step
            let q = n.travel_resolution;
            noise.travel = noise.travel.max(q / 12f64.sqrt());
            noise.travel_rate = noise.travel_rate.max(q / (6f64.sqrt() * dt));
        }
        noise
    }
}

impl Default for SensorNoise {
    /// The sourced and judged values of the module documentation.
    fn default() -> Self {
        Self {
            accel_density: 1.47e-3,
            gyro_density: 1.75e-4,
            heave_rate: 0.01,
            travel: 2e-4,
            travel_rate: 0.01,
            pressure: 5e4,
        }
    }
}

/// Smallest accelerometer noise density the filter assumes [(m/s²)/√Hz] (1 % of the data
/// sheet's).
pub const MIN_DENSITY: f64 = 1.47e-5;

/// Standard deviation of the unmodelled acceleration on each plant velocity [m/s² or rad/s²]
/// (a judgement, 0.05–0.5).
pub const MODEL_ERROR_ACC: f64 = 0.2;

/// The LQG controller.
#[derive(Clone, Debug)]
pub struct Lqg {
    feedback: Feedback,
    /// Observation entries it reads.
    entries: Vec<usize>,
}

impl Lqg {
    /// `lqg` for `env`: the `h2` gain for `penalties` on a filter with `noise`.
    pub fn new(
        env: &SuspensionEnv,
        penalties: Penalties,
        noise: SensorNoise,
    ) -> Result<Self, DesignError> {
        let design = DesignModel::new(env)?;
        let gain = design.gain(&penalties)?;
        Self::from_design(env, &design, gain, noise)
    }

    /// `lqg` with a gain designed on `design`.
    pub fn from_design(
        env: &SuspensionEnv,
        design: &DesignModel,
        gain: DMatrix<f64>,
        noise: SensorNoise,
    ) -> Result<Self, DesignError> {
        let (entries, measurement) = observation_model(env, design, noise)?;
        Ok(Self {
            feedback: Feedback::new(design, gain, &measurement, &model_error(env)?)?,
            entries,
        })
    }
}

/// The filters' process noise for the nonlinear plant's departure from the design model:
/// [`MODEL_ERROR_ACC`] over one step on every plant velocity `(state, σ)`.
pub(crate) fn model_error(env: &SuspensionEnv) -> Result<Vec<(usize, f64)>, HalfCarOnly> {
    let nq = half_car(env, "a Kalman filter")?.model().layout().n_q;
    let dt = env.config().episode.control_dt;
    Ok((nq..2 * nq).map(|i| (i, MODEL_ERROR_ACC * dt)).collect())
}

/// The observation entries the filter reads and their measurement model: every entry of the
/// sensors or full-state layout (`docs/env.md#observations`) and of the lateral group (its
/// `a_y` rate left out); road preview is left out (the design model has none). A sensor with
/// a band limit is read through its filter's state.
fn observation_model(
    env: &SuspensionEnv,
    design: &DesignModel,
    noise: SensorNoise,
) -> Result<(Vec<usize>, Measurement), HalfCarOnly> {
    let model = half_car(env, "lqg")?.model();
    let lin = model.linear_model();
    let nq = model.layout().n_q;
    let (n, nr, m) = (design.blocks.n, design.blocks.nr, design.blocks.m);
    let cont = &design.continuous;
    let vehicle = &model.config().vehicle;
    let track = vehicle.half_track_left + vehicle.half_track_right;
    let fs = 1.0 / env.config().episode.control_dt;
    let white = |density: f64| density * (0.5 * fs).sqrt();
    let sigma_acc = white(noise.accel_density);
    let nodes = model.strut_chamber_nodes();
    let mut entries = Vec::new();
    let mut c_rows: Vec<Vec<f64>> = Vec::new();
    let mut d_rows: Vec<[f64; 2]> = Vec::new();
    let mut sigma = Vec::new();
    let mut push = |entry: usize, c: Vec<f64>, d: [f64; 2], s: f64| {
        entries.push(entry);
        c_rows.push(c);
        d_rows.push(d);
        sigma.push(s);
    };
    let unit = |i: usize, scale: f64| {
        let mut r = vec![0.0; m];
        r[i] = scale;
        r
    };
    let strut = |i: usize, offset: usize, scale: f64| {
        let mut r = vec![0.0; m];
        for (k, j) in model.strut_jacobian()[i].iter().enumerate() {
            r[offset + k] = j * scale;
        }
        r
    };
    let pressure = |node: usize| {
        let mut r = vec![0.0; m];
        for k in 0..n {
            r[k] = lin.pressure[(node, k)] * MPA_PER_PA;
        }
        r
    };
    let road_row = |rows: &DMatrix<f64>, t: usize, scale: f64| {
        let mut r = vec![0.0; m];
        for k in 0..nr {
            r[n + k] = rows[(t, k)] * scale;
        }
        r
    };
    // the entries and their gains 1/scale from the layout; the rows in this order
    let layout = env.observation_layout();
    let at = |q: Quantity, corner: Option<usize>| {
        layout
            .find(q, corner)
            .map(|(i, e)| (i, e.scale, e.gain()))
            .unwrap_or_else(|| unreachable!("the half car's layout observes {q:?} at {corner:?}"))
    };
    // a band-limited sensor reads its filter's state (design::sensors)
    let filtered = |s: SensedSignal| design.sensors.as_ref().and_then(|f| f.state(s));
    match env.config().observation.mode {
        ObservationMode::Sensors => {
            for (q, signal, row, s) in [
                (Quantity::HeaveAcc, SensedSignal::HeaveAcc, nq, sigma_acc),
                (
                    Quantity::RollAcc,
                    SensedSignal::RollAcc,
                    nq + 1,
                    std::f64::consts::SQRT_2 * sigma_acc / track,
                ),
            ] {
                let (entry, scale, _) = at(q, None);
                if let Some(k) = filtered(signal) {
                    push(entry, unit(k, 1.0 / scale), [0.0; 2], s / scale);
                    continue;
                }
                let mut c = vec![0.0; m];
                for (k, v) in cont.a.row(row).iter().enumerate() {
                    c[k] = v / scale;
                }
                let d = [cont.b[(row, 0)] / scale, cont.b[(row, 1)] / scale];
                push(entry, c, d, s / scale);
            }
            let (entry, _, gain) = at(Quantity::HeaveRate, None);
            push(entry, unit(nq, gain), [0.0; 2], noise.heave_rate);
            let (entry, _, gain) = at(Quantity::RollRate, None);
            let row = filtered(SensedSignal::RollRate).unwrap_or(nq + 1);
            push(entry, unit(row, gain), [0.0; 2], white(noise.gyro_density));
            for i in 0..2 {
                let (entry, _, gain) = at(Quantity::Travel, Some(i));
                let c = filtered(SensedSignal::Travel(i))
                    .map_or_else(|| strut(i, 0, gain), |k| unit(k, gain));
                push(entry, c, [0.0; 2], noise.travel * gain);
                let (entry, _, gain) = at(Quantity::TravelRate, Some(i));
                let c = filtered(SensedSignal::TravelRate(i))
                    .map_or_else(|| strut(i, nq, gain), |k| unit(k, gain));
                push(entry, c, [0.0; 2], noise.travel_rate);
                if let Some(nodes) = nodes {
                    for (k, q) in [Quantity::LowerChamberDp, Quantity::UpperChamberDp]
                        .into_iter()
                        .enumerate()
                    {
                        let (entry, _, _) = at(q, Some(i));
                        let c = filtered(SensedSignal::Pressure(2 * i + k))
                            .map_or_else(|| pressure(nodes[2 * i + k]), |s| unit(s, MPA_PER_PA));
                        push(entry, c, [0.0; 2], noise.pressure * MPA_PER_PA);
                    }
                }
            }
        }
        ObservationMode::FullState => {
            // positions and velocities of body heave, roll and each wheel, pairwise
            let coordinates = [
                (Quantity::Heave, Quantity::HeaveRate, None),
                (Quantity::Roll, Quantity::RollRate, None),
                (Quantity::WheelHeave, Quantity::WheelRate, Some(0)),
                (Quantity::WheelHeave, Quantity::WheelRate, Some(1)),
            ];
            for (k, (position, rate, corner)) in coordinates.into_iter().enumerate() {
                let (entry, _, gain) = at(position, corner);
                push(entry, unit(k, gain), [0.0; 2], noise.travel * gain);
                let (entry, _, gain) = at(rate, corner);
                push(entry, unit(nq + k, gain), [0.0; 2], noise.travel_rate);
            }
            for t in 0..2 {
                let (entry, _, gain) = at(Quantity::RoadHeight { ahead: 0.0 }, Some(t));
                push(
                    entry,
                    road_row(&design.road.height, t, gain),
                    [0.0; 2],
                    noise.travel * gain,
                );
                let (entry, _, gain) = at(Quantity::RoadRate, Some(t));
                push(
                    entry,
                    road_row(&design.road.rate, t, gain),
                    [0.0; 2],
                    noise.travel_rate,
                );
            }
            if let Some(nodes) = nodes {
                for (k, node) in nodes.iter().enumerate() {
                    let q = [Quantity::LowerChamberDp, Quantity::UpperChamberDp][k % 2];
                    let (entry, _, _) = at(q, Some(k / 2));
                    push(
                        entry,
                        pressure(*node),
                        [0.0; 2],
                        noise.pressure * MPA_PER_PA,
                    );
                }
            }
        }
    }
    let cfg = env.config();
    if let (true, Some(l)) = (cfg.observation.lateral, design.blocks.lateral) {
        // the lateral group's a_y, θ and s_l − s_r (its a_y rate left out)
        let (entry, scale, gain) = at(Quantity::LateralAcc, None);
        push(entry, unit(l, gain), [0.0; 2], sigma_acc / scale);
        let (entry, gain) = layout
            .find_in(GroupKind::Lateral, Quantity::Roll, None)
            .map(|(i, e)| (i, e.gain()))
            .unwrap_or_else(|| unreachable!("the lateral group observes θ"));
        push(entry, unit(1, gain), [0.0; 2], noise.travel * gain / track);
        // the difference of the two travels as the env reads them: through their filters
        // where the ride-height sensors are band-limited
        let (entry, _, gain) = at(Quantity::TravelDifference, None);
        let side = |i: usize| {
            filtered(SensedSignal::Travel(i)).map_or_else(|| strut(i, 0, gain), |k| unit(k, gain))
        };
        let mut diff = side(0);
        for (k, v) in side(1).iter().enumerate() {
            diff[k] -= v;
        }
        push(entry, diff, [0.0; 2], noise.travel * gain);
    }
    let p = c_rows.len();
    let measurement = Measurement {
        c: DMatrix::from_fn(p, m, |r, k| c_rows[r][k]),
        d: DMatrix::from_fn(p, 2, |r, k| d_rows[r][k]),
        sigma,
    };
    Ok((entries, measurement))
}

impl Lqg {
    /// The stationary response `design` (the model it was built on) predicts for it, its
    /// estimator included.
    pub fn predict(&self, design: &DesignModel) -> Result<Predicted, DesignError> {
        self.feedback.predict(design)
    }
}

impl Controller for Lqg {
    fn name(&self) -> String {
        "lqg".into()
    }
    fn reset(&mut self) {
        self.feedback.reset();
    }
    fn act(&mut self, obs: &[f32], _plant: &PlantView, action: &mut [f32]) {
        let entries = &self.entries;
        self.feedback.act(|r| f64::from(obs[entries[r]]), action);
    }
}
