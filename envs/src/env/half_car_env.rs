//! The suspension-control environment: the roll-plane half car (the passive car and every HIS
//! layout) and the full car (`suspension = "full-car-…"`).
//!
//! # Description
//! A roll-plane half car or a 7-DOF full car (passive, anti-roll bars or HIS,
//! `docs/physics.md`) drives over an ISO 8608 road or the paper's bump at 200 Hz control; the
//! agent adds strut forces (active) or sets valve openings (semi-active) to improve ride
//! comfort without using up the suspension travel.
//!
//! # Action space
//! `[-1, 1]^n`: active, n = struts (2; the full car 4, `[fl, fr, rl, rr]`), force
//! `u_i = a_i · max_force` on the body (+ up) at each strut;
//! semi-active, n = valves, opening `o = o_min + (a + 1)/2 (1 − o_min)`. Values outside are
//! clipped (`info.action_clipped`); NaN/inf or a wrong length is an error, state untouched.
//!
//! # Observation space
//! Groups of four (one quaternion each), every entry scaled to O(1) and clipped to ±10:
//!
//! | index | `sensors` | `full_state` |
//! |---|---|---|
//! | 0–3 | ẍ_s/10 [m/s²], θ̈/10 [rad/s²], ẋ_s [m/s], θ̇ [rad/s] | x_s, θ, x_ul, x_ur /0.1 [m, rad] |
//! | 4–7 | left: s_l/0.1 [m], ṡ_l [m/s], (p_lower − p₀)/1 MPa, (p_upper − p₀)/1 MPa | ẋ_s, θ̇, ẋ_ul, ẋ_ur [m/s, rad/s] |
//! | 8–11 | right: likewise | x_gl, x_gr /0.1 [m], ẋ_gl, ẋ_gr [m/s] |
//! | 12–15 | – | chamber pressures of the left and right strut cylinders /1 MPa |
//! | then, with `observation.lateral` | a_y/10 [m/s²], its change over the last step /10 [m/s³], θ/0.1 [rad], (s_l − s_r)/0.2 [m] | the same |
//! | then, with `observation.actuator` | acting force F_l, F_r and last command u_l, u_r, each /`max_force` | the same |
//! | then | preview: z_l, z_r at two distances ahead /0.1 [m], per pair | the same |
//!
//! Pressures are 0 for the passive car. `hisrl envs --describe ID` prints the layout.
//!
//! The full car (`sensors` only) has a body group of eight and one group per corner:
//!
//! | index | `sensors`, full car |
//! |---|---|
//! | 0–3 | z̈/10 [m/s²], θ̈/10, φ̈/10 [rad/s²], ż [m/s] |
//! | 4–7 | θ̇, φ̇ [rad/s], θ/0.1, φ/0.1 [rad] |
//! | 8–23 | per corner fl, fr, rl, rr: s/0.1 [m], ṡ [m/s], (p_lower − p₀), (p_upper − p₀) /1 MPa |
//! | then | `lateral` (its travel difference: the left struts' mean minus the right's), `actuator` (four forces, four commands), preview (of the front axle's tracks), as above |
//! With `observation.noise` the accelerations carry accelerometer noise and offset and the
//! travels the ride-height sensors' resolution ([`super::ObservationNoise`]).
//!
//! # Actuator
//! Active forces pass through the actuator of `[action]`: `latency_steps` (the command acts
//! one step later), a first-order `lag` and a `rate_limit`; the acting force is held over each
//! control step. The reward's force and force-rate terms are on the acting force.
//!
//! # Rewards
//! `r = −scale (w_acc a_w² + w_roll (k_rx θ̈_w)² [+ w_roll (k_ry φ̈_w)²] + w_roll_angle θ² + w_travel Σ s_i² +
//! w_tyre Σ (F_dyn,i/F_t0)² + w_force Σ (u_i/F_max)² + w_rate Σ (Δu_i/F_max)²)` with `a_w`, `θ̈_w` the ISO 2631 Wk / We weighted accelerations
//! (`info.acc_w`, `info.roll_acc_w`); on the full car the We-weighted pitch acceleration
//! `φ̈_w` (`info.pitch_acc_w`) joins the roll's with ISO 2631-1's `k_ry` ([`K_RY`]); sums run
//! over the struts; see [`super::RewardConfig`]. A terminating step (travel
//! limit, numerical failure) is also charged `max(cost, w_travel · limit²)` for every step left
//! (`reward.charge_remaining`), so that ending early never pays.
//!
//! # Starting state
//! Static equilibrium at x = 0 (random roads start level there), displaced by
//! `episode.initial_noise` (2 mm by default) in body heave, roll (and pitch) and wheel heave. Per episode
//! the road class, speed and road seed are drawn from the environment's ChaCha8 stream (road
//! seeds with the top bit set, [`TRAINING_SEED_BIT`]: held-out evaluation seeds are below
//! 2^63); the initial displacement follows from the road seed. With `[randomize]` a training
//! episode also draws its class and speed from those ranges, and its payload, fluid
//! temperature, actuator lag and sensor-noise scale from its road seed
//! ([`super::Randomization`]); held-out episodes run at the nominal point.
//!
//! # Episode end
//! `terminated`: a strut travel beyond `episode.travel_limit`, or a numerical failure
//! (`info.reason`). `truncated`: `episode.seconds` elapsed.
//!
//! # Version history
//! v0: first version.
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::config::{ActionMode, EnvConfig, ObservationMode, RoadKind};
use super::pinned::PinnedEnv;
use super::plant::{Plant, PlantConfig, K_RY};
use super::randomize::EpisodeDraw;
use super::spaces::BoxSpace;
use super::{Env, EnvError, Info, Transition};
use crate::corners::PerCorner;
use crate::error::ConfigError;
use crate::manoeuvre::{Manoeuvre, ManoeuvreKind};
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::physics::{Simulator, SuspensionConfig};

