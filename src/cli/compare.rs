//! `hisrl compare`: parses the study (`hisrl_study::compare`), runs it, writes `compare.json`,
//! `compare.md` and the PNGs.
use std::path::{Path, PathBuf};

use clap::Args;
use hisrl::render;
use hisrl::study::compare::{compare, CompareReport, CompareSpec, DEFAULT_BASELINES};
use hisrl::study::factory::ControllerName;
use hisrl::study::held_out::{HeldOutRoads, TEST_SEEDS};
use hisrl::study::pareto::pareto;

use super::output::{create_dir, to_json, write_json, Written};
use super::CliError;

/// Arguments of `hisrl compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Environment id (see `hisrl envs`); default: the env pinned in the first `--policy`,
    /// else `HisPaper-Active-v0`.
    #[arg(long)]
    env: Option<String>,
    /// Controllers to compare, comma separated (`uncontrolled` — no force on this env's
    /// suspension, i.e. the uncontrolled HIS on an HIS env — is always included):
    /// uncontrolled, passive-car (the passive car of Table 1 on the same roads), skyhook,
    /// groundhook, lqr (oracle), h2 (the LQ optimum of the env's reward, an oracle), lqg (h2's
    /// gain on a Kalman filter of the policy's observation), h2-matched and lqg-matched (the
    /// same at the uncontrolled travel), h2-smooth (h2-matched with its force above 20 Hz held
    /// to 30 N), untrained.
    #[arg(long, default_value = DEFAULT_BASELINES)]
    baselines: String,
    /// A frozen policy file or checkpoint directory to compare (repeatable); reported as
    /// `policy:<file stem>`.
    #[arg(long)]
    policy: Vec<PathBuf>,
    /// Held-out road episodes per controller.
    #[arg(long, default_value_t = 10)]
    episodes: usize,
    /// First held-out road seed (default: the first test road).
    #[arg(long, default_value_t = TEST_SEEDS.start)]
    seed: u64,
    /// Overrides of the environment, `key=value` (repeatable).
    #[arg(long = "set")]
    set: Vec<String>,
    /// Compare on `--env`/`--set` even where they differ from a policy's training env.
    #[arg(long)]
    allow_env_mismatch: bool,
    /// Output directory (created).
    #[arg(long, default_value = "out/compare")]
    out: PathBuf,
    /// Skip the Pareto study (`pareto.json`, `pareto.png`: the h2 envelope, skyhook's gain and
    /// h2's chatter penalty swept on the same roads; active envs only).
    #[arg(long)]
    no_pareto: bool,
    /// Run on the env's ideal plant: no actuator lag, rate limit or latency, exact sensors
    /// (default: the env as pinned or registered, e.g. the realistic plant of
    /// `HisClassic-Realistic-v0`)
    #[arg(long)]
    ideal: bool,
    /// Print compare.json's object on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `hisrl compare`.
pub fn run(args: CompareArgs) -> Result<(), CliError> {
    let mut controllers = ControllerName::parse_list(&args.baselines)?;
    controllers.extend(args.policy.iter().cloned().map(ControllerName::Policy));
    let spec = CompareSpec {
        env: args.env,
        set: args.set,
        allow_env_mismatch: args.allow_env_mismatch,
        controllers,
        roads: HeldOutRoads::new(args.episodes, args.seed)?,
        scenarios: true,
        record: true,
        pareto: !args.no_pareto,
        ideal: args.ideal,
    };
    let report = run_and_write(&spec, &args.out)?;
    if args.json {
        println!("{}", to_json(&report, "compare")?);
    } else {
        print!("{}", render::compare::markdown(&report));
    }
    Ok(())
}

/// Runs `spec` and writes its files into `out` (the "wrote" lines on stderr); `hisrl train`'s
/// final comparison runs through here too.
pub fn run_and_write(spec: &CompareSpec, out: &Path) -> Result<CompareReport, CliError> {
    eprintln!(
        "comparing on {} held-out episodes, seeds {}..{}",
        spec.roads.episodes(),
        spec.roads.first_seed(),
        spec.roads.last_seed()
    );
    let report = compare(spec)?;
    for note in &report.notes {
        eprintln!("{note}");
    }
    create_dir(out)?;
    let mut written = Written::default();
    let path = out.join("compare.json");
    write_json(&path, &report, "compare")?;
    written.push(path);
    let path = out.join("compare.md");
    std::fs::write(&path, render::compare::markdown(&report)).map_err(|source| CliError::Io {
        path: path.clone(),
        source,
    })?;
    written.push(path);
    written.0.extend(render::compare::plots(&report, out)?);
    if spec.pareto {
        if let Some(front) = pareto(spec, &report)? {
            let path = out.join("pareto.json");
            write_json(&path, &front, "pareto")?;
            written.push(path);
            let path = out.join("pareto.png");
            render::pareto::plot(&front, &path)?;
            written.push(path);
        }
    }
    written.report();
    Ok(report)
}
