//! Test scenarios of the full car: what a user (and the invariants) drive it through — a
//! class-C random road, the diagonal articulation course, a bump under one or both tracks, a
//! steady turn, the NHTSA fishhook and a straight-line stop (its run and figures: [`super::ride`]).
use super::model::FullInputs;
use super::ride::FullCarRun;
use super::simulator::FullCarSimulator;
use crate::error::{ConfigError, SimError};
use crate::manoeuvre::{Manoeuvre, ManoeuvreKind, G};
use crate::roads::{
    CombinedRoad, EventRoad, EventShape, Iso8608Class, Iso8608Config, Iso8608Road, RoadEvent, Track,
};
use crate::scenario::drive;

/// The scenarios, by CLI name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FullCarScenario {
    /// 20 s of an ISO 8608 class-C road at 15 m/s (road seed 1, a held-out seed: below 2^63).
    Road,
    /// The diagonal (warp) course at walking pace: 15 cm plateaus under the front-left and
    /// rear-right wheels together, the other two on the flat ([`articulation`]).
    Articulation,
    /// An 8 cm, 1 m half-sine bump under the left track at 10 m/s.
    BumpLeft,
    /// The same bump under both tracks.
    BumpBoth,
    /// A 1 s ramp into a steady 0.4 g right-hand turn, held.
    Cornering,
    /// The NHTSA fishhook at 0.6 g ([`ManoeuvreKind::Fishhook`]).
    Fishhook,
    /// A 0.3 s ramp into a 0.5 g stop, held.
    Braking,
}

/// Articulation plateau height [m] (calc): the diagonal wheels stand 15 cm up, a warp of
/// ±7.5 cm. A wheel lifts at a warp of `F_t0 / k_w` (`k_w` the per-wheel warp stiffness, strut
/// and tyre in series): ~6.4 cm for the bar car's 71 kN/m, ~12 cm for the springs' 31 kN/m
/// (the passive car and the HIS), so the plateau lies between.
const ARTICULATION_HEIGHT: f64 = 0.15;

/// Braking: ramp-in time [s] (judgement: a hard stop reaches full deceleration in 0.2–0.5 s)
/// and the deceleration [g] of the braking test point (0.5 g, a firm stop).
const BRAKING_RAMP: f64 = 0.3;
const BRAKING_G: f64 = 0.5;

/// Start of the manoeuvres and the stop [s].
const START: f64 = 0.5;

/// The random road's speed [m/s] and length [s].
const ROAD_SPEED: f64 = 15.0;
const ROAD_SECONDS: f64 = 20.0;

/// An articulation course: each track rises `height` [m] over 0.5 m ramps for `L − 0.55` m,
/// the right track's rise a wheelbase `L` before the left's, so the front-left and rear-right
/// wheels stand on them together while the other two stay on the flat — a diagonal (warp)
/// input, the ramp-travel-index idea (one wheel up until another lifts) on both diagonals'
/// wheels at once.
fn articulation(wheelbase: f64, height: f64) -> EventRoad {
    let (ramp, width) = (0.5, wheelbase - 0.55);
    let x0 = wheelbase + ramp + 2.0;
    let plateau = |track: Track, start: f64| {
        [
            RoadEvent {
                start: start - ramp,
                shape: EventShape::Ramp {
                    height,
                    length: ramp,
                },
                track,
            },
            RoadEvent {
                start: start + width,
                shape: EventShape::Ramp {
                    height: -height,
                    length: ramp,
                },
                track,
            },
        ]
    };
    let mut events = plateau(Track::Left, x0).to_vec();
    events.extend(plateau(Track::Right, x0 - wheelbase));
    EventRoad { events }
}

