//! The environment's configuration, as stored in `envs/presets/envs/<id>.toml`: suspension,
//! road and its per-episode randomisation, observations, actions, reward weights, episode end.
use serde::{Deserialize, Serialize};

use super::plant::CarKind;
use crate::error::{non_negative, positive, ConfigError};
use crate::limits::{
    positive_at_most, within, BUMP_HEIGHT_RANGE, BUMP_LENGTH, BUMP_LENGTH_RANGE, CONTROL_DT,
    CONTROL_DT_RANGE, DURATION_RANGE, FORCE_RANGE, MAX_BUMP_HEIGHT, MAX_DURATION, MAX_FORCE,
    MAX_SPEED, SPEED_RANGE,
};
use crate::manoeuvre::ManoeuvreKind;
use crate::roads::{Coherence, Iso8608Class};
use crate::scenario::{BumpScenario, PAPER_BUMP};

/// One registered environment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvConfig {
    /// The id, e.g. `HisPaper-Active-v0`.
    pub id: String,
    /// One sentence on the task.
    #[serde(default)]
    pub description: String,
    /// Suspension preset name.
    pub suspension: String,
    /// Physics model: `nonlinear` (default) or `linear`.
    #[serde(default = "nonlinear")]
    pub physics: crate::physics::PhysicsMode,
    /// The road of every episode.
    #[serde(default)]
    pub road: RoadSpec,
    /// Observations.
    #[serde(default)]
    pub observation: ObservationConfig,
    /// Actions.
    #[serde(default)]
    pub action: ActionConfig,
    /// Reward weights.
    #[serde(default)]
    pub reward: RewardConfig,
    /// Episode length and termination.
    #[serde(default)]
    pub episode: EpisodeConfig,
    /// Domain randomisation of training episodes (`None`: every episode at the nominal
    /// operating point; held-out episodes always are).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomize: Option<super::Randomization>,
}

fn nonlinear() -> crate::physics::PhysicsMode {
    crate::physics::PhysicsMode::Nonlinear
}

/// The road: a random ISO 8608 profile (class and speed drawn per episode) or a bump.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RoadSpec {
    /// `road` (random), `bump-both` / `bump-right` / `bump-left`, `flat`, `cornering`, `fishhook`.
    pub kind: RoadKind,
    /// Classes to draw from, uniformly, per episode (random roads).
    pub classes: Vec<Iso8608Class>,
    /// Speed range `[min, max]` drawn uniformly per episode [m/s] (equal: fixed speed).
    pub speed: [f64; 2],
    /// Track coherence (random roads).
    pub coherence: Coherence,
    /// Bump height [m] (bump scenarios).
    pub bump_height: f64,
    /// Bump length [m] (bump scenarios).
    pub bump_length: f64,
    /// Time at which the wheels reach the bump, or the manoeuvre starts [s].
    pub bump_time: f64,
    /// Peak lateral acceleration of the `cornering` / `fishhook` kinds [g].
    pub lateral_g: f64,
    /// Chance that a random-road episode also carries a random driver manoeuvre [–]
    /// (cornering or fishhook, equally likely, peak drawn from `manoeuvre_g`, start uniform in
    /// the first half of the episode, either way round; drawn from the episode's road seed, so
    /// held-out roads
    /// carry the same manoeuvre for every controller).
    pub manoeuvre_probability: f64,
    /// Range `[min, max]` of the random manoeuvres' peak lateral acceleration [g].
    pub manoeuvre_g: [f64; 2],
    /// Chance that a random-road training episode (a road seed with [`TRAINING_SEED_BIT`] set)
    /// runs on a flat road instead (a manoeuvre may still come) [–]: quiet driving, where a
    /// controller must not excite the car itself. Drawn from the road seed, like the
    /// manoeuvre. Held-out roads (validation, test) are never flat, so their figures compare
    /// across recipes; `compare` runs a flat road as a scenario of its own.
    ///
    /// [`TRAINING_SEED_BIT`]: super::TRAINING_SEED_BIT
    pub flat_probability: f64,
    /// Random bumps on training episodes (`None`, the default: none; the config serialises as
    /// before). The training distribution of a bump controller, whose test bumps are the
    /// paper's fixed ones (`docs/road.md`, random bumps).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub random_bumps: Option<RandomBumps>,
}

