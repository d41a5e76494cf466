//! `hisrl eval`: a checkpoint (run or step directory) or policy file against the passive
//! controller on held-out roads; `eval.json` and a table on stdout.
use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use hisrl::envs::controllers::{Controller, Passive};
use hisrl::envs::evaluate::{held_out_specs, run_episode};
use hisrl::envs::policy::QnnPolicy;

use super::compare::{bootstrap, check_held_out, metric_map, Stat, KEY_METRICS};
use super::controllers::{policy_env, policy_path};
use super::output::{create_dir, to_json, write_json, Written};
use super::CliError;

/// Arguments of `hisrl eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// A checkpoint directory (run directory or `step_<N>/`) or a policy file.
    #[arg(long)]
    checkpoint: PathBuf,
    /// Environment id (default: the env pinned in the policy file, rebuilt exactly).
    #[arg(long)]
    env: Option<String>,
    /// Overrides of the environment, `key=value` (repeatable).
    #[arg(long = "set")]
    set: Vec<String>,
    /// Evaluate on `--env`/`--set` even where they differ from the policy's training env.
    #[arg(long)]
    allow_env_mismatch: bool,
    /// Held-out road episodes.
    #[arg(long, default_value_t = 10)]
    episodes: usize,
    /// First held-out road seed.
    #[arg(long, default_value_t = 1_000_000_000)]
    seed: u64,
    /// Output directory (created).
    #[arg(long, default_value = "out/eval")]
    out: PathBuf,
    /// Print eval.json's object on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `hisrl eval`.
pub fn run(args: EvalArgs) -> Result<(), CliError> {
    check_held_out(args.episodes, args.seed)?;
    let file = policy_path(&args.checkpoint)?;
    let probe = QnnPolicy::load(&file).map_err(CliError::Policy)?;
    let mut env = policy_env(
        probe.file(),
        &file,
        args.env.as_deref(),
        &args.set,
        args.allow_env_mismatch,
    )?;
    let cfg = env.config().clone();
    let id = cfg.id.clone();
    let mut policy = QnnPolicy::load_for(&file, &env).map_err(CliError::Policy)?;
    let mut passive = Passive::new(&env);
    let specs = held_out_specs(&cfg, args.episodes, args.seed);
    eprintln!(
        "evaluating {} on {id} ({} held-out episodes, seeds {}..{})",
        file.display(),
        args.episodes,
        args.seed,
        args.seed + args.episodes as u64 - 1
    );
    let mut runs = |ctl: &mut dyn Controller| -> Result<Vec<BTreeMap<String, f64>>, CliError> {
        specs
            .iter()
            .map(|s| {
                Ok(metric_map(
                    &run_episode(&mut env, ctl, *s, false)?.summary.metrics,
                ))
            })
            .collect()
    };
    let trained = runs(&mut policy)?;
    let base = runs(&mut passive)?;
    let stats = |rows: &[BTreeMap<String, f64>]| -> BTreeMap<String, Stat> {
        rows[0]
            .keys()
            .enumerate()
            .map(|(i, k)| {
                let v: Vec<f64> = rows.iter().filter_map(|r| r.get(k).copied()).collect();
                (k.clone(), bootstrap(&v, args.seed ^ i as u64))
            })
            .collect()
    };
    let (ms, ps) = (stats(&trained), stats(&base));
    let improvement: BTreeMap<String, f64> = ms
        .iter()
        .filter(|(k, _)| ps.get(*k).is_some_and(|p| p.mean != 0.0))
        .map(|(k, s)| (k.clone(), 1.0 - s.mean / ps[k].mean))
        .collect();
    let report = serde_json::json!({
        "checkpoint": args.checkpoint,
        "policy": file,
        "env": id,
        "episodes": args.episodes,
        "seeds": specs.iter().map(|s| s.road_seed).collect::<Vec<_>>(),
        "metrics": ms,
        "passive": ps,
        "improvement_vs_passive": improvement,
    });
    create_dir(&args.out)?;
    let path = args.out.join("eval.json");
    write_json(&path, &report, "eval")?;
    if args.json {
        println!("{}", to_json(&report, "eval")?);
    } else {
        println!("| metric | policy | passive | change |\n|---|---|---|---|");
        for k in &KEY_METRICS[..6] {
            if let (Some(m), Some(p)) = (ms.get(*k), ps.get(*k)) {
                println!(
                    "| `{k}` | {:.4} [{:.4}, {:.4}] | {:.4} | {:+.1} % |",
                    m.mean,
                    m.ci95[0],
                    m.ci95[1],
                    p.mean,
                    -100.0 * improvement.get(*k).copied().unwrap_or(0.0)
                );
            }
        }
    }
    let mut written = Written::default();
    written.push(path);
    written.report();
    Ok(())
}
