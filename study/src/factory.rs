//! The controllers a study can name: `uncontrolled`, `passive-car`, `skyhook`, `groundhook`,
//! `lqr`, `h2`, `lqg` (the LQ optimum of the env's reward), `h2-matched`, `lqg-matched`,
//! `h2-smooth` (designs at matched travel), `untrained` and `policy:FILE`, their gains, and the
//! environment a policy file is run on (the one pinned in it).
use std::path::{Path, PathBuf};

use hisrl_control::{
    DesignError, DesignModel, Envelope, EnvelopePoint, Groundhook, Lqg, Lqr, Penalties,
    SensorNoise, Skyhook, Uncontrolled, H2,
};
use hisrl_envs::controller::Controller;
use hisrl_envs::env::{env_config, Env, RoadKind, SuspensionEnv};
use hisrl_envs::metrics::Metric;
use hisrl_envs::policy::{initial_layers, InitScheme, PolicyFile, QnnPolicy};
use hisrl_envs::roads::Iso8608Class;
use hisrl_envs::ConfigError;

use crate::held_out::{run_roads, HeldOutRoads, VALIDATION_SEEDS};
use crate::shipped::shipped_path;
use crate::StudyError;

/// The accepted controller names.
pub const NAMES: &str =
    "uncontrolled, passive-car, skyhook, groundhook, lqr, h2, lqg, h2-matched, \
                         lqg-matched, h2-smooth, untrained, policy:FILE";

/// The force above 20 Hz `h2-smooth` is held to [N] (`rms_force_hf`): the bound the project set
/// for a controller fit for a car, near skyhook's 27 N on the realistic plant (a requirement,
/// not a measurement).
pub const SMOOTH_CAP: f64 = 30.0;

/// The controller that runs the passive car of Table 1 (not the env's suspension) on the same
/// roads.
pub const PASSIVE_CAR: &str = "passive-car";

/// Zero force on the env's own suspension.
pub const UNCONTROLLED: &str = "uncontrolled";

/// Skyhook gain `c_sky` [N·s/m]: twice the passive damper of Table 1, a common starting point
/// (a judgement; skyhook gains of 1–4× the passive damper are usual).
pub const SKYHOOK_GAIN: f64 = 3000.0;

/// Groundhook gain `c_gnd` [N·s/m]: the passive damper of Table 1 (a judgement, same range).
pub const GROUNDHOOK_GAIN: f64 = 1500.0;

/// Hidden widths of the default quaternion policy.
pub const DEFAULT_HIDDEN: [usize; 2] = [64, 64];

/// A controller name: one of [`NAMES`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ControllerName {
    /// Zero force on the env's suspension (on an HIS env: the uncontrolled HIS).
    Uncontrolled,
    /// The passive car of Table 1 on the same roads.
    PassiveCar,
    /// Skyhook at [`SKYHOOK_GAIN`].
    Skyhook,
    /// Groundhook at [`GROUNDHOOK_GAIN`].
    Groundhook,
    /// The LQR oracle (reads the true state).
    Lqr,
    /// The LQ optimum of the env's reward, an oracle ([`optimal`]): its travel, tyre, force,
    /// rate and chatter weights as the design's penalties.
    H2,
    /// The same gain on a Kalman filter of the policy's observation.
    Lqg,
    /// The H2-optimal ISO-weighted oracle at matched travel ([`matched_design`]).
    H2Matched,
    /// `h2-matched`'s gain on a Kalman filter of the policy's observation.
    LqgMatched,
    /// `h2-matched` with the force above 20 Hz penalised until the design model predicts at
    /// most [`SMOOTH_CAP`] ([`Envelope::smooth`]).
    H2Smooth,
    /// A quaternion policy at its initialisation.
    Untrained,
    /// A frozen policy file, or a checkpoint directory holding one.
    Policy(PathBuf),
}

impl std::str::FromStr for ControllerName {
    type Err = ConfigError;

    fn from_str(s: &str) -> Result<Self, ConfigError> {
        Ok(match s.trim() {
            UNCONTROLLED => Self::Uncontrolled,
            PASSIVE_CAR => Self::PassiveCar,
            "skyhook" => Self::Skyhook,
            "groundhook" => Self::Groundhook,
            "lqr" => Self::Lqr,
            "h2" => Self::H2,
            "lqg" => Self::Lqg,
            "h2-matched" => Self::H2Matched,
            "lqg-matched" => Self::LqgMatched,
            "h2-smooth" => Self::H2Smooth,
            "untrained" => Self::Untrained,
            other if other.starts_with("policy:") && other.len() > "policy:".len() => {
                Self::Policy(PathBuf::from(&other["policy:".len()..]))
            }
            other => {
                let hint = if other == "passive" {
                    " (`passive` is now `uncontrolled`: zero force on this env's suspension; \
                     `passive-car` is the passive car of Table 1)"
                } else {
                    ""
                };
                return Err(ConfigError::UnknownName {
                    field: "controller".into(),
                    value: other.into(),
                    accepted: format!("{NAMES}{hint}"),
                });
            }
        })
    }
}