/// Random bumps on training episodes: with `probability`, a random-road training episode (a
/// road seed with [`TRAINING_SEED_BIT`] set) runs a half-sine bump on a flat road instead, of a
/// height and length drawn uniformly from the ranges, under the left, the right or both wheels
/// (equally likely), reached at a time uniform in `[min(0.2, 0.4 · T), 0.4 · T]` s (`T` =
/// `episode.seconds`), at the episode's speed (`randomize.speed` on training episodes when set,
/// else `road.speed`). Drawn from the road seed, like the flat road; held-out roads never carry
/// one, so a bump controller's test bumps (the paper's) and test roads are never training
/// episodes. Inert on a road of another kind (a bump, flat or manoeuvre env: its road is fixed),
/// so a policy trained with it runs on any scenario.
///
/// [`TRAINING_SEED_BIT`]: super::TRAINING_SEED_BIT
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RandomBumps {
    /// Chance of a bump episode [–].
    pub probability: f64,
    /// Height range `[min, max]` [m].
    pub height: [f64; 2],
    /// Length range `[min, max]` along the road [m].
    pub length: [f64; 2],
}

impl Default for RandomBumps {
    /// The issue's training distribution: 5–15 cm high (the paper's 10 cm in the middle),
    /// 0.5–3 m long (speed bumps to long swells; a judgement), on every episode.
    fn default() -> Self {
        Self {
            probability: 1.0,
            height: [0.05, 0.15],
            length: [0.5, 3.0],
        }
    }
}

/// What road an episode runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RoadKind {
    /// ISO 8608 random road.
    Road,
    /// Half-sine bump under both wheels.
    BumpBoth,
    /// Under the right wheel.
    BumpRight,
    /// Under the left wheel.
    BumpLeft,
    /// Flat road, nothing else: a car at rest stays at rest, so any motion is the controller's.
    Flat,
    /// Flat road, a ramp to a steady turn of `lateral_g`.
    Cornering,
    /// Flat road, the NHTSA fishhook at `lateral_g`.
    Fishhook,
}

impl RoadKind {
    /// The manoeuvre kind, if this is one.
    pub fn manoeuvre(self) -> Option<ManoeuvreKind> {
        match self {
            Self::Cornering => Some(ManoeuvreKind::Cornering),
            Self::Fishhook => Some(ManoeuvreKind::Fishhook),
            _ => None,
        }
    }

    /// The bump scenario, if this is one.
    pub fn bump(self) -> Option<BumpScenario> {
        match self {
            Self::Road | Self::Flat | Self::Cornering | Self::Fishhook => None,
            Self::BumpBoth => Some(BumpScenario::BumpBoth),
            Self::BumpRight => Some(BumpScenario::BumpRight),
            Self::BumpLeft => Some(BumpScenario::BumpLeft),
        }
    }
}

impl Default for RoadSpec {
    fn default() -> Self {
        Self {
            kind: RoadKind::Road,
            classes: vec![Iso8608Class::C],
            speed: [PAPER_BUMP.speed, PAPER_BUMP.speed],
            coherence: Coherence::Model,
            bump_height: PAPER_BUMP.height,
            bump_length: PAPER_BUMP.length,
            bump_time: PAPER_BUMP.start_time,
            lateral_g: 0.4,
            manoeuvre_probability: 0.0,
            flat_probability: 0.0,
            manoeuvre_g: [0.2, 0.5],
            random_bumps: None,
        }
    }
}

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
}

