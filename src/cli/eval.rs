//! `hisrl eval`: a checkpoint (run or step directory) or policy file against the uncontrolled
//! suspension on held-out roads (`hisrl_study::eval`); `eval.json` and a table on stdout.
use std::path::PathBuf;

use clap::Args;
use hisrl::render;
use hisrl::study::eval::{evaluate, EvalSpec};
use hisrl::study::held_out::{HeldOutRoads, TEST_SEEDS};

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
    /// First held-out road seed (default: the first test road).
    #[arg(long, default_value_t = TEST_SEEDS.start)]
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
    let spec = EvalSpec {
        checkpoint: args.checkpoint,
        env: args.env,
        set: args.set,
        allow_env_mismatch: args.allow_env_mismatch,
        roads: HeldOutRoads::new(args.episodes, args.seed)?,
    };
    eprintln!(
        "evaluating {} ({} held-out episodes, seeds {}..{})",
        spec.checkpoint.display(),
        spec.roads.episodes(),
        spec.roads.first_seed(),
        spec.roads.last_seed()
    );
    let report = evaluate(&spec)?;
    for note in &report.notes {
        eprintln!("{note}");
    }
    create_dir(&args.out)?;
    let path = args.out.join("eval.json");
    write_json(&path, &report, "eval")?;
    if args.json {
        println!("{}", to_json(&report, "eval")?);
    } else {
        print!("{}", render::eval::table(&report));
    }
    Written(vec![path]).report();
    Ok(())
}
