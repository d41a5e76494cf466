//! `hisrl soak`: runs the soak (`hisrl_study::soak`) and prints its table or JSON; any panic
//! or non-finite value is exit code 1.
use clap::Args;
use hisrl::envs::env::env_ids;
use hisrl::study::soak::soak;

use super::output::to_json;
use super::CliError;

/// Arguments of `hisrl soak`.
#[derive(Debug, Args)]
pub struct SoakArgs {
    /// Control steps per environment (1 to 10^9).
    #[arg(long, default_value_t = 100_000)]
    steps: usize,
    /// Environment id (repeatable; default: every registered id).
    #[arg(long)]
    env: Vec<String>,
    /// Seed of the episodes and actions.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print the report as one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `hisrl soak`.
pub fn run(args: SoakArgs) -> Result<(), CliError> {
    let ids: Vec<String> = if args.env.is_empty() {
        env_ids().iter().map(|s| s.to_string()).collect()
    } else {
        args.env.clone()
    };
    eprintln!(
        "soaking {} env(s), {} steps each (classes A–H, 0–40 m/s, manoeuvres, random/extreme actions)…",
        ids.len(),
        args.steps
    );
    let start = std::time::Instant::now();
    let report = soak(&ids, args.steps, args.seed)?;
    let seconds = start.elapsed().as_secs_f64();
    if args.json {
        let mut value = serde_json::to_value(&report).map_err(|source| CliError::Json {
            what: "soak report",
            source,
        })?;
        value["seconds"] = seconds.into();
        println!("{}", to_json(&value, "soak report")?);
    } else {
        println!(
            "{:24} {:>10} {:>8} {:>7} {:>10} {:>10}  terminations by reason",
            "env", "steps", "episodes", "panics", "non-finite", "truncated"
        );
        for (id, r) in &report.envs {
            let reasons: Vec<String> = r
                .terminated
                .iter()
                .map(|(k, v)| format!("{k}: {v}"))
                .collect();
            println!(
                "{id:24} {:>10} {:>8} {:>7} {:>10} {:>10}  {}",
                r.steps,
                r.episodes,
                r.panics,
                r.non_finite,
                r.truncated,
                if reasons.is_empty() {
                    "none".to_string()
                } else {
                    reasons.join(", ")
                }
            );
        }
        println!(
            "{seconds:.1} s; {} panics or non-finite values",
            report.failures
        );
    }
    if report.failures > 0 {
        return Err(CliError::SoakFailed {
            failures: report.failures,
        });
    }
    Ok(())
}
