//! Controller names on the command line: `passive`, `skyhook`, `groundhook`, `lqr`,
//! `untrained` (the default QNN architecture 12/16 → 64 → 64 → 4 at its seed-0 initialisation)
//! and `policy:FILE` (a frozen policy file, or a checkpoint directory holding one).
use std::path::{Path, PathBuf};

use burn::tensor::Device;
use hisrl::envs::controllers::{Controller, Groundhook, Lqr, Passive, Skyhook};
use hisrl::envs::env::{env_config, Env, HalfCarEnv};
use hisrl::envs::policy::{InitScheme, PolicyFile, QnnPolicy};
use hisrl::envs::ConfigError;
use hisrl::train::checkpoint;
use hisrl::train::quaternion::QuaternionMlpConfig;

use super::CliError;

/// The accepted controller names.
pub const NAMES: &str = "passive, skyhook, groundhook, lqr, untrained, policy:FILE";

/// Hidden widths of the default quaternion policy.
pub const DEFAULT_HIDDEN: [usize; 2] = [64, 64];

/// Builds the controller `name` for `env`.
pub fn build(name: &str, env: &HalfCarEnv) -> Result<Box<dyn Controller>, CliError> {
    Ok(match name {
        "passive" => Box::new(Passive::new(env)),
        "skyhook" => Box::new(Skyhook::new(env, 3000.0)),
        "groundhook" => Box::new(Groundhook::new(env, 1500.0)),
        "lqr" => Box::new(Lqr::new(env).map_err(|e| ConfigError::Override {
            entry: "controller=lqr".into(),
            reason: e.to_string(),
        })?),
        "untrained" => {
            let (d, a) = (env.observation_space().dim(), env.action_space().dim());
            let mut file = QuaternionMlpConfig::new(d, DEFAULT_HIDDEN.to_vec(), a)
                .init(&Device::flex())
                .to_policy_file(&env.config().id, &env.config_hash(), a);
            file.observation = env.observation_names().to_vec();
            Box::new(QnnPolicy::from_file(file, "untrained"))
        }
        other if other.starts_with("policy:") => {
            let given = Path::new(&other["policy:".len()..]);
            let mut p = QnnPolicy::load_for(&policy_path(given)?, env).map_err(CliError::Policy)?;
            let stem = given
                .file_stem()
                .map_or("policy".into(), |s| s.to_string_lossy());
            p.set_name(format!("policy:{stem}"));
            Box::new(p)
        }
        other => {
            return Err(ConfigError::UnknownName {
                field: "controller".into(),
                value: other.into(),
                accepted: NAMES.into(),
            }
            .into())
        }
    })
}

/// The policy file `path` denotes: the file itself, or `policy.json` of a checkpoint step
/// directory or of a run directory's latest checkpoint.
pub fn policy_path(path: &Path) -> Result<PathBuf, CliError> {
    if path.is_dir() {
        let step = checkpoint::resolve(path).map_err(CliError::Checkpoint)?;
        Ok(step.join("policy.json"))
    } else {
        Ok(path.to_path_buf())
    }
}

/// Loads the policy file `path` denotes (see [`policy_path`]).
pub fn load_policy_file(path: &Path) -> Result<PolicyFile, CliError> {
    let file = policy_path(path)?;
    PolicyFile::load(&file).map_err(CliError::Policy)
}

/// `untrained` for a trained policy: the same architecture at its initialisation (same seed,
/// scheme and output gain) with the same observation normaliser, so the comparison isolates what
/// training changed in the weights (mirror-symmetric too, when it is).
pub fn untrained_like(trained: &PolicyFile) -> Box<dyn Controller> {
    let hidden: Vec<usize> = trained.layers[..trained.layers.len().saturating_sub(1)]
        .iter()
        .map(|l| l.d_output)
        .collect();
    let scheme = trained.metadata.init_scheme.unwrap_or(InitScheme::Glorot);
    let mut file = QuaternionMlpConfig::new(trained.obs_dim, hidden, trained.act_dim)
        .with_seed(trained.metadata.seed)
        .with_scheme(scheme)
        .with_output_gain(trained.metadata.init_output_gain.unwrap_or(1.0))
        .init(&Device::flex())
        .to_policy_file(&trained.env_id, &trained.env_config_hash, trained.act_dim);
    file.observation = trained.observation.clone();
    file.obs_norm = trained.obs_norm.clone();
    file.mirror = trained.mirror.clone();
    file.rest_observation = trained.rest_observation.clone();
    Box::new(QnnPolicy::from_file(file, "untrained"))
}

/// The environment to run the policy `file` (at `path`) on. With no `env`/`set` asked for: the
/// env pinned in the file, rebuilt exactly (a note when today's preset of that name differs),
/// or — for a file written before pinning — its id from today's registry, with a warning.
/// Otherwise the env asked for (`set` alone: the policy's own overrides, then `set`; with `env`:
/// that id with `set`), which must be the pinned one (same hash) unless `allow_mismatch`.
pub fn policy_env(
    file: &PolicyFile,
    path: &Path,
    env: Option<&str>,
    set: &[String],
    allow_mismatch: bool,
) -> Result<HalfCarEnv, CliError> {
    let asked = env.is_some() || !set.is_empty();
    let Some(pinned) = &file.env else {
        if !asked {
            eprintln!(
                "warning: {} predates env pinning: evaluating on today's {} (pass --env/--set \
                 to choose)",
                path.display(),
                file.env_id
            );
        }
        return Ok(HalfCarEnv::new(env_config(
            env.unwrap_or(&file.env_id),
            set,
        )?)?);
    };
    if !asked {
        let env = HalfCarEnv::from_pinned(pinned)?;
        let today = env_config(&pinned.config.id, &pinned.overrides)
            .and_then(HalfCarEnv::new)
            .map(|e| e.pinned(&pinned.overrides));
        if let Some(d) = today.ok().and_then(|t| pinned.first_difference(&t)) {
            eprintln!(
                "note: {} since training ({d}); evaluating on the env pinned in {}",
                pinned.config.id,
                path.display()
            );
        }
        return Ok(env);
    }
    // `--set` alone changes the policy's own env: its overrides first, then the new ones
    let overrides: Vec<String> = match env {
        None => pinned.overrides.iter().chain(set).cloned().collect(),
        Some(_) => set.to_vec(),
    };
    let requested = HalfCarEnv::new(env_config(env.unwrap_or(&pinned.config.id), &overrides)?)?;
    let other = requested.pinned(&overrides);
    match pinned.first_difference(&other) {
        Some(difference) if !allow_mismatch => Err(CliError::EnvMismatch {
            policy: path.to_path_buf(),
            trained: format!("{} {:?}", pinned.config.id, pinned.overrides),
            difference,
        }),
        Some(difference) => {
            eprintln!(
                "warning: evaluating {} off its training env ({difference})",
                path.display()
            );
            Ok(requested)
        }
        None => Ok(requested),
    }
}
