//! The cells of the grid and their envs: the plan of cells in report order, the checks of its
//! axes, the nominal env every controller is designed on, and each cell's env.
use hisrl_envs::env::{env_config, PlantConfig, RoadKind, SuspensionEnv};
use hisrl_envs::policy::PolicyFile;
use hisrl_envs::presets;
use hisrl_envs::roads::Iso8608Class;
use hisrl_envs::ConfigError;

use super::{GridSpec, NamedPerturbation, NOMINAL};
use crate::compare::DEFAULT_ENV;
use crate::factory::{self, ControllerName};
use crate::StudyError;

/// The env a study designs on, with the first policy's file, and its overrides.
/// One cell to run: its operating point and perturbation.
pub(super) struct CellPlan {
    pub(super) class: Iso8608Class,
    pub(super) speed: f64,
    pub(super) perturbation: Option<NamedPerturbation>,
}

pub(super) fn nominal_env(
    spec: &GridSpec,
    notes: &mut Vec<String>,
) -> Result<(SuspensionEnv, Option<PolicyFile>, Vec<String>), StudyError> {
    let mut policies = spec.controllers.iter().filter_map(|c| match c {
        ControllerName::Policy(p) => Some(p),
        _ => None,
    });
    let Some(first) = policies.next() else {
        let id = spec.env.as_deref().unwrap_or(DEFAULT_ENV);
        return Ok((SuspensionEnv::new(env_config(id, &[])?)?, None, Vec::new()));
    };
    let path = factory::policy_path(first)?;
    let file = factory::load_policy_file(first)?;
    let pinned_id = file.env.as_ref().map_or(&file.env_id, |e| &e.config.id);
    if let Some(id) = spec.env.as_deref().filter(|id| id != pinned_id) {
        return Err(StudyError::GridEnv {
            policy: path,
            trained: pinned_id.clone(),
            difference: format!("--env asks for {id}"),
        });
    }
    let env = factory::policy_env(&file, &path, None, &[], false, notes)?;
    let overrides = file
        .env
        .as_ref()
        .map(|e| e.overrides.clone())
        .unwrap_or_default();
    if !overrides.is_empty() {
        notes.push(format!(
            "every controller runs on the env pinned in {}: {} with {:?}",
            first.display(),
            env.config().id,
            overrides
        ));
    }
    let here = env.pinned(&[]);
    for p in policies {
        let other = factory::load_policy_file(p)?;
        if let Some(difference) = other.env.as_ref().and_then(|e| e.first_difference(&here)) {
            return Err(StudyError::GridEnv {
                policy: p.clone(),
                trained: other.env_id.clone(),
                difference: format!("its env differs from the first policy's at {difference}"),
            });
        }
    }
    Ok((env, Some(file), overrides))
}

/// The env of one cell for `passive_car` or the study's suspension.
pub(super) fn cell_env(
    nominal: &SuspensionEnv,
    plan: &CellPlan,
    passive_car: bool,
) -> Result<(SuspensionEnv, Vec<String>), StudyError> {
    let mut cfg = nominal.config().clone();
    cfg.road.kind = RoadKind::Road;
    cfg.road.classes = vec![plan.class];
    cfg.road.speed = [plan.speed, plan.speed];
    let mut plant = if passive_car {
        cfg.suspension = PASSIVE_CAR_PRESET.into();
        cfg.action.mode = hisrl_envs::env::ActionMode::Active;
        PlantConfig::Half(presets::suspension(PASSIVE_CAR_PRESET)?)
    } else {
        nominal.plant_config().clone()
    };
    let changed = plan
        .perturbation
        .as_ref()
        .map(|p| p.perturbation.apply(&mut cfg, &mut plant))
        .unwrap_or_default();
    Ok((SuspensionEnv::with_plant(cfg, plant)?, changed))
}

/// The suspension preset of `passive-car`.
pub(super) const PASSIVE_CAR_PRESET: &str = "passive";

/// The axes are not empty and hold no value twice, the speeds lie in (0, 60] m/s, and a
/// thread count is at least 1.
pub(super) fn check_axes(spec: &GridSpec) -> Result<(), ConfigError> {
    if spec.speeds.is_empty() || spec.classes.is_empty() {
        return Err(ConfigError::OutOfRange {
            field: if spec.speeds.is_empty() {
                "--speeds"
            } else {
                "--classes"
            }
            .into(),
            value: 0.0,
            accepted: "[1, ∞) values",
        });
    }
    for (i, v) in spec.speeds.iter().enumerate() {
        if spec.speeds[..i].contains(v) {
            return Err(ConfigError::Duplicate {
                field: "--speeds".into(),
                value: v.to_string(),
            });
        }
    }
    for (i, c) in spec.classes.iter().enumerate() {
        if spec.classes[..i].contains(c) {
            return Err(ConfigError::Duplicate {
                field: "--classes".into(),
                value: format!("{c:?}"),
            });
        }
    }
    for &v in &spec.speeds {
        hisrl_envs::limits::positive_at_most(
            "--speeds",
            v,
            hisrl_envs::limits::MAX_SPEED,
            "(0, 60] m/s",
        )?;
    }
    if let Some(&t) = spec.threads.as_ref().filter(|&&t| t == 0) {
        return Err(ConfigError::OutOfRange {
            field: "--threads".into(),
            value: t as f64,
            accepted: "[1, ∞)",
        });
    }
    Ok(())
}

/// The cells of `spec` in report order.
pub(super) fn cell_plans(spec: &GridSpec) -> Vec<CellPlan> {
    let mut plans: Vec<CellPlan> = spec
        .classes
        .iter()
        .flat_map(|&class| {
            spec.speeds.iter().map(move |&speed| CellPlan {
                class,
                speed,
                perturbation: None,
            })
        })
        .collect();
    let has_nominal = spec.classes.contains(&NOMINAL.0) && spec.speeds.contains(&NOMINAL.1);
    if !has_nominal && !spec.perturbations.is_empty() {
        plans.push(CellPlan {
            class: NOMINAL.0,
            speed: NOMINAL.1,
            perturbation: None,
        });
    }
    for p in &spec.perturbations {
        plans.push(CellPlan {
            class: NOMINAL.0,
            speed: NOMINAL.1,
            perturbation: Some(p.clone()),
        });
    }
    plans
}
