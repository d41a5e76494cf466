//! `hisrl train`: trains a controller (PPO by default, `train/configs/ppo.toml`; the paper's
//! specialized learning with `--config train/configs/emulator.toml`), writing
//! `runs/<name>/` (TensorBoard + CSV), `checkpoints/<name>/` (step checkpoints, `latest`,
//! the final `policy.json`) and `compare/<name>/` (the final comparison) under `--out`.
use std::path::{Path, PathBuf};
use std::process::Command;

use clap::Args;
use hisrl::envs::ConfigError;
use hisrl::train::checkpoint::{resolve, Checkpoint};
use hisrl::train::config::{Algorithm, TrainConfig};
use hisrl::train::emulator::EmulatorTrainer;
use hisrl::train::ppo::{PpoTrainer, RunOutcome, RunPaths};
use hisrl::train::run_lock::RunLock;

use super::compare::{self, CompareArgs};
use super::output::{to_json, Written};
use super::CliError;

/// Arguments of `hisrl train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Training config (TOML); default: the embedded `train/configs/ppo.toml`.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Overrides of the config, `key=value` (repeatable), e.g. `ppo.learning_rate=1e-3`.
    #[arg(long = "set")]
    set: Vec<String>,
    /// Continue the run in this checkpoint directory (a run directory or one `step_<N>/`);
    /// its saved config is used (`--set` still applies).
    #[arg(long)]
    resume: Option<PathBuf>,
    /// Output directory (created): runs/, checkpoints/, compare/.
    #[arg(long, default_value = "out/train")]
    out: PathBuf,
    /// Replace an existing run of the same name (its logs and checkpoints are deleted once the
    /// config has been checked); without it an existing run is an error.
    #[arg(long)]
    force: bool,
    /// Held-out road episodes of the final comparison (0 skips it).
    #[arg(long, default_value_t = 10)]
    compare_episodes: usize,
    /// Print the run's result as one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

impl TrainArgs {
    /// The recipe of `checkpoints/ppo-his` on the paper's HIS (`train/configs/ppo-passive.toml`
    /// with `HisPaper-Active-v0`, run `ppo-his`) into `out`; `force` replaces a previous run.
    pub fn for_paper(out: PathBuf, force: bool) -> Self {
        Self {
            config: Some(PathBuf::from("train/configs/ppo-passive.toml")),
            set: vec!["env.id=HisPaper-Active-v0".into(), "name=ppo-his".into()],
            resume: None,
            out,
            force,
            compare_episodes: 10,
            json: false,
        }
    }
}

/// The commit of the working tree, if this runs inside a git checkout.
fn git_commit() -> Option<String> {
    let out = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
        .filter(|s| !s.is_empty())
}

/// Makes room for a fresh run in `paths`: an existing one is an error naming the ways on,
/// unless `force` (then it is deleted; the caller has validated everything before).
fn claim_run(name: &str, paths: &RunPaths, force: bool) -> Result<(), CliError> {
    for dir in [&paths.log_dir, &paths.checkpoint_dir] {
        if !dir.exists() {
            continue;
        }
        if !force {
            return Err(CliError::RunExists {
                name: name.into(),
                dir: dir.clone(),
                checkpoints: paths.checkpoint_dir.clone(),
            });
        }
        eprintln!("--force: deleting the previous run in {}", dir.display());
        std::fs::remove_dir_all(dir).map_err(|source| CliError::Io {
            path: dir.clone(),
            source,
        })?;
    }
    Ok(())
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

    fn run(&mut self) -> Result<RunOutcome, CliError> {
        Ok(match self {
            Self::Ppo(t) => t.run(None)?,
            Self::Emulator(t) => t.run()?,
        })
    }
}

