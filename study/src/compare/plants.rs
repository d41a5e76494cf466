//! The plants a comparison runs on: the study's env (a policy's pinned env, or the one asked
//! for; its ideal plant on request) and the passive car of Table 1 beside it.
use hisrl_envs::env::{env_config, ActionMode, EnvConfig, SuspensionEnv};
use hisrl_envs::policy::PolicyFile;
use hisrl_envs::presets;

use super::{CompareSpec, DEFAULT_ENV};
use crate::factory;
use crate::StudyError;

/// The passive car of Table 1 under `cfg`'s roads, episodes and actuators (active: a car
/// without valves has nothing to drive semi-actively).
pub fn passive_car(cfg: &EnvConfig) -> Result<SuspensionEnv, StudyError> {
    let mut car = cfg.clone();
    car.suspension = "passive".into();
    car.action.mode = ActionMode::Active;
    Ok(SuspensionEnv::with_suspension(
        car,
        presets::suspension("passive")?,
    )?)
}

/// `env` with an ideal actuator and exact sensors: `action.lag`, `action.rate_limit`,
/// `action.latency_steps`, `observation.noise` and `[randomize]` removed (the observation
/// layout, the suspension and the reward kept, so a policy runs on it unchanged); `None` when
/// it has none of them.
pub fn ideal_plant(env: &SuspensionEnv) -> Result<Option<SuspensionEnv>, StudyError> {
    let mut cfg = env.config().clone();
    let real = cfg.action.lag.is_some()
        || cfg.action.rate_limit.is_some()
        || cfg.action.latency_steps > 0
        || cfg.observation.noise.is_some();
    if !real {
        return Ok(None);
    }
    cfg.action.lag = None;
    cfg.action.rate_limit = None;
    cfg.action.latency_steps = 0;
    cfg.observation.noise = None;
    cfg.randomize = None;
    Ok(Some(SuspensionEnv::with_plant(
        cfg,
        env.plant_config().clone(),
    )?))
}

/// The env of a study: the first policy's pinned env (checked against the others'), else the
/// one asked for; its ideal plant under `spec.ideal`.
pub(crate) fn study_env(
    spec: &CompareSpec,
    notes: &mut Vec<String>,
) -> Result<(SuspensionEnv, Option<PolicyFile>), StudyError> {
    let (env, file) = pinned_study_env(spec, notes)?;
    if !spec.ideal {
        return Ok((env, file));
    }
    match ideal_plant(&env)? {
        Some(ideal) => {
            notes.push(format!(
                "ideal plant: {} without its actuator model and sensor noise (the force is the \
                 command at once, the sensors exact); the references are designed for it",
                env.config().id
            ));
            Ok((ideal, file))
        }
        None => {
            notes.push(format!(
                "--ideal: {} has an ideal actuator and exact sensors already",
                env.config().id
            ));
            Ok((env, file))
        }
    }
}

/// The env of the first policy (checked against the other policies' envs), else the one
/// `spec` names.
fn pinned_study_env(
    spec: &CompareSpec,
    notes: &mut Vec<String>,
) -> Result<(SuspensionEnv, Option<PolicyFile>), StudyError> {
    let mut policies = spec.policies();
    let Some(first) = policies.next() else {
        let id = spec.env.as_deref().unwrap_or(DEFAULT_ENV);
        return Ok((SuspensionEnv::new(env_config(id, &spec.set)?)?, None));
    };
    let file = factory::load_policy_file(first)?;
    let env = factory::policy_env(
        &file,
        &factory::policy_path(first)?,
        spec.env.as_deref(),
        &spec.set,
        spec.allow_env_mismatch,
        notes,
    )?;
    let here = env.pinned(&[]);
    for p in policies {
        let other = factory::load_policy_file(p)?;
        let difference = other.env.as_ref().and_then(|e| e.first_difference(&here));
        if let Some(difference) = difference.filter(|_| !spec.allow_env_mismatch) {
            return Err(StudyError::EnvMismatch {
                policy: p.clone(),
                trained: other.env_id.clone(),
                difference: format!("{difference} (against the env of the first policy)"),
            });
        }
    }
    Ok((env, Some(file)))
}