/// Set in every road seed an environment draws for itself (training): held-out evaluation
/// seeds are below 2^63, so the two sets are disjoint by construction.
pub const TRAINING_SEED_BIT: u64 = 1 << 63;
use crate::roads::{CombinedRoad, EventRoad, Iso8608Class, Iso8608Config, Iso8608Road, Road};
use crate::scenario::{BumpRun, BumpScenario};

/// Bound of every scaled observation entry.
const OBS_BOUND: f32 = 10.0;

/// The road of one episode, drawn at reset or given for held-out evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeSpec {
    /// Road class (random roads).
    pub class: Iso8608Class,
    /// Speed [m/s].
    pub speed: f64,
    /// Road seed (random roads).
    pub road_seed: u64,
}

/// The environment (half car or full car, by its suspension preset).
#[derive(Clone, Debug)]
pub struct HalfCarEnv {
    cfg: EnvConfig,
    /// The car and the inputs it holds over the next step.
    plant: Plant,
    obs_space: BoxSpace,
    act_space: BoxSpace,
    obs_names: Vec<String>,
    rng: ChaCha8Rng,
    road: CombinedRoad,
    episode: EpisodeSpec,
    steps: usize,
    max_steps: usize,
    over: bool,
    metrics: MetricsAccumulator,
    /// Static tyre loads [N], per corner.
    static_load: Vec<f64>,
    /// Node indices of the strut cylinders' chambers, `[lower, upper]` per corner.
    corner_nodes: Option<Vec<usize>>,
    /// Their equilibrium pressures [Pa absolute].
    p0: Vec<f64>,
    min_opening: Vec<f64>,
    episode_return: f64,
    /// The episode's driver manoeuvre, if any.
    manoeuvre: Option<Manoeuvre>,
    /// The car it was built on.
    plant_config: PlantConfig,
    /// The accelerometers' noise stream (`observation.noise`), reseeded from each road seed.
    noise_rng: ChaCha8Rng,
    /// This episode's constant accelerometer offsets `[heave, left, right]` [m/s²].
    accel_bias: [f64; 3],
    /// The last command per strut [N] (with `action.latency_steps = 1`, the one acting next);
    /// the first `corners` entries are used.
    command: [f64; 4],
    /// This episode's draws of `[randomize]` (the nominal point on held-out episodes).
    draw: EpisodeDraw,
    /// The simulator runs a randomised plant, not `suspension`.
    plant_randomized: bool,
}

/// Salt of the accelerometer-noise stream (`observation.noise`) on the road seed: a stream of
/// its own, so the road, manoeuvre and initial state draws are unchanged by it.
const SENSOR_NOISE_SALT: u64 = 0xacce_1e50_2015_0001;

impl HalfCarEnv {
    /// Builds the environment from its configuration (the suspension preset it names: a half
    /// car, or a full car).
    pub fn new(cfg: EnvConfig) -> Result<Self, ConfigError> {
        let plant = PlantConfig::load(&cfg.suspension)?;
        Self::with_plant(cfg, plant)
    }

    /// Rebuilds a pinned environment exactly (its suspension contents, not today's preset).
    pub fn from_pinned(pinned: &PinnedEnv) -> Result<Self, ConfigError> {
        Self::with_plant(pinned.config.clone(), pinned.suspension.clone())
    }

    /// Builds the environment of `cfg` on the given half-car suspension (`cfg.suspension`
    /// then only names it).
    pub fn with_suspension(
        cfg: EnvConfig,
        suspension: SuspensionConfig,
    ) -> Result<Self, ConfigError> {
        Self::with_plant(cfg, PlantConfig::Half(suspension))
    }

