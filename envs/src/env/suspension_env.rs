//! The suspension-control environment [`SuspensionEnv`]: the roll-plane half car (the passive
//! car and every HIS layout) and the full car (`suspension = "full-car-…"`).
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
//! Groups of four (one quaternion each), every entry scaled to O(1) and clipped to ±10; the
//! [`super::ObservationLayout`] lists each entry's quantity, corner, scale and mirror:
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
//! Pressures are 0 for the passive car. `hisrl envs --describe ID` prints the layout. With
//! `observation.noise` (the half car's `sensors` mode) the accelerations carry accelerometer
//! noise and offset, the roll rate gyro noise and the travels the ride-height sensors'
//! resolution ([`super::ObservationNoise`]).
//!
//! The full car (`sensors` only, without noise) has a body group of eight and one group per
//! corner:
//!
//! | index | `sensors`, full car |
//! |---|---|
//! | 0–3 | z̈/10 [m/s²], θ̈/10, φ̈/10 [rad/s²], ż [m/s] |
//! | 4–7 | θ̇, φ̇ [rad/s], θ/0.1, φ/0.1 [rad] |
//! | 8–23 | per corner fl, fr, rl, rr: s/0.1 [m], ṡ [m/s], (p_lower − p₀), (p_upper − p₀) /1 MPa |
//! | then | `lateral` (its travel difference: the left struts' mean minus the right's), `actuator` (four forces, four commands), preview (of the front axle's tracks), as above |
//!
//! # Actuator
//! Active forces pass through the actuator of `[action]` (`actuator.rs`): `latency_steps`
//! (the command acts one step later), a first-order `lag` and a `rate_limit`; the acting force
//! is held over each control step. The reward's force and force-rate terms are on the acting
//! force.
//!
//! # Rewards
//! `r = −scale (w_acc a_w² + w_roll (k_rx θ̈_w)² [+ w_roll (k_ry φ̈_w)²] + w_roll_angle θ² +
//! w_travel Σ s_i² + w_tyre Σ (F_dyn,i/F_t0)² + w_force Σ (u_i/F_max)² + w_rate Σ (Δu_i/F_max)²)`
//! (`reward.rs`) with `a_w`, `θ̈_w` the ISO 2631 Wk / We weighted accelerations (`info.acc_w`,
//! `info.roll_acc_w`); on the full car the We-weighted pitch acceleration `φ̈_w`
//! (`info.pitch_acc_w`) joins the roll's with ISO 2631-1's `k_ry` ([`super::K_RY`]); sums run
//! over the struts; see [`super::RewardConfig`]. A terminating step (travel limit, numerical
//! failure) is also charged `max(cost, w_travel · limit²)` for every step left
//! (`reward.charge_remaining`), so that ending early never pays.
//!
//! # Starting state
//! Static equilibrium at x = 0 (random roads start level there), displaced by
//! `episode.initial_noise` (2 mm by default) in body heave, roll (and pitch) and wheel heave.
//! Per episode the road class, speed and road seed are drawn from the environment's ChaCha8
//! stream (road seeds with the top bit set, [`super::TRAINING_SEED_BIT`]: held-out evaluation
//! seeds are below 2^63); the initial displacement follows from the road seed
//! (`episode_draw.rs`, a salted stream per draw). With `[randomize]` a training episode also
//! draws its class and speed from those ranges, and its payload, fluid temperature, actuator
//! lag and sensor-noise scale from its road seed ([`super::Randomization`]); held-out
//! episodes run at the nominal point.
//!
//! # Episode end
//! `terminated`: a strut travel beyond `episode.travel_limit`, or a numerical failure
//! (`info.reason`). `truncated`: `episode.seconds` elapsed.
//!
//! # Version history
//! v0: first version.
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::config::{EnvConfig, RoadKind};
use super::episode_draw::{self, EpisodeSpec};
use super::frame_history::FrameHistory;
use super::observation::{self, corner_pressures, initial_pressures, OBS_BOUND};
use super::observation_layout::ObservationLayout;
use super::pinned::PinnedEnv;
use super::plant::{CarKind, Plant, PlantConfig};
use super::randomize::EpisodeDraw;
use super::reward::CostTerms;
use super::sensor_filters::SensorFilters;
use super::spaces::BoxSpace;
use super::Info;
use crate::corners::PerCorner;
use crate::error::ConfigError;
use crate::manoeuvre::Manoeuvre;
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::physics::{Simulator, SuspensionConfig};
use crate::roads::{CombinedRoad, EventRoad, Iso8608Class, Road, TrackSample};
use crate::scenario::{BumpRun, BumpScenario};

