//! `hisrl eval`: a checkpoint (run or step directory) or policy file against the passive
//! controller on held-out roads; `eval.json` and a table on stdout.
use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use hisrl::envs::controllers::{Controller, Passive};
use hisrl::envs::evaluate::{held_out_specs, run_episode, SeedSet};
use hisrl::envs::policy::QnnPolicy;

use super::compare::{check_held_out, column, metric_map, terminations, KEY_METRICS};
use super::controllers::{policy_env, policy_path};
use super::output::{create_dir, to_json, write_json, Written};
use super::stats::{bootstrap, paired_change, Stat};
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
    let seed_set = check_held_out(args.episodes, args.seed)?;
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
    type Runs = (Vec<BTreeMap<String, f64>>, Vec<Option<&'static str>>);
    let mut runs = |ctl: &mut dyn Controller| -> Result<Runs, CliError> {
        let (mut rows, mut reasons) = (Vec::new(), Vec::new());
        for s in &specs {
            let rec = run_episode(&mut env, ctl, *s, false)?;
            rows.push(metric_map(&rec.summary.metrics));
            reasons.push(rec.reason);
        }
        Ok((rows, reasons))
    };
    let (trained, trained_ended) = runs(&mut policy)?;
    let (base, base_ended) = runs(&mut passive)?;
    let keys: Vec<String> = trained[0].keys().cloned().collect();
    let stats = |rows: &[BTreeMap<String, f64>]| -> BTreeMap<String, Stat> {
        keys.iter()
            .enumerate()
            .map(|(i, k)| (k.clone(), bootstrap(&column(rows, k), args.seed ^ i as u64)))
            .collect()
    };
    let (ms, ps) = (stats(&trained), stats(&base));
    let change: BTreeMap<String, Stat> = keys
        .iter()
        .enumerate()
        .filter_map(|(i, k)| {
            paired_change(
                &column(&trained, k),
                &column(&base, k),
                args.seed ^ i as u64,
            )
            .map(|c| (k.clone(), c))
        })
        .collect();
    let report = serde_json::json!({
        "checkpoint": args.checkpoint,
        "policy": file,
        "env": id,
        "env_overrides": if args.env.is_some() || !args.set.is_empty() {
            Some(args.set.clone())
        } else {
            probe.file().env.as_ref().map(|e| e.overrides.clone())
        },
        "episodes": args.episodes,
        "roads": {
            "set": seed_set,
            "first_seed": args.seed,
            "last_seed": args.seed + args.episodes as u64 - 1,
            "legend": SeedSet::LEGEND,
        },
        "seeds": specs.iter().map(|s| s.road_seed).collect::<Vec<_>>(),
        "metrics": ms,
        "passive": ps,
        "change_vs_passive": change,
        "early_terminations": {
            "policy": terminations(&trained_ended),
            "passive": terminations(&base_ended),
        },
    });
    create_dir(&args.out)?;
    let path = args.out.join("eval.json");
    write_json(&path, &report, "eval")?;
    if args.json {
        println!("{}", to_json(&report, "eval")?);
    } else {
        println!(
            "{} set roads, seeds {}..{}\n\n| metric | policy | passive | change [paired 95 % CI] |\n|---|---|---|---|",
            report["roads"]["set"].as_str().unwrap_or_default(),
            args.seed,
            args.seed + args.episodes as u64 - 1
        );
        for k in &KEY_METRICS[..6] {
            if let (Some(m), Some(p), Some(c)) = (ms.get(*k), ps.get(*k), change.get(*k)) {
                println!(
                    "| `{k}` | {:.4} [{:.4}, {:.4}] | {:.4} | {:+.1} % [{:+.1}, {:+.1}] |",
                    m.mean,
                    m.ci95[0],
                    m.ci95[1],
                    p.mean,
                    100.0 * c.mean,
                    100.0 * c.ci95[0],
                    100.0 * c.ci95[1]
                );
            }
        }
        let n = |e: &[Option<&str>]| e.iter().filter(|r| r.is_some()).count();
        println!(
            "| early terminations | {}/{} | {}/{} | |",
            n(&trained_ended),
            args.episodes,
            n(&base_ended),
            args.episodes
        );
    }
    let mut written = Written::default();
    written.push(path);
    written.report();
    Ok(())
}
