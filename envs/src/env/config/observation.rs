//! What the agent observes: the layout's mode and optional groups, and the sensor-noise model
//! with its sourced defaults.
use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
use crate::limits::within;

/// Which signals the agent sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObservationMode {
    /// What a car can measure: accelerations, rates, travel, chamber pressures.
    Sensors,
    /// The mechanical state, the road under the wheels and the chamber pressures.
    FullState,
}

/// Observation settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObservationConfig {
    /// Mode.
    pub mode: ObservationMode,
    /// Road preview distances ahead of the axle [m], an even number of them (two per
    /// quaternion group: left and right heights at two distances).
    pub preview: Vec<f64>,
    /// Add the lateral group (lateral acceleration, its rate, roll angle, travel difference)
    /// for envs with driver manoeuvres; off by default so existing policies keep their size.
    pub lateral: bool,
    /// Sensor noise (`sensors` mode): the body accelerometers, the roll-rate gyro and the
    /// ride-height sensors; `None` (the default): perfect sensors, and the config serialises
    /// as before.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise: Option<ObservationNoise>,
    /// Add the actuator group (active forces): each strut's acting force and its last
    /// command over `action.max_force`, the actuator's state under `action.lag`,
    /// `action.rate_limit` and `action.latency_steps` (without it a lagged actuator is a hidden
    /// state and the observation is not Markov).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub actuator: bool,
    /// Past frames appended to the observation, most recent first (0, the default: the
    /// current frame alone). Each is the whole current frame as it was `k · history_stride`
    /// control steps ago, `k = 1..=history`, noise and all; an episode starts with every past
    /// frame equal to its first. The policy stays a function of its input, with the memory
    /// of a finite-impulse-response filter over the sensors.
    #[serde(skip_serializing_if = "is_zero")]
    pub history: usize,
    /// Control steps between the stacked frames (1, the default: consecutive steps).
    #[serde(skip_serializing_if = "is_one")]
    pub history_stride: usize,
}

/// Most past frames `observation.history` accepts.
pub const MAX_HISTORY: usize = 16;
/// Longest `observation.history_stride` accepted [control steps].
pub const MAX_HISTORY_STRIDE: usize = 100;

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn is_one(n: &usize) -> bool {
    *n == 1
}

impl Default for ObservationConfig {
    fn default() -> Self {
        Self {
            mode: ObservationMode::Sensors,
            preview: Vec::new(),
            lateral: false,
            noise: None,
            actuator: false,
            history: 0,
            history_stride: 1,
        }
    }
}