/// The suspension-control environment: the half car or the full car, by its suspension
/// preset (the module doc above is its Gymnasium-style description).
#[derive(Clone, Debug)]
pub struct SuspensionEnv {
    pub(super) cfg: EnvConfig,
    /// The car and the inputs it holds over the next step.
    pub(super) plant: Plant,
    pub(super) obs_space: BoxSpace,
    pub(super) act_space: BoxSpace,
    pub(super) layout: ObservationLayout,
    pub(super) rng: ChaCha8Rng,
    pub(super) road: CombinedRoad,
    pub(super) episode: EpisodeSpec,
    pub(super) steps: usize,
    pub(super) max_steps: usize,
    pub(super) over: bool,
    pub(super) metrics: MetricsAccumulator,
    /// Static tyre loads [N], per corner.
    pub(super) static_load: Vec<f64>,
    /// Node indices of the strut cylinders' chambers, `[lower, upper]` per corner.
    pub(super) corner_nodes: Option<Vec<usize>>,
    /// Their equilibrium pressures [Pa absolute].
    pub(super) p0: Vec<f64>,
    pub(super) min_opening: Vec<f64>,
    pub(super) episode_return: f64,
    /// This episode's cost so far by term, `scale` included.
    pub(super) episode_cost: CostTerms,
    /// This episode's charge for ending early.
    pub(super) early_end_charge: f64,
    /// The episode's driver manoeuvre, if any.
    pub(super) manoeuvre: Option<Manoeuvre>,
    /// The car it was built on.
    pub(super) plant_config: PlantConfig,
    /// The accelerometers' noise stream (`observation.noise`), reseeded from each road seed.
    pub(super) noise_rng: ChaCha8Rng,
    /// This episode's constant accelerometer offsets `[heave, left, right]` [m/s²].
    pub(super) accel_bias: [f64; 3],
    /// The sensors' band limits of this episode (`observation.noise.*_bandwidth`).
    pub(super) sensor_filters: Option<SensorFilters>,
    /// The past frames the observation appends (`observation.history`).
    pub(super) frames: Option<FrameHistory>,
    /// The last command per strut [N] (with `action.latency_steps = 1`, the one acting next);
    /// the first `corners` entries are used.
    pub(super) command: [f64; 4],
    /// This episode's draws of `[randomize]` (the nominal point on held-out episodes).
    pub(super) draw: EpisodeDraw,
    /// The simulator runs a randomised plant, not `suspension`.
    pub(super) plant_randomized: bool,
}

/// The old name of [`SuspensionEnv`] (from when it ran the half car only).
#[deprecated(note = "renamed SuspensionEnv: it runs the half car and the full car")]
pub type HalfCarEnv = SuspensionEnv;