impl Default for ObservationConfig {
    fn default() -> Self {
        Self {
            mode: ObservationMode::Sensors,
            preview: Vec::new(),
            lateral: false,
            noise: None,
            actuator: false,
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
/// ```
/// let n = hisrl_envs::env::ObservationNoise::default();
/// assert_eq!((n.accel_density, n.accel_bias), (1.47e-3, 0.49));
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
        }
    }
}

/// Resolution of the ride-height sensors of `HisClassic-Realistic-v0` [m]: 0.24 mm, a Hall angle sensor of 0.5–4.5 V
/// output over a 70° range (BMW I01 / E53 ride-height sensors, BMW repair information) read by
/// a 10-bit ECU converter (819 counts over the span; a judgement), on a lever of 2.86 mm of
/// travel per degree (±100 mm over 70°, a judgement); 0.1–0.5 mm over both judgements.
pub const TRAVEL_RESOLUTION: f64 = 2.4e-4;

/// Noise density of the roll-rate gyro of `HisClassic-Realistic-v0` [(rad/s)/√Hz]: 0.05 °/s/√Hz, the Analog Devices
/// ADXRS150 (data sheet, a yaw-rate gyro sold for vehicle stability control).
pub const GYRO_DENSITY: f64 = 8.7e-4;

/// What the actions drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionMode {
    /// One force per strut, ±`max_force`, in parallel with spring and HIS.
    Active,
    /// The valve openings of the suspension's drivable valves (dissipative only).
    SemiActive,
}

/// Action settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActionConfig {
    /// Mode.
    pub mode: ActionMode,
    /// Largest active force per strut [N].
    pub max_force: f64,
    /// First-order actuator lag time constant [s] (`None`: instantaneous): per control step
    /// the acting force moves `1 − e^{−Δt/τ}` of the way to its command and is held over the
    /// step.
    pub lag: Option<f64>,
    /// Largest change of an active strut force [N/s] (`None`: unlimited): per control step the
    /// force moves at most `rate_limit · Δt`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_limit: Option<f64>,
    /// Control steps between an action and the actuator's seeing it (0 or 1): with 1 the
    /// command of step `t` acts from step `t + 1` on, as in a controller that computes during
    /// one control cycle and applies at the next.
    #[serde(skip_serializing_if = "is_zero")]
    pub latency_steps: u32,
}

fn is_zero(v: &u32) -> bool {
    *v == 0
}

impl Default for ActionConfig {
    fn default() -> Self {
        Self {
            mode: ActionMode::Active,
            max_force: 2000.0,
            lag: None,
            rate_limit: None,
            latency_steps: 0,
        }
    }
}

/// Reward `r = −scale (w_acc a_w² + w_roll (k_rx θ̈_w)² + w_roll_angle θ² + w_travel Σ s_i² +
/// w_tyre Σ (F_dyn,i/F_t0)² + w_force Σ (u_i/F_max)² + w_rate Σ (Δu_i/F_max)²)`, ISO-weighted
/// signals from the metrics' filters.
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
            scale: 1.0,
            charge_remaining: true,
        }
    }
}

/// Episode length and termination.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EpisodeConfig {
    /// Episode length [s] (truncation).
    pub seconds: f64,
    /// Control interval [s].
    pub control_dt: f64,
    /// Strut travel beyond which the episode terminates [m] (beyond the stops).
    pub travel_limit: f64,
    /// Standard deviation of the initial body heave and wheel displacements [m] (roll: this
    /// over the half track), drawn from the episode's road seed: a car never starts exactly at
    /// rest, and bump episodes differ by seed.
    pub initial_noise: f64,
}

impl Default for EpisodeConfig {
    fn default() -> Self {
        Self {
            seconds: 10.0,
            control_dt: 0.005,
            travel_limit: 0.15,
            initial_noise: 0.002,
        }
    }
}