impl FullCarScenario {
    /// Every scenario, in CLI order.
    pub const ALL: [Self; 7] = [
        Self::Road,
        Self::Articulation,
        Self::BumpLeft,
        Self::BumpBoth,
        Self::Cornering,
        Self::Fishhook,
        Self::Braking,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Road => "road",
            Self::Articulation => "articulation",
            Self::BumpLeft => "bump-left",
            Self::BumpBoth => "bump-both",
            Self::Cornering => "cornering",
            Self::Fishhook => "fishhook",
            Self::Braking => "braking",
        }
    }

    /// The scenario named `name`; the error lists the accepted names.
    pub fn from_name(name: &str) -> Result<Self, ConfigError> {
        Self::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| ConfigError::UnknownName {
                field: "--scenario".into(),
                value: name.into(),
                accepted: Self::ALL.map(Self::name).join(", "),
            })
    }

    /// The road, the speed [m/s] and the duration [s] on a car of wheelbase `wheelbase` [m].
    pub fn road(self, wheelbase: f64) -> Result<(CombinedRoad, f64, f64), ConfigError> {
        let on_flat = |(events, speed, duration)| {
            (
                CombinedRoad {
                    random: None,
                    events,
                },
                speed,
                duration,
            )
        };
        if self == Self::Road {
            let random = Iso8608Road::new(Iso8608Config {
                class: Iso8608Class::C,
                seed: 1,
                ..Iso8608Config::default()
            })?;
            let road = CombinedRoad {
                random: Some(random),
                events: EventRoad::default(),
            };
            return Ok((road, ROAD_SPEED, ROAD_SECONDS));
        }
        Ok(on_flat(self.events(wheelbase)))
    }

    /// The events, speed [m/s] and duration [s] of a scenario on a flat road (`road` has none:
    /// it is the random road alone).
    fn events(self, wheelbase: f64) -> (EventRoad, f64, f64) {
        let bump = |track| EventRoad {
            events: vec![RoadEvent {
                start: 5.0,
                shape: EventShape::HalfSine {
                    height: 0.08,
                    length: 1.0,
                },
                track,
            }],
        };
        match self {
            Self::Road => (EventRoad::default(), ROAD_SPEED, ROAD_SECONDS),
            Self::Articulation => (articulation(wheelbase, ARTICULATION_HEIGHT), 1.0, 9.0),
            Self::BumpLeft => (bump(Track::Left), 10.0, 1.5),
            Self::BumpBoth => (bump(Track::Both), 10.0, 1.5),
            Self::Cornering => (EventRoad::default(), 15.0, 4.0),
            Self::Fishhook => (EventRoad::default(), 15.0, 6.0),
            Self::Braking => (EventRoad::default(), 15.0, 4.0),
        }
    }

    /// The manoeuvre inputs at time `t` [s]: lateral and longitudinal acceleration.
    pub fn inputs_at(self, t: f64) -> FullInputs {
        let turn =
            |kind: ManoeuvreKind| Manoeuvre::new(kind, kind.default_peak_g(), START).lateral_acc(t);
        let mut u = FullInputs::default();
        match self {
            Self::Cornering => u.lateral_acc = turn(ManoeuvreKind::Cornering),
            Self::Fishhook => u.lateral_acc = turn(ManoeuvreKind::Fishhook),
            Self::Braking => {
                u.longitudinal_acc = -BRAKING_G * G * ((t - START) / BRAKING_RAMP).clamp(0.0, 1.0)
            }
            _ => {}
        }
        u
    }

    /// Runs the scenario on `sim` (from its current state) in steps of its control step, by
    /// the scenario runner ([`crate::scenario::drive`]): every step's time [s] and signals,
    /// and the run's metrics.
    pub fn run(self, sim: &mut FullCarSimulator) -> Result<FullCarRun, RunError> {
        let (mut road, speed, duration) = self.road(sim.model().vehicle().wheelbase())?;
        let dt = sim.control_dt();
        let steps = (duration / dt).round() as usize;
        let mut rows = Vec::with_capacity(steps);
        let metrics = drive(
            sim,
            &mut road,
            speed,
            (steps, dt),
            |k, _| self.inputs_at(k as f64 * dt),
            |sim| {
                let t = rows.len() as f64 * dt;
                rows.push((t + dt, sim.signals().clone()));
            },
        )?;
        Ok(FullCarRun {
            rows,
            metrics,
            static_tyre: sim.model().static_tyre_loads(),
        })
    }
}

/// Why a scenario could not run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Its road could not be built.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
}