impl SuspensionEnv {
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
    /// it; `road.contact`, when set, overrides its tyres' contact).
    pub fn with_plant(cfg: EnvConfig, plant_config: PlantConfig) -> Result<Self, ConfigError> {
        cfg.validate_for(plant_config.kind())?;
        let plant_config = match cfg.road.contact {
            Some(contact) => plant_config.with_contact(contact),
            None => plant_config,
        };
        let plant = Plant::new(&plant_config, cfg.physics, cfg.episode.control_dt)?;
        let n_act = match cfg.action.mode {
            super::ActionMode::Active => plant.corners(),
            super::ActionMode::SemiActive => {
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
        let layout = ObservationLayout::new(&cfg, plant.kind());
        let frames = FrameHistory::new(
            layout.frame_len(),
            cfg.observation.history,
            cfg.observation.history_stride,
        );
        let static_load = plant.static_tyre_loads();
        let max_steps = (cfg.episode.seconds / cfg.episode.control_dt).round() as usize;
        let mut env = Self {
            obs_space: BoxSpace::uniform(layout.len(), -OBS_BOUND, OBS_BOUND),
            act_space: BoxSpace::uniform(n_act, -1.0, 1.0),
            layout,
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
            metrics: MetricsAccumulator::new(cfg.episode.control_dt, &static_load, &plant.sample()),
            static_load,
            corner_nodes,
            p0,
            min_opening,
            episode_return: 0.0,
            episode_cost: CostTerms::default(),
            early_end_charge: 0.0,
            manoeuvre: None,
            plant,
            cfg,
            plant_config,
            noise_rng: ChaCha8Rng::seed_from_u64(0),
            accel_bias: [0.0; 3],
            sensor_filters: None,
            frames,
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

    /// Which car it runs.
    pub fn kind(&self) -> CarKind {
        self.plant.kind()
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

    /// Hash of [`SuspensionEnv::pinned`]: what a policy file's `env_config_hash` is compared
    /// with.
    pub fn config_hash(&self) -> String {
        self.pinned(&[]).hash()
    }

    /// Its observation layout: each entry's quantity, corner, scale and mirror.
    pub fn observation_layout(&self) -> &ObservationLayout {
        &self.layout
    }

    /// Names (with scale) of the observation entries, in order.
    pub fn observation_names(&self) -> &[String] {
        self.layout.names()
    }

    /// The observation of the car at rest: static equilibrium on a flat road, no force, no
    /// turn (what a controller that applies no force at rest sees there).
    pub fn rest_observation(&self) -> Result<Vec<f32>, ConfigError> {
        use super::Env;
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
            &self.layout,
            self.cfg.action.mode,
            self.plant.half_tracks(),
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

    /// Road heights and rates under the (front) wheels now `([x_gl, x_gr], [ẋ_gl, ẋ_gr])`, as
    /// the tyres feel them through their footprints.
    pub fn road_now(&mut self) -> ([f64; 2], [f64; 2]) {
        let [front, _] = self.plant.footprints();
        let s = front.sample(&mut self.road, self.plant.position());
        let v = self.episode.speed;
        (s.height, [s.slope[0] * v, s.slope[1] * v])
    }

    /// The road's heights and slopes `ahead` [m] of the (front) axle now: the profile itself,
    /// as a preview sensor measures it.
    pub fn road_ahead(&mut self, ahead: f64) -> TrackSample {
        self.road.sample(self.plant.position() + ahead)
    }

    /// Road heights under the wheels now [m], per corner, as the tyres feel them (the full
    /// car's rear wheels on the front's tracks a wheelbase behind).
    pub fn road_heights(&mut self) -> PerCorner<f64> {
        match &self.plant {
            Plant::Half { .. } => PerCorner::from_slice(&self.road_now().0),
            Plant::Full { sim, .. } => PerCorner::from_slice(&sim.signals().road),
        }
    }

    /// The random bump of the random-road episode `spec` (`road.random_bumps`, drawn from its
    /// road seed; training roads only): which wheels and the run, `None` for a road episode.
    pub fn random_bump(&self, spec: &EpisodeSpec) -> Option<(BumpScenario, BumpRun)> {
        episode_draw::random_bump(&self.cfg, spec)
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

    /// Writes the observation of the car now into `obs`.
    pub(super) fn write_observation(&mut self, obs: &mut [f32]) {
        let pressure = match &self.sensor_filters {
            Some(f) => f.sensed().pressure,
            None => self.corner_pressures(),
        };
        let sources = observation::Sources {
            cfg: &self.cfg,
            plant: &self.plant,
            road: &mut self.road,
            speed: self.episode.speed,
            manoeuvre: self.manoeuvre,
            pressure,
            command: &self.command,
            sensed: self.sensor_filters.as_ref().map(SensorFilters::sensed),
            noise: observation::NoiseState {
                rng: &mut self.noise_rng,
                bias: &self.accel_bias,
                scale: self.draw.noise_scale,
            },
        };
        let n = self.layout.frame_len();
        observation::write_observation(&self.layout, sources, &mut obs[..n]);
        if let Some(frames) = &mut self.frames {
            frames.append(obs);
        }
    }

    /// The strut chambers' pressures relative to equilibrium now [MPa].
    pub(super) fn corner_pressures(&self) -> PerCorner<f64, 8> {
        corner_pressures(
            self.corner_nodes.as_deref(),
            &self.p0,
            self.plant.pressure(),
        )
    }

    /// The step's info (its weighted accelerations and summary left to the caller).
    pub(super) fn info(&self, action_clipped: bool, reason: Option<&'static str>) -> Info {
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
            corner_pressure: self.corner_pressures(),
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

    /// The finished episode's return, length and metrics.
    pub(super) fn summary(&self) -> super::EpisodeSummary {
        let mut metrics = self.metrics.finish();
        let c = &self.episode_cost;
        metrics.episode_cost = Some(-self.episode_return);
        metrics.cost_comfort = Some(c.comfort);
        metrics.cost_roll = Some(c.roll);
        metrics.cost_roll_angle = Some(c.roll_angle);
        metrics.cost_travel = Some(c.travel);
        metrics.cost_tyre = Some(c.tyre);
        metrics.cost_force = Some(c.force);
        metrics.cost_rate = Some(c.rate);
        metrics.cost_chatter = Some(c.chatter);
        metrics.cost_early_end = Some(self.early_end_charge);
        super::EpisodeSummary {
            episode_return: self.episode_return,
            length: self.steps,
            metrics,
        }
    }
}
