//! `simulate`: one recorded run of a suspension over a [`Scenario`] under a controller, through
//! the environment and the episode runner every study uses (the uncontrolled suspension is the
//! `uncontrolled` controller). A policy runs on its pinned env's observation, actions and
//! control period, on the scenario's road and the asked-for suspension.
use hisrl_envs::env::{
    env_config, ActionConfig, EnvConfig, EpisodeConfig, EpisodeSpec, ObservationConfig,
    PlantConfig, RewardConfig, RoadKind, RoadSpec, SuspensionEnv,
};
use hisrl_envs::manoeuvre::{ManoeuvreKind, G};
use hisrl_envs::physics::PhysicsMode;
use hisrl_envs::roads::{Coherence, Iso8608Class};
use hisrl_envs::runner::{run_episode, FullCarRow};
use hisrl_envs::scenario::{BumpScenario, Scenario, Trajectory, PAPER_BUMP};

use crate::factory::{self, ControllerName};
use crate::StudyError;

/// What to simulate.
#[derive(Clone, Debug)]
pub struct SimulateSpec {
    /// Suspension preset name or `.toml` path; `None`: a policy's pinned suspension, else
    /// [`DEFAULT_SUSPENSION`].
    pub suspension: Option<String>,
    /// Physics model.
    pub physics: PhysicsMode,
    /// Road, speed, duration.
    pub scenario: Scenario,
    /// Who drives the active strut forces.
    pub controller: ControllerName,
}

/// The suspension simulated when none is asked for and no policy pins one.
pub const DEFAULT_SUSPENSION: &str = "his-paper";

/// The env of one run of `scenario` (no initial noise, no early termination): road kind and
/// geometry from the scenario, observation and actions from `base`.
fn scenario_config(
    spec: &SimulateSpec,
    suspension: &str,
    base: Option<&EnvConfig>,
) -> (EnvConfig, EpisodeSpec) {
    let scenario = &spec.scenario;
    let flat = |speed| EpisodeSpec {
        class: Iso8608Class::C,
        speed,
        road_seed: 0,
    };
    let (kind, episode, bump) = match scenario {
        Scenario::Bump(kind, run) => (
            match kind {
                BumpScenario::BumpBoth => RoadKind::BumpBoth,
                BumpScenario::BumpRight => RoadKind::BumpRight,
                BumpScenario::BumpLeft => RoadKind::BumpLeft,
            },
            flat(run.speed),
            run.clone(),
        ),
        Scenario::Road(run) => (
            RoadKind::Road,
            EpisodeSpec {
                class: run.road.class,
                speed: run.speed,
                road_seed: run.road.seed,
            },
            PAPER_BUMP,
        ),
        Scenario::Manoeuvre(run) => (
            match run.manoeuvre.kind {
                ManoeuvreKind::Cornering => RoadKind::Cornering,
                ManoeuvreKind::Fishhook => RoadKind::Fishhook,
            },
            flat(run.speed),
            hisrl_envs::scenario::BumpRun {
                start_time: run.manoeuvre.start_time,
                ..PAPER_BUMP
            },
        ),
    };
    let coherence = match scenario {
        Scenario::Road(run) => run.road.coherence,
        Scenario::Bump(..) | Scenario::Manoeuvre(_) => Coherence::Model,
    };
    let cfg = EnvConfig {
        id: "simulate".into(),
        description: String::new(),
        suspension: suspension.into(),
        physics: spec.physics,
        road: RoadSpec {
            kind,
            classes: vec![episode.class],
            speed: [episode.speed, episode.speed],
            coherence,
            bump_height: bump.height,
            bump_length: bump.length,
            bump_time: bump.start_time,
            lateral_g: scenario
                .manoeuvre()
                .map_or(RoadSpec::default().lateral_g, |m| m.peak / G),
            ..RoadSpec::default()
        },
        observation: base.map_or_else(ObservationConfig::default, |b| b.observation.clone()),
        action: base.map_or_else(ActionConfig::default, |b| b.action.clone()),
        reward: RewardConfig::default(),
        episode: EpisodeConfig {
            seconds: scenario.duration(),
            travel_limit: 1.0,
            initial_noise: 0.0,
            control_dt: base.map_or(EpisodeConfig::default().control_dt, |b| {
                b.episode.control_dt
            }),
        },
        randomize: None,
    };
    (cfg, episode)
}

/// What [`simulate`] ran and recorded.
#[derive(Clone, Debug)]
pub struct Simulated {
    /// The recorded trajectory (the half car's rows), its metrics and the circuits' fluid
    /// contents.
    pub trajectory: Trajectory,
    /// The full car's rows, when it ran a full car.
    pub full_rows: Vec<FullCarRow>,
    /// The car it ran.
    pub plant: PlantConfig,
    /// What the reader should know (a policy run on today's env of its id).
    pub notes: Vec<String>,
}

/// Runs `spec`.
pub fn simulate(spec: &SimulateSpec) -> Result<Simulated, StudyError> {
    spec.scenario.validate()?;
    if spec.controller == ControllerName::PassiveCar {
        return Err(StudyError::Controller {
            name: "passive-car".into(),
            reason: "the passive car is a compare baseline; simulate it with --suspension passive"
                .into(),
        });
    }
    // a policy's env: the one pinned in it, else (files from before pinning) today's env of
    // its id, as `compare` and `eval` do
    let mut notes = Vec::new();
    let base = match &spec.controller {
        ControllerName::Policy(p) => {
            let file = factory::load_policy_file(p)?;
            match file.env {
                Some(pinned) => Some((pinned.config, pinned.suspension)),
                None => {
                    notes.push(format!(
                        "warning: {} predates env pinning: running it on today's {}",
                        p.display(),
                        file.env_id
                    ));
                    let cfg = env_config(&file.env_id, &[])?;
                    let plant = PlantConfig::load(&cfg.suspension)?;
                    Some((cfg, plant))
                }
            }
        }
        _ => None,
    };
    let plant = match (&spec.suspension, &base) {
        (Some(name), _) => PlantConfig::load(name)?,
        (None, Some((_, p))) => p.clone(),
        (None, None) => PlantConfig::load(DEFAULT_SUSPENSION)?,
    };
    let name = spec
        .suspension
        .clone()
        .unwrap_or_else(|| plant.name().to_string());
    let (cfg, episode) = scenario_config(spec, &name, base.as_ref().map(|(c, _)| c));
    let mut env = SuspensionEnv::with_plant(cfg, plant.clone())?;
    let mut c = factory::build(&spec.controller, &env, None)?;
    let rec = run_episode(&mut env, c.as_mut(), episode, true)?;
    Ok(Simulated {
        trajectory: Trajectory {
            rows: rec.rows,
            metrics: rec.summary.metrics,
            circuit_contents: rec.circuit_contents,
        },
        full_rows: rec.full_rows,
        plant,
        notes,
    })
}