    /// Builds the environment of `cfg` on the given car (`cfg.suspension` then only names
    /// it).
    pub fn with_plant(cfg: EnvConfig, plant_config: PlantConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        if let PlantConfig::Full(_) = &plant_config {
            check_full_car_options(&cfg)?;
        }
        let plant = Plant::new(&plant_config, cfg.physics, cfg.episode.control_dt)?;
        let corners = plant.corners();
        let n_act = match cfg.action.mode {
            ActionMode::Active => corners,
            ActionMode::SemiActive => {
                if plant.n_valves() == 0 {
                    return Err(ConfigError::Needs {
                        field: "action.mode = \"semi_active\"".into(),
                        needs: "a suspension with valves (e.g. the half car's his-paper-valves)",
                    });
                }
                plant.n_valves()
            }
        };
        let corner_nodes = plant.strut_chamber_nodes();
        let p0 = initial_pressures(&plant, corner_nodes.as_deref());
        let min_opening = plant.valve_min_openings();
        let obs_names = observation_names(&cfg, corners);
        let static_load = plant.static_tyre_loads();
        let max_steps = (cfg.episode.seconds / cfg.episode.control_dt).round() as usize;
        let mut env = Self {
            obs_space: BoxSpace::uniform(obs_names.len(), -OBS_BOUND, OBS_BOUND),
            act_space: BoxSpace::uniform(n_act, -1.0, 1.0),
            obs_names,
            rng: ChaCha8Rng::seed_from_u64(0),
            road: CombinedRoad {
                random: None,
                events: EventRoad::default(),
            },
            episode: EpisodeSpec {
                class: Iso8608Class::C,
                speed: cfg.road.speed[0],
                road_seed: 0,
            },
            steps: 0,
            max_steps,
            over: true,
            metrics: MetricsAccumulator::new(cfg.episode.control_dt, &static_load),
            static_load,
            corner_nodes,
            p0,
            min_opening,
            episode_return: 0.0,
            manoeuvre: None,
            plant,
            cfg,
            plant_config,
            noise_rng: ChaCha8Rng::seed_from_u64(0),
            accel_bias: [0.0; 3],
            command: [0.0; 4],
            draw: EpisodeDraw::default(),
            plant_randomized: false,
        };
        env.start_episode(env.episode)?;
        Ok(env)
    }

