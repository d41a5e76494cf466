//! One training run from start to finish, as `hisrl train` (and `hisrl paper --train`) runs
//! it: a fresh run claims its name (refused when taken, unless forced) or a resumed one continues
//! from its last complete checkpoint, under the run's process lock; the trainer the config names
//! runs; the final policy is saved as the run directory's `policy.json`.
use std::path::{Path, PathBuf};

use hisrl_envs::ConfigError;

use crate::checkpoint::{resolve, Checkpoint};
use crate::config::{Algorithm, TrainConfig};
use crate::emulator::EmulatorTrainer;
use crate::ppo::{PpoTrainer, RunOutcome, RunPaths};
use crate::run_lock::RunLock;
use crate::TrainError;

/// What to train.
#[derive(Clone, Debug, Default)]
pub struct TrainRequest {
    /// Training config (TOML); `None`: the embedded `train/configs/ppo.toml`.
    pub config: Option<PathBuf>,
    /// Overrides of the config, `key=value`.
    pub set: Vec<String>,
    /// Continue the run in this checkpoint directory (run or `step_<N>/`).
    pub resume: Option<PathBuf>,
    /// Output directory: `runs/<name>/`, `checkpoints/<name>/`.
    pub out: PathBuf,
    /// Replace an existing run of the same name.
    pub force: bool,
    /// The commit of the code, recorded in checkpoints.
    pub commit: Option<String>,
}

impl TrainRequest {
    /// The recipe of the shipped `checkpoints/ppo-his`: `train/configs/ppo-passive.toml` on
    /// `HisPaper-Active-v0`, run `ppo-his`, into `out`.
    pub fn paper_ppo(out: PathBuf, force: bool) -> Self {
        Self {
            config: Some(PathBuf::from("train/configs/ppo-passive.toml")),
            set: vec!["env.id=HisPaper-Active-v0".into(), "name=ppo-his".into()],
            out,
            force,
            ..Self::default()
        }
    }
}

/// A finished run.
#[derive(Debug)]
pub struct Trained {
    /// Its config.
    pub config: TrainConfig,
    /// What the trainer returned.
    pub outcome: RunOutcome,
    /// The run directory (`checkpoints/<name>/`).
    pub run_dir: PathBuf,
    /// The final policy file in it.
    pub policy: PathBuf,
    /// The log directory (`runs/<name>/`).
    pub log_dir: PathBuf,
}

/// Either trainer.
enum Trainer {
    Ppo(Box<PpoTrainer>),
    Emulator(Box<EmulatorTrainer>),
}

impl Trainer {
    fn config(&self) -> &TrainConfig {
        match self {
            Self::Ppo(t) => t.config(),
            Self::Emulator(t) => t.config(),
        }
    }

    fn run(&mut self) -> Result<RunOutcome, TrainError> {
        match self {
            Self::Ppo(t) => t.run(None),
            Self::Emulator(t) => t.run(),
        }
    }
}

/// Makes room for a fresh run in `paths`: an existing one is an error naming the ways on,
/// unless `force` (then it is deleted; the caller has validated everything before).
fn claim_run(name: &str, paths: &RunPaths, force: bool) -> Result<(), TrainError> {
    for dir in [&paths.log_dir, &paths.checkpoint_dir] {
        if !dir.exists() {
            continue;
        }
        if !force {
            return Err(TrainError::RunExists {
                name: name.into(),
                dir: dir.clone(),
                checkpoints: paths.checkpoint_dir.clone(),
            });
        }
        eprintln!("--force: deleting the previous run in {}", dir.display());
        std::fs::remove_dir_all(dir).map_err(|source| TrainError::Io {
            path: dir.clone(),
            source,
        })?;
    }
    Ok(())
}

/// The trainer of a resumed run, and its lock.
fn resumed(req: &TrainRequest, dir: &Path) -> Result<(Trainer, RunLock), TrainError> {
    if req.config.is_some() {
        return Err(ConfigError::Override {
            entry: "--config".into(),
            reason: "a resumed run uses its checkpoint's config (use --set to change it)".into(),
        }
        .into());
    }
    let step_dir = resolve(dir).map_err(TrainError::Resume)?;
    let run_dir = step_dir
        .parent()
        .map_or_else(|| step_dir.clone(), Path::to_path_buf);
    // taken before the checkpoint is read: a live writer may be replacing it
    let lock = RunLock::acquire(&run_dir)?;
    let mut ckpt = Checkpoint::load(&step_dir).map_err(TrainError::Resume)?;
    if !req.set.is_empty() {
        let changed = TrainConfig::parse(&ckpt.config.to_toml(), "checkpoint config", &req.set)?;
        changed.check_resumable_from(&ckpt.config)?;
        ckpt.config = changed;
    }
    let name = ckpt.config.name.clone();
    eprintln!(
        "resuming {name} from {} (step {})",
        step_dir.display(),
        ckpt.state.global_step
    );
    let paths = RunPaths {
        log_dir: req.out.join("runs").join(&name),
        checkpoint_dir: run_dir,
    };
    let trainer = PpoTrainer::resume(ckpt, paths, req.commit.clone())?;
    Ok((Trainer::Ppo(Box::new(trainer)), lock))
}

/// The trainer of a fresh run, and its lock.
fn fresh(req: &TrainRequest) -> Result<(Trainer, RunLock), TrainError> {
    let config = req
        .config
        .as_deref()
        .map(hisrl_study::shipped::shipped_path);
    let cfg = TrainConfig::load(config.as_deref(), &req.set)?;
    let paths = RunPaths {
        log_dir: req.out.join("runs").join(&cfg.name),
        checkpoint_dir: req.out.join("checkpoints").join(&cfg.name),
    };
    // held until the run ends: a second `train` of this run is refused
    let lock = RunLock::acquire(&paths.checkpoint_dir)?;
    claim_run(&cfg.name, &paths, req.force)?;
    let steps = match &cfg.algorithm {
        Algorithm::Emulator(e) => {
            format!("{} rounds of {} collected steps", e.rounds, e.collect_steps)
        }
        Algorithm::Ppo(p) => format!("{} steps", p.total_steps),
    };
    eprintln!(
        "training {} ({}) on {}: {steps}, {} envs on {} threads",
        cfg.name,
        cfg.algorithm.name(),
        cfg.env.id,
        cfg.env.num_envs,
        cfg.env.threads
    );
    let commit = req.commit.clone();
    let trainer = match cfg.algorithm {
        Algorithm::Emulator(_) => {
            Trainer::Emulator(Box::new(EmulatorTrainer::new(cfg, paths, commit)?))
        }
        Algorithm::Ppo(_) => Trainer::Ppo(Box::new(PpoTrainer::new(cfg, paths, commit)?)),
    };
    Ok((trainer, lock))
}

/// Runs `req` to its end and saves the final policy.
pub fn train(req: &TrainRequest) -> Result<Trained, TrainError> {
    let (mut trainer, _lock) = match &req.resume {
        Some(dir) => resumed(req, dir)?,
        None => fresh(req)?,
    };
    let config = trainer.config().clone();
    let outcome = trainer.run()?;
    let run_dir = outcome
        .checkpoint
        .as_ref()
        .and_then(|c| c.parent().map(Path::to_path_buf))
        .unwrap_or_else(|| req.out.join("checkpoints").join(&config.name));
    let policy = run_dir.join("policy.json");
    outcome.policy.save(&policy)?;
    Ok(Trained {
        log_dir: req.out.join("runs").join(&config.name),
        config,
        outcome,
        run_dir,
        policy,
    })
}