impl ControllerName {
    /// Parses a comma-separated list, dropping empty entries and repeats.
    pub fn parse_list(list: &str) -> Result<Vec<Self>, ConfigError> {
        let mut out: Vec<Self> = Vec::new();
        for n in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            let c: Self = n.parse()?;
            if !out.contains(&c) {
                out.push(c);
            }
        }
        Ok(out)
    }

    /// Its name in reports (`policy:<file stem>` for a policy).
    pub fn label(&self) -> String {
        match self {
            Self::Uncontrolled => UNCONTROLLED.into(),
            Self::PassiveCar => PASSIVE_CAR.into(),
            Self::Skyhook => "skyhook".into(),
            Self::Groundhook => "groundhook".into(),
            Self::Lqr => "lqr".into(),
            Self::H2 => "h2".into(),
            Self::Lqg => "lqg".into(),
            Self::H2Matched => "h2-matched".into(),
            Self::LqgMatched => "lqg-matched".into(),
            Self::H2Smooth => "h2-smooth".into(),
            Self::Untrained => "untrained".into(),
            Self::Policy(p) => format!(
                "policy:{}",
                p.file_stem()
                    .map_or("policy".into(), |s| s.to_string_lossy())
            ),
        }
    }
}

/// Builds `name` for `env`. `untrained` is `like`'s network at its initialisation when given
/// (see [`untrained_like`]), else the default architecture at seed 0. `passive-car` is
/// [`Uncontrolled`] here: the caller runs it on the passive car (see
/// [`crate::compare::passive_car`]).
pub fn build(
    name: &ControllerName,
    env: &SuspensionEnv,
    like: Option<&PolicyFile>,
) -> Result<Box<dyn Controller>, StudyError> {
    Ok(match name {
        ControllerName::Uncontrolled | ControllerName::PassiveCar => {
            Box::new(Uncontrolled::new(env))
        }
        ControllerName::Skyhook => Box::new(Skyhook::new(env, SKYHOOK_GAIN)),
        ControllerName::Groundhook => Box::new(Groundhook::new(env, GROUNDHOOK_GAIN)),
        ControllerName::Lqr => Box::new(Lqr::new(env).map_err(|e| StudyError::Controller {
            name: "lqr".into(),
            reason: e.to_string(),
        })?),
        ControllerName::H2
        | ControllerName::Lqg
        | ControllerName::H2Matched
        | ControllerName::LqgMatched
        | ControllerName::H2Smooth => optimal(name, env)?,
        ControllerName::Untrained => match like {
            Some(file) => untrained_like(file),
            None => {
                let (d, a) = (env.observation_space().dim(), env.action_space().dim());
                let mut widths = vec![d];
                widths.extend_from_slice(&DEFAULT_HIDDEN);
                widths.push(a.div_ceil(4) * 4);
                let cfg = env.config();
                let mut file = PolicyFile::zeros(&cfg.id, &env.config_hash(), d, a, &[]);
                file.layers = initial_layers(&widths, 0, InitScheme::Glorot, 1.0);
                file.observation = env.observation_names().to_vec();
                Box::new(QnnPolicy::from_file(file, "untrained"))
            }
        },
        ControllerName::Policy(given) => {
            let mut p = QnnPolicy::load_for(&policy_path(given)?, env)?;
            p.set_name(name.label());
            Box::new(p)
        }
    })
}

/// Validation roads the matched design's targets are simulated on.
pub const MATCH_ROADS: usize = 8;