    /// The configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.cfg
    }

    /// The car it runs (its contents, whatever preset name the config gives).
    pub fn plant_config(&self) -> &PlantConfig {
        &self.plant_config
    }

    /// The half car's suspension it runs, if it runs a half car.
    pub fn suspension(&self) -> Option<&SuspensionConfig> {
        self.plant_config.half_car()
    }

    /// This environment pinned (config and suspension contents), recording the overrides
    /// that gave it.
    pub fn pinned(&self, overrides: &[String]) -> PinnedEnv {
        PinnedEnv {
            config: self.cfg.clone(),
            suspension: self.plant_config.clone(),
            overrides: overrides.to_vec(),
        }
    }

    /// Hash of [`HalfCarEnv::pinned`]: what a policy file's `env_config_hash` is compared with.
    pub fn config_hash(&self) -> String {
        self.pinned(&[]).hash()
    }

    /// Names (with scale) of the observation entries, in order.
    pub fn observation_names(&self) -> &[String] {
        &self.obs_names
    }

    /// The observation of the car at rest: static equilibrium on a flat road, no force, no
    /// turn (what a controller that applies no force at rest sees there).
    pub fn rest_observation(&self) -> Result<Vec<f32>, ConfigError> {
        let mut cfg = self.cfg.clone();
        cfg.road.kind = RoadKind::Flat;
        // valid for any episode length
        cfg.road.bump_time = 0.0;
        cfg.episode.initial_noise = 0.0;
        cfg.observation.noise = None;
        cfg.randomize = None;
        let mut env = Self::with_plant(cfg, self.plant_config.clone())?;
        Ok(env.reset(Some(0)).0)
    }

    /// The left–right mirror image of its observations and actions (see
    /// [`super::mirror_of`]); an error when it has none.
    pub fn mirror(&self) -> Result<super::Mirror, ConfigError> {
        super::mirror_of(
            &self.cfg.id,
            &self.obs_names,
            self.cfg.action.mode,
            self.plant.half_tracks(),
            self.plant.corners(),
        )
    }

    /// The half car's simulator (true state for oracle controllers, model for LQR design);
    /// `None` on a full car.
    pub fn simulator(&self) -> Option<&Simulator> {
        self.plant.half_car()
    }

    /// The car being stepped.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// Struts: 2 (half car) or 4 (full car).
    pub fn corners(&self) -> usize {
        self.plant.corners()
    }

    /// The current episode's road.
    pub fn episode(&self) -> EpisodeSpec {
        self.episode
    }

    /// The current episode's driver manoeuvre, if any.
    pub fn manoeuvre(&self) -> Option<Manoeuvre> {
        self.manoeuvre
    }

    /// Road heights and rates under the wheels now `([x_gl, x_gr], [ẋ_gl, ẋ_gr])`.
    pub fn road_now(&mut self) -> ([f64; 2], [f64; 2]) {
        let s = self.road.sample(self.plant.position());
        let v = self.episode.speed;
        (s.height, [s.slope[0] * v, s.slope[1] * v])
    }

    /// Road heights under the wheels now [m], per corner (the full car's rear wheels on the
    /// front's tracks a wheelbase behind).
    pub fn road_heights(&mut self) -> PerCorner<f64> {
        match &self.plant {
            Plant::Half { .. } => PerCorner::from_slice(&self.road_now().0),
            Plant::Full { sim, .. } => PerCorner::from_slice(&sim.signals().road),
        }
    }

    /// Draws the next episode's road from the environment's stream.
    fn draw_episode(&mut self) -> EpisodeSpec {
        let r = &self.cfg.road;
        let dr = self.cfg.randomize.as_ref();
        let classes = match dr {
            Some(d) if !d.classes.is_empty() => &d.classes,
            _ => &r.classes,
        };
        let class = classes[self.rng.random_range(0..classes.len().max(1))];
        let [lo, hi] = dr.and_then(|d| d.speed).unwrap_or(r.speed);
        let speed = if hi > lo {
            self.rng.random_range(lo..=hi)
        } else {
            lo
        };
        EpisodeSpec {
            class,
            speed,
            road_seed: self.rng.next_u64() | TRAINING_SEED_BIT,
        }
    }

    /// The manoeuvre of an episode: the fixed one of a `cornering` / `fishhook` env, or on random
    /// roads one drawn from the road seed with `road.manoeuvre_probability`.
    fn episode_manoeuvre(&self, spec: &EpisodeSpec) -> Option<Manoeuvre> {
        let r = &self.cfg.road;
        if let Some(kind) = r.kind.manoeuvre() {
            return Some(Manoeuvre::new(kind, r.lateral_g, r.bump_time));
        }
        if r.kind != RoadKind::Road || r.manoeuvre_probability <= 0.0 {
            return None;
        }
        let mut draw = ChaCha8Rng::seed_from_u64(spec.road_seed ^ 0x1a7e_2a1a_cce1_0001);
        if draw.random::<f64>() >= r.manoeuvre_probability {
            return None;
        }
        let kind = if draw.random::<bool>() {
            ManoeuvreKind::Cornering
        } else {
            ManoeuvreKind::Fishhook
        };
        let [lo, hi] = r.manoeuvre_g;
        let peak = lo + (hi - lo) * draw.random::<f64>();
        let start = 0.5 * self.cfg.episode.seconds * draw.random::<f64>();
        let m = Manoeuvre::new(kind, peak, start);
        // either way round, equally likely: turns all one way would teach a controller to lean
        // into the next one in advance (measured: a static 0.5° lean on a flat road)
        Some(if draw.random::<bool>() { m.mirror() } else { m })
    }

    /// Whether the random-road episode `spec` runs on a flat road (`road.flat_probability`,
    /// drawn from its road seed; training roads only).
    fn flat_episode(&self, spec: &EpisodeSpec) -> bool {
        let p = self.cfg.road.flat_probability;
        p > 0.0
            && spec.road_seed & TRAINING_SEED_BIT != 0
            && ChaCha8Rng::seed_from_u64(spec.road_seed ^ 0xf1a7_0000_0000_0001).random::<f64>() < p
    }

    /// The random bump of the random-road episode `spec` (`road.random_bumps`, drawn from its
    /// road seed; training roads only): which wheels and the run, `None` for a road episode.
    pub fn random_bump(&self, spec: &EpisodeSpec) -> Option<(BumpScenario, BumpRun)> {
        let b = self.cfg.road.random_bumps.as_ref()?;
        if self.cfg.road.kind != RoadKind::Road || spec.road_seed & TRAINING_SEED_BIT == 0 {
            return None;
        }
        let mut draw = ChaCha8Rng::seed_from_u64(spec.road_seed ^ 0xb0b5_0000_0000_0001);
        if draw.random::<f64>() >= b.probability {
            return None;
        }
        let pick = |[lo, hi]: [f64; 2], u: f64| lo + (hi - lo) * u;
        let side = [
            BumpScenario::BumpLeft,
            BumpScenario::BumpRight,
            BumpScenario::BumpBoth,
        ][draw.random_range(0..3)];
        let seconds = self.cfg.episode.seconds;
        let run = BumpRun {
            height: pick(b.height, draw.random()),
            length: pick(b.length, draw.random()),
            speed: spec.speed,
            start_time: pick([0.2f64.min(0.4 * seconds), 0.4 * seconds], draw.random()),
            duration: seconds,
        };
        Some((side, run))
    }

    /// Starts an episode on a given road (held-out evaluation uses this directly).
    pub fn start_episode(&mut self, spec: EpisodeSpec) -> Result<(), ConfigError> {
        let random_bump = self.random_bump(&spec);
        let r = &self.cfg.road;
        self.road = if let Some((side, run)) = &random_bump {
            CombinedRoad {
                random: None,
                events: run.road(*side),
            }
        } else {
            match r.kind.bump() {
                Some(kind) => CombinedRoad {
                    random: None,
                    events: BumpRun {
                        height: r.bump_height,
                        length: r.bump_length,
                        speed: spec.speed,
                        start_time: r.bump_time,
                        duration: self.cfg.episode.seconds,
                    }
                    .road(kind),
                },
                None if r.kind.manoeuvre().is_some()
                    || r.kind == RoadKind::Flat
                    || self.flat_episode(&spec) =>
                {
                    CombinedRoad {
                        random: None,
                        events: EventRoad::default(),
                    }
                }
                None => CombinedRoad {
                    random: Some(Iso8608Road::new(Iso8608Config {
                        class: spec.class,
                        seed: spec.road_seed,
                        coherence: r.coherence,
                        ..Iso8608Config::default()
                    })?),
                    events: EventRoad::default(),
                },
            }
        };
        self.manoeuvre = self.episode_manoeuvre(&spec);
        self.episode = spec;
        self.randomize_plant(&spec)?;
        self.plant.reset();
        let sigma = self.cfg.episode.initial_noise;
        if sigma > 0.0 {
            let mut noise = ChaCha8Rng::seed_from_u64(spec.road_seed ^ 0x5eed_1a17_0000_0001);
            let mut x = self.plant.state().to_vec();
            // body heave, roll (and pitch), then each wheel's heave
            let mut scales = self.plant.body_scales();
            scales.extend(std::iter::repeat_n(1.0, self.plant.corners()));
            for (k, scale) in scales.into_iter().enumerate() {
                let z: f64 = StandardNormal.sample(&mut noise);
                x[k] = sigma * scale * z;
            }
            // finite by construction: a validated σ times a normal draw
            self.plant
                .set_state(&x)
                .unwrap_or_else(|e| unreachable!("initial noise state rejected: {e}"));
        }
        if let Some(n) = &self.cfg.observation.noise {
            self.noise_rng = ChaCha8Rng::seed_from_u64(spec.road_seed ^ SENSOR_NOISE_SALT);
            for b in &mut self.accel_bias {
                let z: f64 = StandardNormal.sample(&mut self.noise_rng);
                *b = self.draw.noise_scale * n.accel_bias * z;
            }
        }
        self.metrics = MetricsAccumulator::new(self.cfg.episode.control_dt, &self.static_load)
            .with_action_capacity(self.max_steps, self.act_space.dim());
        self.plant.clear_inputs();
        self.command = [0.0; 4];
        self.steps = 0;
        self.over = false;
        self.episode_return = 0.0;
        Ok(())
    }

    /// Draws the `[randomize]` values of a training episode (the nominal point for held-out
    /// ones) and builds its plant when they change it.
    fn randomize_plant(&mut self, spec: &EpisodeSpec) -> Result<(), ConfigError> {
        let training = spec.road_seed & TRAINING_SEED_BIT != 0;
        let dr = self.cfg.randomize.as_ref().filter(|_| training);
        self.draw = dr.map_or(EpisodeDraw::default(), |d| d.draw(spec.road_seed));
        let changes = dr.is_some_and(|d| d.changes_plant());
        if changes || self.plant_randomized {
            let config = match &self.plant_config {
                // a full car's `[randomize]` leaves its plant alone (`check_full_car_options`)
                PlantConfig::Half(s) if changes => PlantConfig::Half(self.draw.suspension(s)),
                c => c.clone(),
            };
            self.plant = Plant::new(&config, self.cfg.physics, self.cfg.episode.control_dt)?;
            self.p0 = initial_pressures(&self.plant, self.corner_nodes.as_deref());
            self.static_load = self.plant.static_tyre_loads();
            self.plant_randomized = changes;
        }
        Ok(())
    }

    /// This episode's draws of `[randomize]` (the nominal point on held-out episodes).
    pub fn episode_draw(&self) -> EpisodeDraw {
        self.draw
    }

    /// Resets onto a given road and writes the first observation.
    pub fn reset_to(&mut self, spec: EpisodeSpec, obs: &mut [f32]) -> Result<Info, ConfigError> {
        self.start_episode(spec)?;
        self.write_observation(obs);
        Ok(self.info(false, None))
    }

    fn write_observation(&mut self, obs: &mut [f32]) {
        let Self {
            plant,
            road,
            cfg,
            episode,
            corner_nodes,
            p0,
            manoeuvre,
            noise_rng,
            accel_bias,
            draw,
            command,
            ..
        } = self;
        let pos = plant.position();
        let v = episode.speed;
        let nq = plant.n_q();
        let p = corner_pressures(corner_nodes.as_deref(), p0, plant.pressure());
        let mut k = 0;
        let mut put = |value: f64| {
            obs[k] = (value as f32).clamp(-OBS_BOUND, OBS_BOUND);
            k += 1;
        };
        // the travels as the ride-height sensors read them (`sensors` mode with noise)
        let mut travel = PerCorner::<f64>::from_slice(plant.travel());
        let x = plant.state();
        match &*plant {
            Plant::Full { sim, .. } => {
                // sensors only (`check_full_car_options`): the body, then each corner
                let s = sim.signals();
                for value in [s.acc_heave / 10.0, s.acc_roll / 10.0, s.acc_pitch / 10.0] {
                    put(value);
                }
                for value in [x[nq], x[nq + 1], x[nq + 2], x[1] / 0.1, x[2] / 0.1] {
                    put(value);
                }
                for i in 0..4 {
                    for value in [travel[i] / 0.1, s.travel_rate[i], p[2 * i], p[2 * i + 1]] {
                        put(value);
                    }
                }
            }
            Plant::Half { sim, .. } => {
                let s = sim.signals();
                match cfg.observation.mode {
                    ObservationMode::Sensors => {
                        let (mut acc_heave, mut acc_roll) = (s.acc_heave, s.acc_roll);
                        let mut travel_rate = s.travel_rate;
                        let mut roll_rate = x[nq + 1];
                        if let Some(n) = &cfg.observation.noise {
                            let dt = cfg.episode.control_dt;
                            // a heave accelerometer at the centre of gravity, and two at the
                            // half tracks whose difference over the track is the roll
                            // acceleration
                            let sigma = draw.noise_scale * n.accel_density * (0.5 / dt).sqrt();
                            let v = &sim.model().config().vehicle;
                            let track = v.half_track_left + v.half_track_right;
                            let mut e = [0.0; 3];
                            for (e, b) in e.iter_mut().zip(accel_bias.iter()) {
                                let z: f64 = StandardNormal.sample(noise_rng);
                                *e = b + sigma * z;
                            }
                            acc_heave += e[0];
                            acc_roll += (e[2] - e[1]) / track;
                            // ride-height sensors: the travel rounded to their resolution, its
                            // rate with the noise of a difference of two such readings over
                            // one step
                            let q = draw.noise_scale * n.travel_resolution;
                            if q > 0.0 {
                                for i in 0..2 {
                                    let z: f64 = StandardNormal.sample(noise_rng);
                                    travel[i] = (travel[i] / q).round() * q;
                                    travel_rate[i] += q / (6f64.sqrt() * dt) * z;
                                }
                            }
                            // the roll-rate gyro, white like the accelerometers
                            if n.gyro_density > 0.0 {
                                let z: f64 = StandardNormal.sample(noise_rng);
                                roll_rate +=
                                    draw.noise_scale * n.gyro_density * (0.5 / dt).sqrt() * z;
                            }
                        }
                        for value in [acc_heave / 10.0, acc_roll / 10.0, x[nq], roll_rate] {
                            put(value);
                        }
                        for i in 0..2 {
                            for value in [travel[i] / 0.1, travel_rate[i], p[2 * i], p[2 * i + 1]] {
                                put(value);
                            }
                        }
                    }
                    ObservationMode::FullState => {
                        for value in x.iter().take(4) {
                            put(value / 0.1);
                        }
                        for value in &x[nq..nq + 4] {
                            put(*value);
                        }
                        let r = road.sample(pos);
                        for value in [
                            r.height[0] / 0.1,
                            r.height[1] / 0.1,
                            r.slope[0] * v,
                            r.slope[1] * v,
                        ] {
                            put(value);
                        }
                        for value in p.iter() {
                            put(*value);
                        }
                    }
                }
            }
        }
        if cfg.observation.lateral {
            let dt = cfg.episode.control_dt;
            let a_y = |t: f64| manoeuvre.map_or(0.0, |m| m.lateral_acc(t));
            let t = plant.time();
            let (left, right) = side_means(&travel);
            for value in [
                a_y(t) / 10.0,
                (a_y(t) - a_y(t - dt)) / dt / 10.0,
                x[1] / 0.1,
                (left - right) / 0.2,
            ] {
                put(value);
            }
        }
        if cfg.observation.actuator {
            let fmax = cfg.action.max_force;
            for f in plant.acting_force() {
                put(f / fmax);
            }
            for c in &command[..plant.corners()] {
                put(c / fmax);
            }
        }
        for d in &cfg.observation.preview {
            let r = road.sample(pos + d);
            put(r.height[0] / 0.1);
            put(r.height[1] / 0.1);
        }
    }

    fn info(&self, action_clipped: bool, reason: Option<&'static str>) -> Info {
        let plant = &self.plant;
        let tyre_load = PerCorner::from_slice(plant.tyre_load());
        let mut contact = PerCorner::zeros(tyre_load.len());
        for (c, f) in contact.iter_mut().zip(tyre_load.iter()) {
            *c = *f > 0.0;
        }
        Info {
            acc_w: 0.0,
            roll_acc_w: 0.0,
            pitch_acc_w: 0.0,
            travel: PerCorner::from_slice(plant.travel()),
            tyre_load,
            contact,
            cavitated_nodes: plant.cavitated_nodes(),
            corner_pressure: corner_pressures(
                self.corner_nodes.as_deref(),
                &self.p0,
                plant.pressure(),
            ),
            force: PerCorner::from_slice(plant.force()),
            action_clipped,
            reason,
            episode: None,
        }
    }

    /// Metrics of the episode so far.
    pub fn episode_metrics(&self) -> Metrics {
        self.metrics.finish()
    }
}

