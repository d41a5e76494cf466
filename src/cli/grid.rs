//! `hisrl grid`: the robustness grid (`hisrl_study::grid`): every controller, designed at
//! nominal, over speed × class and one-at-a-time off-nominal plants; `grid.json`, `grid.md` and
//! the heat maps.
use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;
use hisrl::envs::roads::Iso8608Class;
use hisrl::envs::ConfigError;
use hisrl::render;
use hisrl::study::factory::ControllerName;
use hisrl::study::grid::{
    default_controllers, grid, perturbations_named, GridSpec, DEFAULT_GRID_EPISODES,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::output::{create_dir, to_json, write_json, Written};
use super::CliError;

/// Arguments of `hisrl grid`.
#[derive(Debug, Args)]
pub struct GridArgs {
    /// Environment id (see `hisrl envs`); with `--policy`, the policy's own env id, or left out
    /// (every controller then runs on the env pinned in the first policy). Default:
    /// `HisPaper-Active-v0`.
    #[arg(long)]
    env: Option<String>,
    /// A frozen policy file or checkpoint directory (repeatable); reported as
    /// `policy:<file stem>`.
    #[arg(long)]
    policy: Vec<PathBuf>,
    /// Baselines, comma separated (`uncontrolled` is always included). Default: every
    /// controller name (uncontrolled, passive-car, skyhook, groundhook, lqr, h2, lqg,
    /// h2-matched, lqg-matched, h2-smooth, untrained).
    #[arg(long)]
    controllers: Option<String>,
    /// Test roads per cell (the same road seeds in every cell).
    #[arg(long, default_value_t = DEFAULT_GRID_EPISODES)]
    episodes: usize,
    /// Speed axis [m/s], comma separated.
    #[arg(long, default_value = "5,10,15,20,30")]
    speeds: String,
    /// ISO 8608 class axis, comma separated.
    #[arg(long, default_value = "A,B,C,D")]
    classes: String,
    /// One-at-a-time perturbations around class C at 15 m/s, comma separated: payload,
    /// fluid-cold, fluid-hot, lag-8ms, lag-20ms, noise; all; none.
    #[arg(long, default_value = "all")]
    perturbations: String,
    /// Worker threads (default: one per core; the results do not depend on it).
    #[arg(long)]
    threads: Option<usize>,
    /// Output directory (created).
    #[arg(long, default_value = "out/grid")]
    out: PathBuf,
    /// Print grid.json's object on stdout.
    #[arg(long)]
    json: bool,
}

/// A comma-separated list, each entry parsed; `field` names the flag in errors.
fn list<T: std::str::FromStr>(text: &str, field: &str) -> Result<Vec<T>, ConfigError> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse().map_err(|_| ConfigError::UnknownName {
                field: field.into(),
                value: s.into(),
                accepted: match field {
                    "--speeds" => "numbers in (0, 60] m/s, comma separated".into(),
                    _ => "ISO 8608 classes A–H, comma separated".into(),
                },
            })
        })
        .collect()
}

/// Runs `hisrl grid`.
pub fn run(args: GridArgs) -> Result<(), CliError> {
    let mut controllers = match &args.controllers {
        Some(l) => ControllerName::parse_list(l)?,
        None => default_controllers()?,
    };
    controllers.extend(args.policy.iter().cloned().map(ControllerName::Policy));
    let mut spec = GridSpec::full(args.env, controllers, args.episodes)?;
    spec.speeds = list(&args.speeds, "--speeds")?;
    spec.classes = list::<Iso8608Class>(&args.classes, "--classes")?;
    spec.perturbations = perturbations_named(&args.perturbations)?;
    spec.threads = args.threads;
    eprintln!(
        "grid: {} speeds × {} classes and {} perturbations, {} test roads per cell, seeds {}..{}",
        spec.speeds.len(),
        spec.classes.len(),
        spec.perturbations.len(),
        spec.roads.episodes(),
        spec.roads.first_seed(),
        spec.roads.last_seed()
    );
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
        let style =
            ProgressStyle::with_template("{bar:30} {pos}/{len} controller cells  ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        bar
    });
    let progress = |done: usize, total: usize| match &bar {
        Some(bar) => {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        }
        // plain lines off a terminal, about every tenth
        None if done == total || done.is_multiple_of(total.div_ceil(10).max(1)) => {
            eprintln!("{done}/{total} controller cells");
        }
        None => {}
    };
    let started = std::time::Instant::now();
    let report = grid(&spec, &progress);
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let report = report?;
    eprintln!("grid ran in {:.0} s", started.elapsed().as_secs_f64());
    for note in &report.notes {
        eprintln!("{note}");
    }
    create_dir(&args.out)?;
    let mut written = Written::default();
    let path = args.out.join("grid.json");
    write_json(&path, &report, "grid")?;
    written.push(path);
    let path = args.out.join("grid.md");
    std::fs::write(&path, render::grid::markdown(&report)).map_err(|source| CliError::Io {
        path: path.clone(),
        source,
    })?;
    written.push(path);
    written.0.extend(render::grid::plots(&report, &args.out)?);
    if args.json {
        println!("{}", to_json(&report, "grid")?);
    } else {
        print!("{}", render::grid::markdown(&report));
    }
    written.report();
    Ok(())
}