/// Checks `road.random_bumps`.
fn validate_random_bumps(b: &RandomBumps) -> Result<(), ConfigError> {
    if !(0.0..=1.0).contains(&b.probability) {
        return Err(ConfigError::OutOfRange {
            field: "road.random_bumps.probability".into(),
            value: b.probability,
            accepted: "[0, 1]",
        });
    }
    for i in 0..2 {
        within(
            format!("road.random_bumps.height[{i}]"),
            b.height[i],
            -MAX_BUMP_HEIGHT,
            MAX_BUMP_HEIGHT,
            BUMP_HEIGHT_RANGE,
        )?;
        within(
            format!("road.random_bumps.length[{i}]"),
            b.length[i],
            BUMP_LENGTH.0,
            BUMP_LENGTH.1,
            BUMP_LENGTH_RANGE,
        )?;
    }
    for (field, [lo, hi]) in [
        ("road.random_bumps.height[1]", b.height),
        ("road.random_bumps.length[1]", b.length),
    ] {
        if hi < lo {
            return Err(ConfigError::OutOfRange {
                field: field.into(),
                value: hi,
                accepted: "at least the range's first value",
            });
        }
    }
    Ok(())
}

impl EnvConfig {
    /// [`EnvConfig::validate`], then what the car `car` does not have, refused by name: the
    /// full car has no full-state observation, sensor noise or randomised plant yet.
    pub fn validate_for(&self, car: CarKind) -> Result<(), ConfigError> {
        self.validate()?;
        if car != CarKind::FullCar {
            return Ok(());
        }
        let refuse = |field: &str, needs: &'static str| ConfigError::Needs {
            field: field.into(),
            needs,
        };
        if self.observation.mode != ObservationMode::Sensors {
            return Err(refuse(
                "observation.mode = \"full_state\"",
                "the half car (the full car has the sensors observation only)",
            ));
        }
        if self.observation.noise.is_some() {
            return Err(refuse(
                "observation.noise",
                "the half car (the full car has no sensor-noise model yet)",
            ));
        }
        if self.randomize.as_ref().is_some_and(|d| d.changes_plant()) {
            return Err(super::randomize::full_car_plant_randomization());
        }
        Ok(())
    }

    /// Checks every field whatever the car; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let r = &self.road;
        if r.kind == RoadKind::Road && r.classes.is_empty() {
            return Err(ConfigError::OutOfRange {
                field: "road.classes".into(),
                value: 0.0,
                accepted: "at least one class",
            });
        }
        within("road.speed[0]", r.speed[0], 0.0, MAX_SPEED, SPEED_RANGE)?;
        if !(r.speed[1] >= r.speed[0] && r.speed[1] <= MAX_SPEED) {
            return Err(ConfigError::OutOfRange {
                field: "road.speed[1]".into(),
                value: r.speed[1],
                accepted: "between road.speed[0] and 60 m/s",
            });
        }
        within(
            "road.bump_height",
            r.bump_height,
            -MAX_BUMP_HEIGHT,
            MAX_BUMP_HEIGHT,
            BUMP_HEIGHT_RANGE,
        )?;
        within(
            "road.bump_length",
            r.bump_length,
            BUMP_LENGTH.0,
            BUMP_LENGTH.1,
            BUMP_LENGTH_RANGE,
        )?;
        // the bump must come within the episode (random roads ignore the field)
        let bump_end = if r.kind == RoadKind::Road {
            f64::INFINITY
        } else {
            self.episode.seconds
        };
        within(
            "road.bump_time",
            r.bump_time,
            0.0,
            bump_end,
            "[0, episode.seconds] s",
        )?;
        for (field, g) in [
            ("road.lateral_g", r.lateral_g),
            ("road.manoeuvre_g[0]", r.manoeuvre_g[0]),
            ("road.manoeuvre_g[1]", r.manoeuvre_g[1]),
        ] {
            if !(0.0..=1.5).contains(&g) {
                return Err(ConfigError::OutOfRange {
                    field: field.into(),
                    value: g,
                    accepted: "0 to 1.5 g",
                });
            }
        }
        if r.manoeuvre_g[1] < r.manoeuvre_g[0] {
            return Err(ConfigError::OutOfRange {
                field: "road.manoeuvre_g[1]".into(),
                value: r.manoeuvre_g[1],
                accepted: "at least road.manoeuvre_g[0]",
            });
        }
        for (field, p) in [
            ("road.manoeuvre_probability", r.manoeuvre_probability),
            ("road.flat_probability", r.flat_probability),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(ConfigError::OutOfRange {
                    field: field.into(),
                    value: p,
                    accepted: "[0, 1]",
                });
            }
        }
        if let Some(b) = &r.random_bumps {
            validate_random_bumps(b)?;
        }
        if !self.observation.preview.len().is_multiple_of(2) {
            return Err(ConfigError::OutOfRange {
                field: "observation.preview".into(),
                value: self.observation.preview.len() as f64,
                accepted: "an even number of distances (two per quaternion group)",
            });
        }
        for (i, d) in self.observation.preview.iter().enumerate() {
            if !(0.0..=50.0).contains(d) {
                return Err(ConfigError::OutOfRange {
                    field: format!("observation.preview[{i}]"),
                    value: *d,
                    accepted: "0 to 50 m ahead",
                });
            }
        }
        if let Some(n) = &self.observation.noise {
            if self.observation.mode != ObservationMode::Sensors {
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
        }
        if self.observation.actuator && self.action.mode != ActionMode::Active {
            return Err(ConfigError::Needs {
                field: "observation.actuator".into(),
                needs: "action.mode = \"active\" (the group holds strut forces)",
            });
        }
        positive_at_most(
            "action.max_force",
            self.action.max_force,
            MAX_FORCE,
            FORCE_RANGE,
        )?;
        if let Some(lag) = self.action.lag {
            positive_at_most("action.lag", lag, 1.0, "(0, 1] s")?;
        }
        if let Some(rate) = self.action.rate_limit {
            if self.action.mode != ActionMode::Active {
                return Err(ConfigError::Needs {
                    field: "action.rate_limit".into(),
                    needs: "action.mode = \"active\" (a force rate, N/s)",
                });
            }
            positive_at_most("action.rate_limit", rate, 1e8, "(0, 1e8] N/s")?;
        }
        if self.action.latency_steps > 0 && self.action.mode != ActionMode::Active {
            return Err(ConfigError::Needs {
                field: "action.latency_steps".into(),
                needs: "action.mode = \"active\" (latency delays active forces)",
            });
        }
        if self.action.latency_steps > 1 {
            return Err(ConfigError::OutOfRange {
                field: "action.latency_steps".into(),
                value: f64::from(self.action.latency_steps),
                accepted: "0 or 1 control steps",
            });
        }
        if let Some(r) = &self.randomize {
            r.validate(self)?;
        }
        let w = &self.reward;
        for (f, v) in [
            ("reward.w_acc", w.w_acc),
            ("reward.w_roll", w.w_roll),
            ("reward.k_rx", w.k_rx),
            ("reward.w_travel", w.w_travel),
            ("reward.w_tyre", w.w_tyre),
            ("reward.w_force", w.w_force),
            ("reward.w_roll_angle", w.w_roll_angle),
            ("reward.w_rate", w.w_rate),
        ] {
            non_negative(f, v)?;
        }
        positive("reward.scale", w.scale)?;
        positive_at_most(
            "episode.seconds",
            self.episode.seconds,
            MAX_DURATION,
            DURATION_RANGE,
        )?;
        within(
            "episode.control_dt",
            self.episode.control_dt,
            CONTROL_DT.0,
            CONTROL_DT.1,
            CONTROL_DT_RANGE,
        )?;
        positive_at_most(
            "episode.travel_limit",
            self.episode.travel_limit,
            1.0,
            "(0, 1] m",
        )?;
        if !(0.0..=0.02).contains(&self.episode.initial_noise) {
            return Err(ConfigError::OutOfRange {
                field: "episode.initial_noise".into(),
                value: self.episode.initial_noise,
                accepted: "0 to 0.02 m",
            });
        }
        Ok(())
    }
}