/// Strut-cylinder chamber pressures relative to equilibrium [MPa], `[lower, upper]` per
/// corner (0 without HIS).
fn corner_pressures(nodes: Option<&[usize]>, p0: &[f64], pressure: &[f64]) -> PerCorner<f64, 8> {
    let mut out = PerCorner::zeros(p0.len());
    if let Some(nodes) = nodes {
        for ((o, &j), p0) in out.iter_mut().zip(nodes).zip(p0) {
            *o = (pressure[j] - p0) * 1e-6;
        }
    }
    out
}

/// The equilibrium pressures of the strut chambers `nodes` (zeros, two per corner, without).
fn initial_pressures(plant: &Plant, nodes: Option<&[usize]>) -> Vec<f64> {
    match nodes {
        Some(nodes) => nodes.iter().map(|&j| plant.initial_pressure(j)).collect(),
        None => vec![0.0; 2 * plant.corners()],
    }
}

/// The means of the left (even) and right (odd) corners' values.
fn side_means(v: &[f64]) -> (f64, f64) {
    let per_side = 0.5 * v.len() as f64;
    let mean = |start: usize| v.iter().skip(start).step_by(2).sum::<f64>() / per_side;
    (mean(0), mean(1))
}

/// What the full car's environment does not have yet, refused by name: the full-state
/// observation, sensor noise and a randomised plant.
fn check_full_car_options(cfg: &EnvConfig) -> Result<(), ConfigError> {
    let refuse = |field: &str, needs: &'static str| ConfigError::Needs {
        field: field.into(),
        needs,
    };
    if cfg.observation.mode != ObservationMode::Sensors {
        return Err(refuse(
            "observation.mode = \"full_state\"",
            "the half car (the full car has the sensors observation only)",
        ));
    }
    if cfg.observation.noise.is_some() {
        return Err(refuse(
            "observation.noise",
            "the half car (the full car has no sensor-noise model yet)",
        ));
    }
    if cfg.randomize.as_ref().is_some_and(|d| d.changes_plant()) {
        return Err(super::randomize::full_car_plant_randomization());
    }
    Ok(())
}

