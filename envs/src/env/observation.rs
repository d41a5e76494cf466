//! The observation writer: each entry of the [`ObservationLayout`] filled from its quantity,
//! `clamp(quantity / scale, ±10)`, with the half car's sensors through their band limits
//! (`sensor_filters.rs`) and their noise (`observation.noise`) drawn first, in a fixed order.
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::config::{EnvConfig, ObservationMode, ObservationNoise};
use super::observation_layout::{ObservationEntry, ObservationLayout, Quantity, MPA_PER_PA};
use super::plant::{CarKind, Plant};
use super::sensor_filters::Sensed;
use crate::corners::PerCorner;
use crate::manoeuvre::Manoeuvre;
use crate::roads::{CombinedRoad, Road, TrackSample};

/// Bound of every scaled observation entry.
pub const OBS_BOUND: f32 = 10.0;

/// The sensor-noise state of an episode (`observation.noise`).
pub(super) struct NoiseState<'a> {
    /// The noise stream, reseeded from each road seed.
    pub rng: &'a mut ChaCha8Rng,
    /// The episode's accelerometer offsets `[heave, left, right]` [m/s²].
    pub bias: &'a [f64; 3],
    /// The episode's sensor-noise scale (`[randomize]`) [–].
    pub scale: f64,
}

/// What one observation is read from.
pub(super) struct Sources<'a> {
    /// The configuration.
    pub cfg: &'a EnvConfig,
    /// The car, after its step.
    pub plant: &'a Plant,
    /// The episode's road.
    pub road: &'a mut CombinedRoad,
    /// Speed [m/s].
    pub speed: f64,
    /// The episode's manoeuvre.
    pub manoeuvre: Option<Manoeuvre>,
    /// Chamber pressures relative to equilibrium [MPa], `[lower, upper]` per corner.
    pub pressure: PerCorner<f64, 8>,
    /// The last command per strut [N].
    pub command: &'a [f64],
    /// The filtered sensors' readings (`observation.noise.*_bandwidth`), before their noise.
    pub sensed: Option<&'a Sensed>,
    /// The sensor noise.
    pub noise: NoiseState<'a>,
}

/// Writes the observation of `layout` read from `src` into `obs`.
pub(super) fn write_observation(layout: &ObservationLayout, src: Sources<'_>, obs: &mut [f32]) {
    let mut r = Readings::new(src);
    for (o, e) in obs.iter_mut().zip(layout.entries()) {
        *o = ((r.value(e) / e.scale) as f32).clamp(-OBS_BOUND, OBS_BOUND);
    }
}

/// One observation's sensor readings (noise applied) and its road samples.
struct Readings<'a> {
    src: Sources<'a>,
    /// Body accelerations `[heave, roll, pitch]` [m/s², rad/s²].
    acc: [f64; 3],
    /// Roll rate [rad/s].
    roll_rate: f64,
    /// Travels [m] as the ride-height sensors read them.
    travel: PerCorner<f64>,
    /// Travel rates [m/s].
    travel_rate: PerCorner<f64>,
    /// The last road sample and the distance ahead [m] it was taken at.
    sample: Option<(f64, TrackSample)>,
}

impl<'a> Readings<'a> {
    fn new(src: Sources<'a>) -> Self {
        let plant = src.plant;
        let x = plant.state();
        let mut r = match src.sensed {
            Some(s) => Self {
                acc: [s.acc[0], s.acc[1], 0.0],
                roll_rate: s.roll_rate,
                travel: s.travel,
                travel_rate: s.travel_rate,
                sample: None,
                src,
            },
            None => Self {
                acc: plant.body_acc(),
                roll_rate: x[plant.n_q() + 1],
                travel: PerCorner::from_slice(plant.travel()),
                travel_rate: PerCorner::from_slice(plant.travel_rate()),
                sample: None,
                src,
            },
        };
        if let (Some(n), ObservationMode::Sensors, Some(sim)) = (
            &r.src.cfg.observation.noise,
            r.src.cfg.observation.mode,
            plant.half_car(),
        ) {
            let v = &sim.model().config().vehicle;
            r.add_noise(n, v.half_track_left + v.half_track_right);
        }
        r
    }

