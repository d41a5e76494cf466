//! The fixed scenarios every controller of `compare` runs after the held-out roads: the
//! paper's bumps, a flat road, and the driver manoeuvres on a flat road, all at the paper's
//! 15 m/s.
use hisrl_envs::env::{EnvConfig, EpisodeSpec, RoadKind};
use hisrl_envs::manoeuvre::ManoeuvreKind;
use hisrl_envs::metrics::Metric;
use hisrl_envs::scenario::PAPER_BUMP;

/// A fixed scenario.
#[derive(Clone, Copy, Debug)]
pub struct FixedScenario {
    /// Its road.
    pub kind: RoadKind,
    /// Its name in reports.
    pub name: &'static str,
    /// Episode length [s].
    pub seconds: f64,
    /// Peak lateral acceleration of a manoeuvre [g] (0 for the others).
    pub lateral_g: f64,
    /// What a report's heading says of it.
    pub heading: &'static str,
    /// The metrics a report's table shows.
    pub metrics: &'static [Metric],
}

const BUMP_METRICS: &[Metric] = &[
    Metric::PeakBody,
    Metric::PeakRoll,
    Metric::PeakWheelL,
    Metric::PeakWheelR,
    Metric::RmsAccW,
    Metric::MaxTravel,
];
const MANOEUVRE_METRICS: &[Metric] = &[
    Metric::SteadyRoll,
    Metric::PeakRoll,
    Metric::PeakRollRate,
    Metric::PeakLtr,
    Metric::ContactLossFrac,
    Metric::MaxTravel,
];

/// What a controller does on its own: a car at rest on a flat road does not move, so any roll,
/// acceleration or force here is the controller's (a lean, a limit cycle, chatter; a
/// `smoothness` above 0 is its action moving at all).
const FLAT_METRICS: &[Metric] = &[
    Metric::SteadyRoll,
    Metric::PeakRoll,
    Metric::PeakRollRate,
    Metric::RmsAccW,
    Metric::RmsForceHf,
    Metric::Smoothness,
];

/// The paper's bumps (10 cm, 15 m/s), a flat road, and the driver manoeuvres on a flat road.
pub const SCENARIOS: [FixedScenario; 5] = [
    FixedScenario {
        kind: RoadKind::BumpBoth,
        name: "bump-both",
        seconds: PAPER_BUMP.duration,
        lateral_g: 0.0,
        heading: "10 cm, 15 m/s",
        metrics: BUMP_METRICS,
    },
    FixedScenario {
        kind: RoadKind::BumpRight,
        name: "bump-right",
        seconds: PAPER_BUMP.duration,
        lateral_g: 0.0,
        heading: "10 cm, 15 m/s",
        metrics: BUMP_METRICS,
    },
    FixedScenario {
        kind: RoadKind::Flat,
        name: "flat",
        seconds: 5.0,
        lateral_g: 0.0,
        heading: "flat road at 15 m/s for 5 s, no turn: all motion is the controller's own; \
                  steady_roll over the last second",
        metrics: FLAT_METRICS,
    },
    FixedScenario {
        kind: RoadKind::Cornering,
        name: "cornering",
        seconds: ManoeuvreKind::Cornering.default_duration(),
        lateral_g: ManoeuvreKind::Cornering.default_peak_g(),
        heading: "0.4 g steady turn, flat road; steady_roll over the last second",
        metrics: MANOEUVRE_METRICS,
    },
    FixedScenario {
        kind: RoadKind::Fishhook,
        name: "fishhook",
        seconds: ManoeuvreKind::Fishhook.default_duration(),
        lateral_g: ManoeuvreKind::Fishhook.default_peak_g(),
        heading: "NHTSA fishhook at 0.6 g, flat road",
        metrics: MANOEUVRE_METRICS,
    },
];

impl FixedScenario {
    /// `base` (suspension, actuators, observation, reward) on this scenario's road at the
    /// paper's speed (a bump: the paper's), with no initial displacement noise.
    pub fn config(&self, base: &EnvConfig) -> EnvConfig {
        let mut cfg = base.clone();
        cfg.road.kind = self.kind;
        cfg.road.speed = [PAPER_BUMP.speed, PAPER_BUMP.speed];
        cfg.road.lateral_g = self.lateral_g;
        cfg.episode.seconds = self.seconds;
        cfg.episode.initial_noise = 0.0;
        if self.kind.bump().is_some() {
            cfg.road.bump_height = PAPER_BUMP.height;
            cfg.road.bump_length = PAPER_BUMP.length;
            cfg.road.bump_time = PAPER_BUMP.start_time;
        }
        cfg
    }

    /// Its one episode, with `road_seed` (none of these roads is random; `compare` passes the
    /// first held-out road seed).
    pub fn spec(&self, base: &EnvConfig, road_seed: u64) -> EpisodeSpec {
        EpisodeSpec {
            class: base.road.classes[0],
            speed: PAPER_BUMP.speed,
            road_seed,
        }
    }
}
