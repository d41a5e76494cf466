//! `hisrl paper`: the paper's study (`hisrl_study::paper`) — passive car, HIS, HIS + QNN (the
//! paper's method), HIS + PPO (comfort), skyhook and H2 on its bumps and a class-C road, on
//! `his-paper` and `his-classic`, beside its numbers; which claims hold; `paper.md`,
//! `paper.json`, the Figs 11–15 as PNGs, the sensitivity variants as presets.
use std::path::PathBuf;

use clap::Args;
use hisrl::render;
use hisrl::study::paper::{
    paper, PaperSpec, DEFAULT_CLASSIC_POLICY, DEFAULT_CLASSIC_PPO, DEFAULT_PAPER_POLICY,
    DEFAULT_PPO,
};
use hisrl::train::run::{train, TrainRequest};

use super::output::{create_dir, to_json, write_json, Written};
use super::train::git_commit;
use super::CliError;

/// Arguments of `hisrl paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// The HIS + PPO comfort controller: a policy file or checkpoint directory trained on
    /// HisPaper-Active-v0 (the shipped one is found from any directory).
    #[arg(long, default_value = DEFAULT_PPO)]
    policy: PathBuf,
    /// The HIS + QNN trained by the paper's method (the emulator trainer): a policy file or
    /// checkpoint directory of an env on `his-paper` with active strut forces; run on the env it
    /// pins, under each scenario.
    #[arg(long, default_value = DEFAULT_PAPER_POLICY)]
    paper_policy: PathBuf,
    /// The same for the retuned HIS: an env on `his-classic` with active strut forces.
    #[arg(long, default_value = DEFAULT_CLASSIC_POLICY)]
    classic_policy: PathBuf,
    /// The HIS + PPO controller of the `his-classic` study: any env on `his-classic` with active
    /// strut forces (run on the env it pins).
    #[arg(long, default_value = DEFAULT_CLASSIC_PPO)]
    classic_ppo: PathBuf,
    /// Train a fresh controller first (PPO, the recipe of checkpoints/ppo-his — the
    /// passive-car config on HisPaper-Active-v0 — into `--out`/train) and use it instead of
    /// `--policy`.
    #[arg(long)]
    train: bool,
    /// With `--train`: replace a previous training run in `--out`/train.
    #[arg(long, requires = "train")]
    force: bool,
    /// Output directory (created).
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// Print paper.json's object on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `hisrl paper`.
pub fn run(args: PaperArgs) -> Result<(), CliError> {
    let ppo = if args.train {
        let mut req = TrainRequest::paper_ppo(args.out.join("train"), args.force);
        req.commit = git_commit();
        train(&req)?.run_dir
    } else {
        args.policy
    };
    let report = paper(&PaperSpec {
        ppo,
        paper_policy: args.paper_policy,
        classic_policy: args.classic_policy,
        classic_ppo: args.classic_ppo,
    })?;
    create_dir(&args.out)?;
    let mut written = Written::default();
    let dir = args.out.join("variants");
    create_dir(&dir)?;
    for (i, cfg) in report.variants.iter().enumerate() {
        let path = dir.join(format!("variant_{i:02}.toml"));
        let text = toml::to_string(cfg).map_err(|e| CliError::Io {
            path: path.clone(),
            source: std::io::Error::other(e),
        })?;
        std::fs::write(&path, text).map_err(|source| CliError::Io {
            path: path.clone(),
            source,
        })?;
    }
    written.push(dir);
    let path = args.out.join("paper.json");
    write_json(&path, &report, "paper")?;
    written.push(path);
    let md = render::paper::markdown(&report);
    let path = args.out.join("paper.md");
    std::fs::write(&path, &md).map_err(|source| CliError::Io {
        path: path.clone(),
        source,
    })?;
    written.push(path);
    written.0.extend(render::paper::plots(&report, &args.out)?);
    if args.json {
        println!("{}", to_json(&report, "paper")?);
    } else {
        print!("{md}");
    }
    written.report();
    Ok(())
}