/// Sensor noise. Three MEMS accelerometers on the body, one at the centre of
/// gravity for the heave acceleration and one at each half track for the roll acceleration
/// `(a_r − a_l)/T`, `T = l_l + l_r`. Each has white noise of `accel_density` sampled at the
/// control rate (`σ = density · √(f_s/2)`, the band up to Nyquist) and a constant offset per
/// episode drawn as `N(0, accel_bias²)`: the heave noise is `σ`, the roll noise `√2 σ/T`
/// [rad/s²] (the noise model of the `lqg` filter). Drawn from a stream of its own, derived from
/// the episode's road seed, so roads and initial states are unchanged.
///
/// The defaults are the Analog Devices ADXL313 (data sheet Rev. C, Table 1, X/Y axes, qualified
/// for automotive use): 150 µg/√Hz and a ±50 mg initial zero-g offset at 25 °C, taken as the
/// offset's standard deviation (a judgement: an uncalibrated part; after a zero-offset
/// calibration 0.05–0.1 m/s² is plausible).
///
/// The strut travels are read by ride-height sensors of resolution `travel_resolution`: the
/// travel is rounded to it, and the travel rate (in a car the sensor's difference over one
/// control step) carries the white noise of that difference, `σ = q/(√6 Δt)` (two independent
/// rounding errors of variance `q²/12`). 0 reads them exactly.
///
/// Before the control-rate sample each signal passes its sensor's band limit, a first-order
/// low-pass of the `*_bandwidth` below integrated over the step (`env/sensor_filters.rs`,
/// `docs/env.md#sensor-bandwidths`); 0 leaves that sensor unfiltered. The noise is drawn at the
/// sample, white, as above.
///
/// ```
/// let n = hisrl_envs::env::ObservationNoise::default();
/// assert_eq!((n.accel_density, n.accel_bias), (1.47e-3, 0.49));
/// assert_eq!((n.accel_bandwidth, n.gyro_bandwidth), (100.0, 47.0));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObservationNoise {
    /// Noise density of each accelerometer [m/s²/√Hz] (150 µg/√Hz = 1.47e-3).
    pub accel_density: f64,
    /// Standard deviation of each accelerometer's per-episode constant offset [m/s²]
    /// (50 mg = 0.49).
    pub accel_bias: f64,
    /// Resolution of the ride-height (travel) sensors [m] (0, the default: exact; the realistic
    /// env's [`TRAVEL_RESOLUTION`]).
    #[serde(default, skip_serializing_if = "is_zero_f64")]
    pub travel_resolution: f64,
    /// Noise density of the roll-rate gyro [(rad/s)/√Hz], white at the control rate like the
    /// accelerometers' (0: exact). The body heave rate, which no single sensor measures, is
    /// left exact (a car estimates it from the accelerometers and travels). 0, the default:
    /// exact; the realistic env's [`GYRO_DENSITY`].
    #[serde(default, skip_serializing_if = "is_zero_f64")]
    pub gyro_density: f64,
    /// Bandwidth of the accelerometers [Hz] ([`ACCEL_BANDWIDTH`]; 0: unfiltered).
    pub accel_bandwidth: f64,
    /// Bandwidth of the roll-rate gyro [Hz] ([`GYRO_BANDWIDTH`]; 0: unfiltered).
    pub gyro_bandwidth: f64,
    /// Bandwidth of the ride-height sensors, travel and travel rate [Hz]
    /// ([`TRAVEL_BANDWIDTH`]; 0: unfiltered).
    pub travel_bandwidth: f64,
    /// Bandwidth of the chamber-pressure sensors [Hz] ([`PRESSURE_BANDWIDTH`]; 0: unfiltered).
    pub pressure_bandwidth: f64,
}

fn is_zero_f64(v: &f64) -> bool {
    *v == 0.0
}

impl Default for ObservationNoise {
    fn default() -> Self {
        Self {
            accel_density: 1.47e-3,
            accel_bias: 0.49,
            travel_resolution: 0.0,
            gyro_density: 0.0,
            accel_bandwidth: ACCEL_BANDWIDTH,
            gyro_bandwidth: GYRO_BANDWIDTH,
            travel_bandwidth: TRAVEL_BANDWIDTH,
            pressure_bandwidth: PRESSURE_BANDWIDTH,
        }
    }
}

/// Bandwidth of the accelerometers [Hz]: the ADXL313's digital filter, half its output data
/// rate (ADXL313/ADXL312 data sheets: "Bandwidth is half the output data rate"), at an output
/// data rate of 200 Hz, the control rate, so the controller reads each new sample (the rate is
/// a judgement; 200–800 Hz, bandwidth 100–400 Hz). Modelled as first order (a judgement: the
/// data sheet gives the −3 dB point, not the order). Within a step the env filters the
/// acceleration's Hermite path, which cannot carry the HIS's fluid modes (185–800 Hz); a corner
/// among them (200 Hz) reads that gap as signal (`docs/env.md#sensor-bandwidths`).
pub const ACCEL_BANDWIDTH: f64 = 100.0;

/// Bandwidth of the roll-rate gyro [Hz]: 47 Hz, the filter a Bosch BMG160/BMI088-class MEMS
/// gyro pairs with a 400 Hz output data rate (its filter table, Linux `bmg160` IIO driver:
/// 12–230 Hz over 100–2000 Hz); the realistic env's ADXRS150 sets its bandwidth with an external
/// capacitor, so the setting is a judgement, 23–116 Hz.
pub const GYRO_BANDWIDTH: f64 = 47.0;

