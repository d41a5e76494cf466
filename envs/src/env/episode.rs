//! The episodes of a [`SuspensionEnv`]: starting one (its road, manoeuvre, randomised plant,
//! initial displacement and sensor offsets) and the [`Env`] contract's reset and step.
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::episode_draw::{self, EpisodeSpec, INITIAL_STATE_SALT, SENSOR_NOISE_SALT};
use super::observation::initial_pressures;
use super::plant::{Plant, PlantConfig};
use super::randomize::EpisodeDraw;
use super::reward::CostTerms;
use super::sensor_filters::SensorFilters;
use super::spaces::BoxSpace;
use super::suspension_env::SuspensionEnv;
use super::{actuator, reward, Env, EnvError, Info, Transition};
use crate::corners::PerCorner;
use crate::error::ConfigError;
use crate::metrics::MetricsAccumulator;

impl SuspensionEnv {
    /// Starts an episode on a given road (held-out evaluation uses this directly).
    pub fn start_episode(&mut self, spec: EpisodeSpec) -> Result<(), ConfigError> {
        self.road = episode_draw::episode_road(&self.cfg, &spec)?;
        self.manoeuvre = episode_draw::episode_manoeuvre(&self.cfg, &spec);
        self.episode = spec;
        self.randomize_plant(&spec)?;
        self.plant.reset();
        let sigma = self.cfg.episode.initial_noise;
        if sigma > 0.0 {
            let mut noise = ChaCha8Rng::seed_from_u64(spec.road_seed ^ INITIAL_STATE_SALT);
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
        self.sensor_filters = match (&self.cfg.observation.noise, self.plant.half_car()) {
            (Some(n), Some(_)) => SensorFilters::start(
                n,
                self.cfg.episode.control_dt,
                &self.plant,
                self.corner_pressures(),
            ),
            _ => None,
        };
        if let Some(frames) = &mut self.frames {
            frames.clear();
        }
        let start = self.plant.sample();
        self.metrics =
            MetricsAccumulator::new(self.cfg.episode.control_dt, &self.static_load, &start)
                .with_action_capacity(self.max_steps, self.act_space.dim());
        self.plant.clear_inputs();
        self.command = [0.0; 4];
        self.steps = 0;
        self.over = false;
        self.episode_return = 0.0;
        self.episode_cost = CostTerms::default();
        self.early_end_charge = 0.0;
        Ok(())
    }

    /// Draws the `[randomize]` values of a training episode (the nominal point for held-out
    /// ones) and builds its plant when they change it.
    fn randomize_plant(&mut self, spec: &EpisodeSpec) -> Result<(), ConfigError> {
        let dr = self.cfg.randomize.as_ref().filter(|_| spec.is_training());
        self.draw = dr.map_or(EpisodeDraw::default(), |d| d.draw(spec.road_seed));
        let changes = dr.is_some_and(|d| d.changes_plant());
        if changes || self.plant_randomized {
            let config = match &self.plant_config {
                // a full car's `[randomize]` leaves its plant alone (`EnvConfig::validate_for`)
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

    /// What ending at this step costs in reward (see [`reward::remaining_charge`]).
    fn remaining_charge(&self, cost: f64) -> f64 {
        reward::remaining_charge(
            &self.cfg.reward,
            &self.cfg.episode,
            self.max_steps,
            self.steps,
            cost,
        )
    }
}

impl Env for SuspensionEnv {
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
        let spec = episode_draw::draw_episode(&self.cfg, &mut self.rng);
        // the configuration was validated at construction: a road always builds
        self.start_episode(spec)
            .unwrap_or_else(|e| unreachable!("validated road failed to build: {e}"));
        self.write_observation(obs);
        self.info(false, None)
    }

    fn check_action(&self, action: &[f32]) -> Result<(), EnvError> {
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
        Ok(())
    }

    fn step_into(&mut self, action: &[f32], obs: &mut [f32]) -> Result<Transition, EnvError> {
        self.check_action(action)?;
        let n = self.act_space.dim();
        let clipped = action.iter().any(|a| a.abs() > 1.0);
        let a = |i: usize| f64::from(action[i].clamp(-1.0, 1.0));
        let previous_force = PerCorner::<f64>::from_slice(self.plant.acting_force());
        actuator::apply(
            &self.cfg.action,
            self.cfg.episode.control_dt,
            self.draw.lag.or(self.cfg.action.lag),
            &mut self.plant,
            &mut self.command,
            &self.min_opening,
            action,
        );
        self.steps += 1;
        let speed = self.episode.speed;
        let a_y = self
            .manoeuvre
            .map_or(0.0, |m| m.lateral_acc(self.plant.time()));
        self.plant.set_lateral_acc(a_y);
        if self.plant.step(&mut self.road, speed).is_err() {
            self.over = true;
            self.write_observation(obs);
            let charge = self.remaining_charge(0.0);
            self.early_end_charge += charge;
            let reward = -charge;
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
        if self.sensor_filters.is_some() {
            // the chamber pressures only where a sensor filter reads them
            let pressure = self.corner_pressures();
            if let Some(f) = &mut self.sensor_filters {
                f.step(&self.plant, pressure);
            }
        }
        // the metrics' ISO filters give the reward's weighted signals: one filter pass per step
        let signals = self.metrics.push(&self.plant.sample());
        self.metrics.push_action((0..n).map(a));
        let terms = reward::step_cost(
            &self.cfg.reward,
            &self.cfg.action,
            &self.plant,
            &signals,
            &self.static_load,
            &previous_force,
        );
        let cost = terms.total();
        self.episode_cost.add_scaled(&terms, self.cfg.reward.scale);
        let terminated = self
            .plant
            .travel()
            .iter()
            .any(|s| s.abs() > self.cfg.episode.travel_limit);
        let charge = if terminated {
            self.remaining_charge(cost)
        } else {
            0.0
        };
        self.early_end_charge += charge;
        let reward = -self.cfg.reward.scale * cost - charge;
        let truncated = !terminated && self.steps >= self.max_steps;
        self.episode_return += reward;
        self.over = terminated || truncated;
        self.write_observation(obs);
        let mut info = self.info(clipped, terminated.then_some("travel limit"));
        [info.acc_w, info.roll_acc_w, info.pitch_acc_w] = signals.weighted.rms();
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