/// The full car's corners as named in its observation entries, in corner order.
const FULL_CAR_CORNERS: [&str; 4] = ["front left", "front right", "rear left", "rear right"];

/// Observation entry names (with their scaling) for a configuration on a car of `corners`
/// struts (2: half car, 4: full car).
pub fn observation_names(cfg: &EnvConfig, corners: usize) -> Vec<String> {
    let sides: &[&str] = if corners == 4 {
        &FULL_CAR_CORNERS
    } else {
        &["left", "right"]
    };
    let mut names: Vec<String> = match cfg.observation.mode {
        ObservationMode::Sensors if corners == 4 => {
            let mut names: Vec<String> = [
                "body: heave acc /10 [m/s2]",
                "body: roll acc /10 [rad/s2]",
                "body: pitch acc /10 [rad/s2]",
                "body: heave rate [m/s]",
                "body: roll rate [rad/s]",
                "body: pitch rate [rad/s]",
                "body: roll /0.1 [rad]",
                "body: pitch /0.1 [rad]",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect();
            for c in sides {
                for what in [
                    "travel /0.1 [m]",
                    "travel rate [m/s]",
                    "lower chamber dp [MPa]",
                    "upper chamber dp [MPa]",
                ] {
                    names.push(format!("{c}: {what}"));
                }
            }
            names
        }
        ObservationMode::Sensors => [
            "body: heave acc /10 [m/s2]",
            "body: roll acc /10 [rad/s2]",
            "body: heave rate [m/s]",
            "body: roll rate [rad/s]",
            "left: travel /0.1 [m]",
            "left: travel rate [m/s]",
            "left: lower chamber dp [MPa]",
            "left: upper chamber dp [MPa]",
            "right: travel /0.1 [m]",
            "right: travel rate [m/s]",
            "right: lower chamber dp [MPa]",
            "right: upper chamber dp [MPa]",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        ObservationMode::FullState => [
            "pos: body heave /0.1 [m]",
            "pos: roll /0.1 [rad]",
            "pos: left wheel /0.1 [m]",
            "pos: right wheel /0.1 [m]",
            "vel: body heave [m/s]",
            "vel: roll [rad/s]",
            "vel: left wheel [m/s]",
            "vel: right wheel [m/s]",
            "road: left height /0.1 [m]",
            "road: right height /0.1 [m]",
            "road: left rate [m/s]",
            "road: right rate [m/s]",
            "pressure: left lower dp [MPa]",
            "pressure: left upper dp [MPa]",
            "pressure: right lower dp [MPa]",
            "pressure: right upper dp [MPa]",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    };
    if cfg.observation.lateral {
        for n in [
            "lateral: a_y /10 [m/s2]",
            "lateral: a_y rate /10 [m/s3]",
            "lateral: roll /0.1 [rad]",
            "lateral: travel difference /0.2 [m]",
        ] {
            names.push(n.to_string());
        }
    }
    if cfg.observation.actuator {
        for what in ["force", "command"] {
            for c in sides {
                names.push(format!("actuator: {c} {what} /Fmax [-]"));
            }
        }
    }
    for d in &cfg.observation.preview {
        names.push(format!("preview {d} m: left height /0.1 [m]"));
        names.push(format!("preview {d} m: right height /0.1 [m]"));
    }
    names
}

impl Env for HalfCarEnv {
    fn observation_space(&self) -> &BoxSpace {
        &self.obs_space
    }

    fn action_space(&self) -> &BoxSpace {
        &self.act_space
    }

    fn reset_into(&mut self, seed: Option<u64>, obs: &mut [f32]) -> Info {
        if let Some(seed) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(seed);
        }
        let spec = self.draw_episode();
        // the configuration was validated at construction: a road always builds
        self.start_episode(spec)
            .unwrap_or_else(|e| unreachable!("validated road failed to build: {e}"));
        self.write_observation(obs);
        self.info(false, None)
    }

    fn step_into(&mut self, action: &[f32], obs: &mut [f32]) -> Result<Transition, EnvError> {
        if self.over {
            return Err(EnvError::EpisodeOver);
        }
        let n = self.act_space.dim();
        if action.len() != n {
            return Err(EnvError::ActionLength {
                got: action.len(),
                expected: n,
            });
        }
        if let Some((index, &value)) = action.iter().enumerate().find(|(_, a)| !a.is_finite()) {
            return Err(EnvError::InvalidAction { index, value });
        }
        let clipped = action.iter().any(|a| a.abs() > 1.0);
        let a = |i: usize| f64::from(action[i].clamp(-1.0, 1.0));
        let dt = self.cfg.episode.control_dt;
        let corners = self.plant.corners();
        let previous_force = PerCorner::<f64>::from_slice(self.plant.acting_force());
        let lag = self.draw.lag.or(self.cfg.action.lag);
        // the share of the way to its target an actuator moves in one step
        let follow = lag.map_or(1.0, |tau| 1.0 - (-dt / tau).exp());
        let latency = self.cfg.action.latency_steps > 0;
        match self.cfg.action.mode {
            ActionMode::Active => {
                let max_step = self.cfg.action.rate_limit.map(|r| r * dt);
                let forces = self.plant.force_mut();
                for (i, force) in forces.iter_mut().enumerate() {
                    let command = a(i) * self.cfg.action.max_force;
                    let target = if latency { self.command[i] } else { command };
                    self.command[i] = command;
                    let f = *force;
                    // exactly the target without a lag or rate limit
                    let moved = match lag {
                        Some(_) => f + (target - f) * follow,
                        None => target,
                    };
                    *force = match max_step {
                        Some(m) => f + (moved - f).clamp(-m, m),
                        None => moved,
                    };
                }
            }
            ActionMode::SemiActive => {
                for (i, o) in self.plant.valve_opening_mut().iter_mut().enumerate() {
                    let lo = self.min_opening[i];
                    let target = lo + 0.5 * (a(i) + 1.0) * (1.0 - lo);
                    *o = match lag {
                        Some(_) => *o + (target - *o) * follow,
                        None => target,
                    };
                }
            }
        }
        self.steps += 1;
        let speed = self.episode.speed;
        let a_y = self
            .manoeuvre
            .map_or(0.0, |m| m.lateral_acc(self.plant.time()));
        self.plant.set_lateral_acc(a_y);
        if self.plant.step(&mut self.road, speed).is_err() {
            self.over = true;
            self.write_observation(obs);
            let reward = -self.remaining_charge(0.0);
            self.episode_return += reward;
            let mut info = self.info(clipped, Some("numerical failure"));
            info.episode = Some(self.summary());
            return Ok(Transition {
                reward,
                terminated: true,
                truncated: false,
                info,
            });
        }
        // the metrics' ISO filters give the reward's weighted signals: one filter pass per step
        let weighted = self.metrics.push(&self.plant.sample());
        self.metrics.push_action((0..n).map(a));
        let w = &self.cfg.reward;
        let roll = self.plant.state()[1];
        let mut cost = w.w_acc * weighted.heave * weighted.heave
            + w.w_roll * (w.k_rx * weighted.roll).powi(2)
            + w.w_roll_angle * roll * roll;
        if corners == 4 {
            cost += w.w_roll * (K_RY * weighted.pitch).powi(2);
        }
        let (travel, tyre_load) = (self.plant.travel(), self.plant.tyre_load());
        let force = self.plant.acting_force();
        for i in 0..corners {
            let tyre = (tyre_load[i] - self.static_load[i]) / self.static_load[i];
            let u = force[i] / self.cfg.action.max_force;
            let du = (force[i] - previous_force[i]) / self.cfg.action.max_force;
            cost += w.w_travel * travel[i].powi(2) + w.w_tyre * tyre * tyre;
            if self.cfg.action.mode == ActionMode::Active {
                cost += w.w_force * u * u + w.w_rate * du * du;
            }
        }
        let terminated = travel
            .iter()
            .any(|s| s.abs() > self.cfg.episode.travel_limit);
        let reward = -w.scale * cost
            - if terminated {
                self.remaining_charge(cost)
            } else {
                0.0
            };
        let truncated = !terminated && self.steps >= self.max_steps;
        self.episode_return += reward;
        self.over = terminated || truncated;
        self.write_observation(obs);
        let mut info = self.info(clipped, terminated.then_some("travel limit"));
        info.acc_w = weighted.heave;
        info.roll_acc_w = weighted.roll;
        info.pitch_acc_w = weighted.pitch;
        if self.over {
            info.episode = Some(self.summary());
        }
        Ok(Transition {
            reward,
            terminated,
            truncated,
            info,
        })
    }
}

impl HalfCarEnv {
    /// What ending at this step costs in reward: `scale · max(cost, w_travel · limit²)` per
    /// step left (0 without `reward.charge_remaining`).
    fn remaining_charge(&self, cost: f64) -> f64 {
        let w = &self.cfg.reward;
        if !w.charge_remaining {
            return 0.0;
        }
        let floor = w.w_travel * self.cfg.episode.travel_limit.powi(2);
        let left = self.max_steps.saturating_sub(self.steps) as f64;
        w.scale * cost.max(floor) * left
    }

    fn summary(&self) -> super::EpisodeSummary {
        super::EpisodeSummary {
            episode_return: self.episode_return,
            length: self.steps,
            metrics: self.metrics.finish(),
        }
    }
}