/// The design model of `env` and its design at matched travel for `name` (named in errors)
/// ([`Envelope::matched`]; for `h2-smooth` the chatter filter's model and
/// [`Envelope::smooth`] at [`SMOOTH_CAP`]): the travel and tyre load of the uncontrolled
/// suspension simulated on [`MATCH_ROADS`] validation roads (class-C random roads where the env
/// runs a bump or a manoeuvre), the penalties chosen on the design model (no test road is run).
pub fn matched_design(
    env: &SuspensionEnv,
    name: &ControllerName,
) -> Result<(DesignModel, EnvelopePoint), StudyError> {
    let failed = |e: DesignError| StudyError::Controller {
        name: name.label(),
        reason: e.to_string(),
    };
    let roads = HeldOutRoads::new(MATCH_ROADS, VALIDATION_SEEDS.start)?;
    // random roads even where the env runs a bump or a manoeuvre: the design is for roads
    let mut cfg = env.config().clone();
    if cfg.road.kind != RoadKind::Road {
        cfg.road.kind = RoadKind::Road;
        cfg.road.classes = vec![Iso8608Class::C];
    }
    let mut plant = SuspensionEnv::with_plant(cfg, env.plant_config().clone())?;
    let mut uncontrolled = Uncontrolled::new(env);
    let specs = roads.specs(plant.config());
    let runs = run_roads(&mut plant, &mut uncontrolled, &specs, false)?;
    let travel = 0.5 * (runs.mean(Metric::RmsTravelL) + runs.mean(Metric::RmsTravelR));
    let smooth = *name == ControllerName::H2Smooth;
    let design = if smooth {
        DesignModel::with_chatter(env)
    } else {
        DesignModel::new(env)
    }
    .map_err(failed)?;
    let matched = Envelope::new(env, &design)
        .map(|e| e.with_targets(travel, runs.mean(Metric::RmsTyreDyn)))
        .and_then(|e| {
            if smooth {
                e.smooth(SMOOTH_CAP)
            } else {
                e.matched()
            }
        })
        .map_err(failed)?;
    Ok((design, matched))
}

/// The design model of `env` and the LQ optimum of its reward: the reward's travel, tyre,
/// force and chatter weights as the penalties (its comfort, roll, roll-angle and rate weights
/// are the model's own), on the chatter filter's model when the reward prices chatter.
pub fn reward_design(
    env: &SuspensionEnv,
    name: &ControllerName,
) -> Result<(DesignModel, Penalties), StudyError> {
    let w = &env.config().reward;
    let penalties = Penalties::of_reward(w);
    let design = if penalties.chatter > 0.0 {
        DesignModel::with_chatter(env)
    } else {
        DesignModel::new(env)
    }
    .map_err(|e| StudyError::Controller {
        name: name.label(),
        reason: e.to_string(),
    })?;
    Ok((design, penalties))
}

/// `h2` or `lqg` for `env` at the LQ optimum of its reward ([`reward_design`]); `h2-matched`,
/// `lqg-matched` or `h2-smooth` at the [`matched_design`]; each `lqg` with the env's sensor
/// noise or the data sheet's ([`SensorNoise::for_env`]).
pub fn optimal(
    name: &ControllerName,
    env: &SuspensionEnv,
) -> Result<Box<dyn Controller>, StudyError> {
    let failed = |e: DesignError| StudyError::Controller {
        name: name.label(),
        reason: e.to_string(),
    };
    let (design, penalties) = match name {
        ControllerName::H2 | ControllerName::Lqg => reward_design(env, name)?,
        _ => {
            let (design, matched) = matched_design(env, name)?;
            (design, matched.penalties)
        }
    };
    let gain = design.gain(&penalties).map_err(failed)?;
    Ok(match name {
        ControllerName::Lqg | ControllerName::LqgMatched => Box::new(
            Lqg::from_design(env, &design, gain, SensorNoise::for_env(env)).map_err(failed)?,
        ),
        _ => Box::new(H2::from_design(env, &design, gain, penalties).map_err(failed)?),
    })
}

/// `untrained` for a trained policy: the same architecture at its initialisation (same seed,
/// scheme and output gain) with the same observation normaliser, so the comparison isolates what
/// training changed in the weights (mirror-symmetric too, when it is).
pub fn untrained_like(trained: &PolicyFile) -> Box<dyn Controller> {
    let mut widths = vec![trained.obs_dim];
    widths.extend(trained.layers.iter().map(|l| l.d_output));
    let mut file = PolicyFile::zeros(
        &trained.env_id,
        &trained.env_config_hash,
        trained.obs_dim,
        trained.act_dim,
        &[],
    );
    file.layers = initial_layers(
        &widths,
        trained.metadata.seed,
        trained.metadata.init_scheme.unwrap_or(InitScheme::Glorot),
        trained.metadata.init_output_gain.unwrap_or(1.0),
    );
    file.observation = trained.observation.clone();
    file.obs_norm = trained.obs_norm.clone();
    file.mirror = trained.mirror.clone();
    file.rest_observation = trained.rest_observation.clone();
    Box::new(QnnPolicy::from_file(file, "untrained"))
}

