//! What an episode draws: its road class, speed and road seed from the environment's stream,
//! and, from the road seed (each on a stream of its own, salted), its manoeuvre, flat road,
//! random bump, initial displacement and the accelerometers' noise.
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::config::{EnvConfig, RoadKind};
use crate::error::ConfigError;
use crate::manoeuvre::{Manoeuvre, ManoeuvreKind};
use crate::roads::{CombinedRoad, EventRoad, Iso8608Class, Iso8608Config, Iso8608Road};
use crate::scenario::{BumpRun, BumpScenario};

/// Set in every road seed an environment draws for itself (training): held-out evaluation
/// seeds are below 2^63, so the two sets are disjoint by construction.
pub const TRAINING_SEED_BIT: u64 = 1 << 63;

/// Salt of the manoeuvre stream on the road seed (`road.manoeuvre_probability`: whether,
/// which, how strong, when and which way round).
pub const MANOEUVRE_SALT: u64 = 0x1a7e_2a1a_cce1_0001;

/// Salt of the flat-road draw on the road seed (`road.flat_probability`).
pub const FLAT_ROAD_SALT: u64 = 0xf1a7_0000_0000_0001;

/// Salt of the random-bump stream on the road seed (`road.random_bumps`: whether, which
/// wheels, height, length and start).
pub const RANDOM_BUMP_SALT: u64 = 0xb0b5_0000_0000_0001;

/// Salt of the initial-displacement stream on the road seed (`episode.initial_noise`).
pub const INITIAL_STATE_SALT: u64 = 0x5eed_1a17_0000_0001;

/// Salt of the accelerometer-noise stream (`observation.noise`) on the road seed: a stream of
/// its own, so the road, manoeuvre and initial state draws are unchanged by it.
pub const SENSOR_NOISE_SALT: u64 = 0xacce_1e50_2015_0001;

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

impl EpisodeSpec {
    /// Whether it is a training episode (its road seed has [`TRAINING_SEED_BIT`]).
    pub fn is_training(&self) -> bool {
        self.road_seed & TRAINING_SEED_BIT != 0
    }
}

/// Draws the next episode's road from the environment's stream `rng`.
pub(super) fn draw_episode(cfg: &EnvConfig, rng: &mut ChaCha8Rng) -> EpisodeSpec {
    let r = &cfg.road;
    let dr = cfg.randomize.as_ref();
    let classes = match dr {
        Some(d) if !d.classes.is_empty() => &d.classes,
        _ => &r.classes,
    };
    let class = classes[rng.random_range(0..classes.len().max(1))];
    let [lo, hi] = dr.and_then(|d| d.speed).unwrap_or(r.speed);
    let speed = if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    };
    EpisodeSpec {
        class,
        speed,
        road_seed: rng.next_u64() | TRAINING_SEED_BIT,
    }
}

/// The manoeuvre of an episode: the fixed one of a `cornering` / `fishhook` env, or on random
/// roads one drawn from the road seed with `road.manoeuvre_probability`.
pub(super) fn episode_manoeuvre(cfg: &EnvConfig, spec: &EpisodeSpec) -> Option<Manoeuvre> {
    let r = &cfg.road;
    if let Some(kind) = r.kind.manoeuvre() {
        return Some(Manoeuvre::new(kind, r.lateral_g, r.bump_time));
    }
    if r.kind != RoadKind::Road || r.manoeuvre_probability <= 0.0 {
        return None;
    }
    let mut draw = ChaCha8Rng::seed_from_u64(spec.road_seed ^ MANOEUVRE_SALT);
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
    let start = 0.5 * cfg.episode.seconds * draw.random::<f64>();
    let m = Manoeuvre::new(kind, peak, start);
    // either way round, equally likely: turns all one way would teach a controller to lean
    // into the next one in advance (measured: a static 0.5° lean on a flat road)
    Some(if draw.random::<bool>() { m.mirror() } else { m })
}

/// Whether the random-road episode `spec` runs on a flat road (`road.flat_probability`,
/// drawn from its road seed; training roads only).
fn flat_episode(cfg: &EnvConfig, spec: &EpisodeSpec) -> bool {
    let p = cfg.road.flat_probability;
    p > 0.0
        && spec.is_training()
        && ChaCha8Rng::seed_from_u64(spec.road_seed ^ FLAT_ROAD_SALT).random::<f64>() < p
}

/// The random bump of the random-road episode `spec` (`road.random_bumps`, drawn from its
/// road seed; training roads only): which wheels and the run, `None` for a road episode.
pub(super) fn random_bump(cfg: &EnvConfig, spec: &EpisodeSpec) -> Option<(BumpScenario, BumpRun)> {
    let b = cfg.road.random_bumps.as_ref()?;
    if cfg.road.kind != RoadKind::Road || !spec.is_training() {
        return None;
    }
    let mut draw = ChaCha8Rng::seed_from_u64(spec.road_seed ^ RANDOM_BUMP_SALT);
    if draw.random::<f64>() >= b.probability {
        return None;
    }
    let pick = |[lo, hi]: [f64; 2], u: f64| lo + (hi - lo) * u;
    let side = [
        BumpScenario::BumpLeft,
        BumpScenario::BumpRight,
        BumpScenario::BumpBoth,
    ][draw.random_range(0..3)];
    let seconds = cfg.episode.seconds;
    let run = BumpRun {
        height: pick(b.height, draw.random()),
        length: pick(b.length, draw.random()),
        speed: spec.speed,
        start_time: pick([0.2f64.min(0.4 * seconds), 0.4 * seconds], draw.random()),
        duration: seconds,
    };
    Some((side, run))
}

/// The road of episode `spec`: its random bump, the env's bump, a flat road (manoeuvres, flat
/// envs, flat training episodes) or an ISO 8608 profile.
pub(super) fn episode_road(
    cfg: &EnvConfig,
    spec: &EpisodeSpec,
) -> Result<CombinedRoad, ConfigError> {
    let r = &cfg.road;
    let flat = || CombinedRoad {
        random: None,
        events: EventRoad::default(),
    };
    if let Some((side, run)) = random_bump(cfg, spec) {
        return Ok(CombinedRoad {
            random: None,
            events: run.road(side),
        });
    }
    Ok(match r.kind.bump() {
        Some(kind) => CombinedRoad {
            random: None,
            events: BumpRun {
                height: r.bump_height,
                length: r.bump_length,
                speed: spec.speed,
                start_time: r.bump_time,
                duration: cfg.episode.seconds,
            }
            .road(kind),
        },
        None if r.kind.manoeuvre().is_some()
            || r.kind == RoadKind::Flat
            || flat_episode(cfg, spec) =>
        {
            flat()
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
    })
}