    /// The half car's sensor noise over a track `track` [m], drawn in this order: three
    /// accelerometers, each ride-height sensor, the gyro.
    fn add_noise(&mut self, n: &ObservationNoise, track: f64) {
        let dt = self.src.cfg.episode.control_dt;
        let noise = &mut self.src.noise;
        // a heave accelerometer at the centre of gravity, and two at the half tracks whose
        // difference over the track is the roll acceleration
        let sigma = noise.scale * n.accel_density * (0.5 / dt).sqrt();
        let mut e = [0.0; 3];
        for (e, b) in e.iter_mut().zip(noise.bias.iter()) {
            let z: f64 = StandardNormal.sample(noise.rng);
            *e = b + sigma * z;
        }
        self.acc[0] += e[0];
        self.acc[1] += (e[2] - e[1]) / track;
        // ride-height sensors: the travel rounded to their resolution, its rate with the
        // noise of a difference of two such readings over one step
        let q = noise.scale * n.travel_resolution;
        if q > 0.0 {
            for i in 0..2 {
                let z: f64 = StandardNormal.sample(noise.rng);
                self.travel[i] = (self.travel[i] / q).round() * q;
                self.travel_rate[i] += q / (6f64.sqrt() * dt) * z;
            }
        }
        // the roll-rate gyro, white like the accelerometers
        if n.gyro_density > 0.0 {
            let z: f64 = StandardNormal.sample(noise.rng);
            self.roll_rate += noise.scale * n.gyro_density * (0.5 / dt).sqrt() * z;
        }
    }

    /// The road `ahead` [m] of the axle (one sample per distance in turn): under the wheels
    /// (`ahead` = 0) as the tyres feel it through their footprints, the car's input; ahead of
    /// them the profile, as a preview sensor measures it.
    fn road(&mut self, ahead: f64) -> TrackSample {
        match self.sample {
            Some((d, s)) if d.to_bits() == ahead.to_bits() => s,
            _ => {
                let x = self.src.plant.position() + ahead;
                let s = if ahead == 0.0 {
                    let [front, _] = self.src.plant.footprints();
                    front.sample(self.src.road, x)
                } else {
                    self.src.road.sample(x)
                };
                self.sample = Some((ahead, s));
                s
            }
        }
    }

    /// The quantity of entry `e`, unscaled.
    fn value(&mut self, e: &ObservationEntry) -> f64 {
        use Quantity as Q;
        let plant = self.src.plant;
        let (x, nq) = (plant.state(), plant.n_q());
        // the wheels follow the body coordinates (heave, roll and the full car's pitch)
        let wheels = match plant.kind() {
            CarKind::HalfCar => 2,
            CarKind::FullCar => 3,
        };
        let c = e.corner.unwrap_or(0);
        let manoeuvre = self.src.manoeuvre;
        let a_y = |t: f64| manoeuvre.map_or(0.0, |m| m.lateral_acc(t));
        match e.quantity {
            Q::HeaveAcc => self.acc[0],
            Q::RollAcc => self.acc[1],
            Q::PitchAcc => self.acc[2],
            Q::HeaveRate => x[nq],
            Q::RollRate => self.roll_rate,
            Q::PitchRate => x[nq + 2],
            Q::Heave => x[0],
            Q::Roll => x[1],
            Q::Pitch => x[2],
            Q::WheelHeave => x[wheels + c],
            Q::WheelRate => x[nq + wheels + c],
            Q::Travel => self.travel[c],
            Q::TravelRate => self.travel_rate[c],
            Q::LowerChamberDp => self.src.pressure[2 * c],
            Q::UpperChamberDp => self.src.pressure[2 * c + 1],
            Q::RoadHeight { ahead } => self.road(ahead).height[c],
            Q::RoadRate => self.road(0.0).slope[c] * self.src.speed,
            Q::LateralAcc => a_y(plant.time()),
            Q::LateralAccRate => {
                let (t, dt) = (plant.time(), self.src.cfg.episode.control_dt);
                (a_y(t) - a_y(t - dt)) / dt
            }
            Q::TravelDifference => {
                let (left, right) = side_means(&self.travel);
                left - right
            }
            Q::ActingForce => plant.acting_force()[c],
            Q::Command => self.src.command[c],
        }
    }
}

/// Strut-cylinder chamber pressures relative to equilibrium [MPa], `[lower, upper]` per
/// corner (0 without HIS).
pub(super) fn corner_pressures(
    nodes: Option<&[usize]>,
    p0: &[f64],
    pressure: &[f64],
) -> PerCorner<f64, 8> {
    let mut out = PerCorner::zeros(p0.len());
    if let Some(nodes) = nodes {
        for ((o, &j), p0) in out.iter_mut().zip(nodes).zip(p0) {
            *o = (pressure[j] - p0) * MPA_PER_PA;
        }
    }
    out
}

/// The equilibrium pressures of the strut chambers `nodes` (zeros, two per corner, without).
pub(super) fn initial_pressures(plant: &Plant, nodes: Option<&[usize]>) -> Vec<f64> {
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