/// The policy file `path` denotes: the file itself, or `policy.json` of a checkpoint step
/// directory (one holding `state.json`), of the step a run directory's `latest` names, or of a
/// plain directory; a shipped `checkpoints/…` path is found from any directory
/// ([`shipped_path`]).
pub fn policy_path(path: &Path) -> Result<PathBuf, StudyError> {
    let path = shipped_path(path);
    let plain = path.join("policy.json");
    let checkpoint = path.join("state.json").exists() || path.join("latest").exists();
    if path.is_dir() && !checkpoint && plain.is_file() {
        // a directory that holds a policy file and nothing of a checkpoint
        return Ok(plain);
    }
    Ok(checkpoint_step(&path)?.map_or(path, |s| s.join("policy.json")))
}

/// The checkpoint step directory `path` denotes, `None` when it is a file.
pub fn checkpoint_step(path: &Path) -> Result<Option<PathBuf>, StudyError> {
    if !path.is_dir() {
        return Ok(None);
    }
    if path.join("state.json").exists() {
        return Ok(Some(path.to_path_buf()));
    }
    let bad = |reason: String| StudyError::Checkpoint {
        path: path.to_path_buf(),
        reason,
    };
    let latest = path.join("latest");
    if !latest.exists() {
        return Err(bad(
            "neither a checkpoint step directory (state.json) nor a run directory (latest)".into(),
        ));
    }
    let name = std::fs::read_to_string(&latest)
        .map_err(|e| bad(format!("cannot read {}: {e}", latest.display())))?;
    let name = name.trim();
    if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
        return Err(bad(format!(
            "`latest` names {name:?}, not a step directory"
        )));
    }
    Ok(Some(path.join(name)))
}

/// Loads the policy file `path` denotes (see [`policy_path`]).
pub fn load_policy_file(path: &Path) -> Result<PolicyFile, StudyError> {
    Ok(PolicyFile::load(&policy_path(path)?)?)
}

/// The environment to run the policy `file` (at `path`) on, with notes for the reader. With no
/// `env`/`set` asked for: the env pinned in the file, rebuilt exactly (a note when today's
/// preset of that name differs), or — for a file written before pinning — its id from today's
/// registry. Otherwise the env asked for (`set` alone: the policy's own overrides, then `set`;
/// with `env`: that id with `set`), which must be the pinned one (equal field by field) unless
/// `allow_mismatch`; `notes` gets what the reader should know.
pub fn policy_env(
    file: &PolicyFile,
    path: &Path,
    env: Option<&str>,
    set: &[String],
    allow_mismatch: bool,
    notes: &mut Vec<String>,
) -> Result<SuspensionEnv, StudyError> {
    let asked = env.is_some() || !set.is_empty();
    let Some(pinned) = &file.env else {
        if !asked {
            notes.push(format!(
                "warning: {} predates env pinning: evaluating on today's {} (pass --env/--set \
                 to choose)",
                path.display(),
                file.env_id
            ));
        }
        return Ok(SuspensionEnv::new(env_config(
            env.unwrap_or(&file.env_id),
            set,
        )?)?);
    };
    if !asked {
        let env = SuspensionEnv::from_pinned(pinned)?;
        let today = env_config(&pinned.config.id, &pinned.overrides)
            .and_then(SuspensionEnv::new)
            .map(|e| e.pinned(&pinned.overrides));
        if let Some(d) = today.ok().and_then(|t| pinned.first_difference(&t)) {
            notes.push(format!(
                "note: {} since training ({d}); evaluating on the env pinned in {}",
                pinned.config.id,
                path.display()
            ));
        }
        return Ok(env);
    }
    // `--set` alone changes the policy's own env: its overrides first, then the new ones
    let overrides: Vec<String> = match env {
        None => pinned.overrides.iter().chain(set).cloned().collect(),
        Some(_) => set.to_vec(),
    };
    let requested = SuspensionEnv::new(env_config(env.unwrap_or(&pinned.config.id), &overrides)?)?;
    let other = requested.pinned(&overrides);
    match pinned.first_difference(&other) {
        Some(difference) if !allow_mismatch => Err(StudyError::EnvMismatch {
            policy: path.to_path_buf(),
            trained: format!("{} {:?}", pinned.config.id, pinned.overrides),
            difference,
        }),
        Some(difference) => {
            notes.push(format!(
                "warning: evaluating {} off its training env ({difference})",
                path.display()
            ));
            Ok(requested)
        }
        None => Ok(requested),
    }
}