/// Bandwidth of the ride-height sensors [Hz]: a judgement, 20–200 Hz. No data sheet found
/// gives a −3 dB point; the Bourns non-contacting chassis level sensor updates in < 1 ms, and
/// the ECU sets the band (a damper-control height signal must pass the ~12 Hz wheel hop).
pub const TRAVEL_BANDWIDTH: f64 = 50.0;

/// Bandwidth of the chamber-pressure sensors [Hz]: a T10/90 response time of 1 ms (Bosch
/// Motorsport PST-F data sheet), `f_c = 0.35/t₁₀₋₉₀` for a first-order sensor (calculation);
/// 175–1750 Hz over 2–0.2 ms.
pub const PRESSURE_BANDWIDTH: f64 = 350.0;

/// Resolution of the ride-height sensors of `HisClassic-Realistic-v0` [m]: 0.24 mm, a Hall angle sensor of 0.5–4.5 V
/// output over a 70° range (BMW I01 / E53 ride-height sensors, BMW repair information) read by
/// a 10-bit ECU converter (819 counts over the span; a judgement), on a lever of 2.86 mm of
/// travel per degree (±100 mm over 70°, a judgement); 0.1–0.5 mm over both judgements.
pub const TRAVEL_RESOLUTION: f64 = 2.4e-4;

/// Noise density of the roll-rate gyro of `HisClassic-Realistic-v0` [(rad/s)/√Hz]: 0.05 °/s/√Hz, the Analog Devices
/// ADXRS150 (data sheet, a yaw-rate gyro sold for vehicle stability control).
pub const GYRO_DENSITY: f64 = 8.7e-4;

impl ObservationConfig {
    /// Checks the preview distances, the history and the noise model.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        if self.history > MAX_HISTORY {
            return Err(ConfigError::OutOfRange {
                field: "observation.history".into(),
                value: self.history as f64,
                accepted: "0 to 16 past frames",
            });
        }
        if !(1..=MAX_HISTORY_STRIDE).contains(&self.history_stride) {
            return Err(ConfigError::OutOfRange {
                field: "observation.history_stride".into(),
                value: self.history_stride as f64,
                accepted: "1 to 100 control steps",
            });
        }
        if !self.preview.len().is_multiple_of(2) {
            return Err(ConfigError::OutOfRange {
                field: "observation.preview".into(),
                value: self.preview.len() as f64,
                accepted: "an even number of distances (two per quaternion group)",
            });
        }
        for (i, d) in self.preview.iter().enumerate() {
            if !(0.0..=50.0).contains(d) {
                return Err(ConfigError::OutOfRange {
                    field: format!("observation.preview[{i}]"),
                    value: *d,
                    accepted: "0 to 50 m ahead",
                });
            }
        }
        if let Some(n) = &self.noise {
            if self.mode != ObservationMode::Sensors {
                return Err(ConfigError::OutOfRange {
                    field: "observation.noise".into(),
                    value: 0.0,
                    accepted: "observation.mode = \"sensors\" (full_state has no accelerations)",
                });
            }
            within(
                "observation.noise.accel_density",
                n.accel_density,
                0.0,
                0.1,
                "[0, 0.1] m/s²/√Hz",
            )?;
            within(
                "observation.noise.accel_bias",
                n.accel_bias,
                0.0,
                5.0,
                "[0, 5] m/s²",
            )?;
            within(
                "observation.noise.gyro_density",
                n.gyro_density,
                0.0,
                0.1,
                "[0, 0.1] (rad/s)/√Hz",
            )?;
            within(
                "observation.noise.travel_resolution",
                n.travel_resolution,
                0.0,
                0.01,
                "[0, 0.01] m",
            )?;
            for (field, hz) in [
                ("accel_bandwidth", n.accel_bandwidth),
                ("gyro_bandwidth", n.gyro_bandwidth),
                ("travel_bandwidth", n.travel_bandwidth),
                ("pressure_bandwidth", n.pressure_bandwidth),
            ] {
                if !(hz == 0.0 || (1.0..=1e5).contains(&hz)) {
                    return Err(ConfigError::OutOfRange {
                        field: format!("observation.noise.{field}"),
                        value: hz,
                        accepted: "0 (unfiltered) or 1 to 100000 Hz",
                    });
                }
            }
        }
        Ok(())
    }
}