/// Runs `hisrl train`.
pub fn run(args: TrainArgs) -> Result<(), CliError> {
    if args.compare_episodes > 0 {
        // checked before training, not after it
        hisrl::envs::limits::count(
            "--compare-episodes",
            args.compare_episodes,
            hisrl::envs::limits::MAX_EPISODES,
            "0 (skip) or 1 to 10000",
        )?;
    }
    let commit = git_commit();
    let lock: RunLock;
    let mut trainer = match &args.resume {
        Some(dir) => {
            if args.config.is_some() {
                return Err(ConfigError::Override {
                    entry: "--config".into(),
                    reason: "a resumed run uses its checkpoint's config (use --set to change it)"
                        .into(),
                }
                .into());
            }
            let step_dir = resolve(dir).map_err(CliError::Checkpoint)?;
            let run_dir = step_dir
                .parent()
                .map_or_else(|| step_dir.clone(), Path::to_path_buf);
            lock = RunLock::acquire(&run_dir)?;
            let mut ckpt = Checkpoint::load(&step_dir).map_err(CliError::Checkpoint)?;
            if !args.set.is_empty() {
                let changed =
                    TrainConfig::parse(&ckpt.config.to_toml(), "checkpoint config", &args.set)?;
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
                log_dir: args.out.join("runs").join(&name),
                checkpoint_dir: run_dir,
            };
            Trainer::Ppo(Box::new(PpoTrainer::resume(ckpt, paths, commit)?))
        }
        None => {
            let cfg = TrainConfig::load(args.config.as_deref(), &args.set)?;
            let paths = RunPaths {
                log_dir: args.out.join("runs").join(&cfg.name),
                checkpoint_dir: args.out.join("checkpoints").join(&cfg.name),
            };
            // held until the process ends: a second `train` of this run is refused
            lock = RunLock::acquire(&paths.checkpoint_dir)?;
            claim_run(&cfg.name, &paths, args.force)?;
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
            match cfg.algorithm {
                Algorithm::Emulator(_) => {
                    Trainer::Emulator(Box::new(EmulatorTrainer::new(cfg, paths, commit)?))
                }
                Algorithm::Ppo(_) => Trainer::Ppo(Box::new(PpoTrainer::new(cfg, paths, commit)?)),
            }
        }
    };
    let cfg = trainer.config().clone();
    let _lock = lock;
    let outcome = trainer.run()?;
    let mut written = Written::default();
    let run_dir = outcome
        .checkpoint
        .as_ref()
        .and_then(|c| c.parent().map(Path::to_path_buf))
        .unwrap_or_else(|| args.out.join("checkpoints").join(&cfg.name));
    let policy_path = run_dir.join("policy.json");
    outcome
        .policy
        .save(&policy_path)
        .map_err(CliError::Policy)?;
    written.push(policy_path.clone());
    written.push(args.out.join("runs").join(&cfg.name));
    eprintln!(
        "trained {} steps in {:.0} s ({:.0} steps/s)",
        outcome.global_step,
        outcome.wall_seconds,
        outcome.global_step as f64 / outcome.wall_seconds.max(1e-9)
    );
    let comparison = if args.compare_episodes > 0 {
        // the run directory (its latest checkpoint holds the final policy): `policy:<name>`
        let cargs = CompareArgs::for_policy(
            run_dir.clone(),
            args.compare_episodes,
            args.out.join("compare").join(&cfg.name),
            args.json,
        );
        Some(compare::run(cargs)?)
    } else {
        None
    };
    if args.json {
        let report = serde_json::json!({
            "name": cfg.name,
            "env": cfg.env.id,
            "steps": outcome.global_step,
            "wall_seconds": outcome.wall_seconds,
            "policy": policy_path,
            // the last evaluation during training: validation roads, not test figures
            "validation": outcome.eval.map(|e| serde_json::json!({
                "first_seed": cfg.eval.seed,
                "episodes": cfg.eval.episodes,
                "early_terminations": e.early_terminations,
                "rms_acc_w": e.rms_acc_w,
                "improvement_vs_passive": e.improvement_vs_passive,
                "rms_travel": e.rms_travel,
                "passive_rms_travel": e.passive_rms_travel,
            })),
            "compare": comparison,
        });
        println!("{}", to_json(&report, "train")?);
    }
    written.report();
    Ok(())
}
