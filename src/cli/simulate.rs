//! `hisrl simulate`: one run of a suspension (half car or full car) over a bump scenario, an
//! ISO 8608 random road or a manoeuvre, written as `trajectory.csv`, `summary.json` and PNG
//! plots.
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use hisrl::envs::env::PlantConfig;
use hisrl::envs::manoeuvre::{Manoeuvre, ManoeuvreKind};
use hisrl::envs::physics::{HalfCarModel, PhysicsMode};
use hisrl::envs::roads::{Coherence, Iso8608Class, Iso8608Config};
use hisrl::envs::scenario::{BumpRun, BumpScenario, ManoeuvreRun, RandomRoadRun, Scenario};
use hisrl::plot::{line_chart, Chart};
use hisrl::render;
use hisrl::study::simulate::{simulate, SimulateSpec, Simulated};

use super::output::{create_dir, to_json, write_csv, write_json, Written};
use super::CliError;

/// Road scenarios of `hisrl simulate`.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum ScenarioArg {
    /// Half-sine bump under both wheels.
    #[value(name = "bump-both")]
    Both,
    /// The bump under the right wheel only.
    #[value(name = "bump-right")]
    Right,
    /// The bump under the left wheel only.
    #[value(name = "bump-left")]
    Left,
    /// An ISO 8608 random road (see --class, --seed, --coherence).
    #[value(name = "road")]
    Road,
    /// Flat road, a 1 s ramp at --start-time to a steady right-hand turn of --lateral-g.
    #[value(name = "cornering")]
    Cornering,
    /// Flat road, the NHTSA fishhook (left, then right) at --lateral-g from --start-time.
    #[value(name = "fishhook")]
    Fishhook,
}

/// Physics models of `hisrl simulate`.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum PhysicsArg {
    /// Full model: lift-off, stops, cavitation, pressure-dependent compliance, friction.
    Nonlinear,
    /// Linear model about equilibrium, stepped exactly.
    Linear,
}

/// Arguments of `hisrl simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Suspension preset (passive, his-paper, his-paper-precharged, his-paper-valves,
    /// his-classic; the full cars full-car-passive, full-car-arb, full-car-his) or a .toml
    /// file; default: a policy's own (pinned), else his-paper.
    #[arg(long)]
    suspension: Option<String>,
    /// Road scenario.
    #[arg(long, value_enum)]
    scenario: ScenarioArg,
    /// Bump height [m] (negative for a dip).
    #[arg(long, default_value_t = BumpRun::default().height, allow_negative_numbers = true)]
    bump_height: f64,
    /// Bump length along the road [m].
    #[arg(long, default_value_t = BumpRun::default().length, allow_negative_numbers = true)]
    bump_length: f64,
    /// Vehicle speed [m/s] (default 15).
    #[arg(long, allow_negative_numbers = true)]
    speed: Option<f64>,
    /// Time at which the wheels reach the bump, or the manoeuvre starts [s].
    #[arg(long, default_value_t = BumpRun::default().start_time, allow_negative_numbers = true)]
    start_time: f64,
    /// Peak lateral acceleration of cornering / fishhook [g] (default 0.4 and 0.6).
    #[arg(long, allow_negative_numbers = true)]
    lateral_g: Option<f64>,
    /// Run duration [s] (default 3 for bumps, 10 for roads, 4 for cornering, 6 for fishhook).
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// ISO 8608 road class A..H (scenario `road`).
    #[arg(long, default_value = "C")]
    class: String,
    /// Road seed (scenario `road`).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Left/right track correlation: model, identical, independent (scenario `road`).
    #[arg(long, default_value = "model")]
    coherence: String,
    /// Physics model.
    #[arg(long, value_enum, default_value_t = PhysicsArg::Nonlinear)]
    physics: PhysicsArg,
    /// Controller of the active strut forces (±2 kN): uncontrolled (the suspension alone),
    /// skyhook, groundhook, lqr, h2, lqg, h2-matched, lqg-matched, h2-smooth, untrained,
    /// policy:FILE (a policy trained on an env
    /// with sensors observations).
    #[arg(long, default_value = "uncontrolled")]
    controller: String,
    /// Output directory (created); default `out/simulate/<suspension>-<scenario>`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print summary.json's object on stdout (nothing else).
    #[arg(long)]
    json: bool,
}

/// Runs `hisrl simulate`.
pub fn run(args: SimulateArgs) -> Result<(), CliError> {
    let (mode, mode_name) = match args.physics {
        PhysicsArg::Nonlinear => (PhysicsMode::Nonlinear, "nonlinear"),
        PhysicsArg::Linear => (PhysicsMode::Linear, "linear"),
    };
    let scenario = scenario_of(&args)?;
    let run = simulate(&SimulateSpec {
        suspension: args.suspension.clone(),
        physics: mode,
        scenario: scenario.clone(),
        controller: args.controller.parse()?,
    })?;
    for note in &run.notes {
        eprintln!("{note}");
    }
    let plant = &run.plant;
    let out = args.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!("out/simulate/{}-{}", plant.name(), scenario.name()))
    });
    create_dir(&out)?;
    let mut written = Written::default();
    let title = |what: &str| format!("{} — {} — {what}", plant.name(), scenario.name());
    let (trajectory, charts) = trajectory_and_charts(&run, &out, &title)?;
    written.push(trajectory);

    let summary = summary(&run, &scenario, &args.controller, mode_name)?;
    let summary_path = out.join("summary.json");
    write_json(&summary_path, &summary, "summary")?;
    written.push(summary_path);

    for (file, chart) in charts {
        let path = out.join(file);
        line_chart(&path, &chart)?;
        written.push(path);
    }

    if args.json {
        println!("{}", to_json(&summary, "summary")?);
    } else {
        print!(
            "{}",
            render::simulate::summary_text(
                &run.trajectory.metrics,
                run.plant.name(),
                &scenario,
                mode_name
            )
        );
    }
    written.report();
    Ok(())
}

/// The scenario the arguments describe (a bump, a random road or a manoeuvre).
fn scenario_of(args: &SimulateArgs) -> Result<Scenario, CliError> {
    let bump = |kind| {
        let d = BumpRun::default();
        Scenario::Bump(
            kind,
            BumpRun {
                height: args.bump_height,
                length: args.bump_length,
                speed: args.speed.unwrap_or(d.speed),
                start_time: args.start_time,
                duration: args.duration.unwrap_or(d.duration),
            },
        )
    };
    Ok(match args.scenario {
        ScenarioArg::Both => bump(BumpScenario::BumpBoth),
        ScenarioArg::Right => bump(BumpScenario::BumpRight),
        ScenarioArg::Left => bump(BumpScenario::BumpLeft),
        ScenarioArg::Road => {
            let d = RandomRoadRun::default();
            Scenario::Road(RandomRoadRun {
                road: Iso8608Config {
                    class: args.class.parse::<Iso8608Class>()?,
                    seed: args.seed,
                    coherence: args.coherence.parse::<Coherence>()?,
                    ..Iso8608Config::default()
                },
                speed: args.speed.unwrap_or(d.speed),
                duration: args.duration.unwrap_or(d.duration),
            })
        }
        ScenarioArg::Cornering | ScenarioArg::Fishhook => {
            let kind = match args.scenario {
                ScenarioArg::Cornering => ManoeuvreKind::Cornering,
                _ => ManoeuvreKind::Fishhook,
            };
            let g = args.lateral_g.unwrap_or(kind.default_peak_g());
            Scenario::Manoeuvre(ManoeuvreRun {
                manoeuvre: Manoeuvre::new(kind, g, args.start_time),
                speed: args.speed.unwrap_or(BumpRun::default().speed),
                duration: args.duration.unwrap_or(kind.default_duration()),
            })
        }
    })
}

/// A chart with its file name.
type NamedChart = (&'static str, Chart);

/// Writes `trajectory.csv` into `out` (the half car's rows with its node names, or the full
/// car's per corner); returns its path and the car's charts, titled by `title`.
fn trajectory_and_charts(
    run: &Simulated,
    out: &Path,
    title: &dyn Fn(&str) -> String,
) -> Result<(PathBuf, Vec<NamedChart>), CliError> {
    let traj = &run.trajectory;
    let path = out.join("trajectory.csv");
    let charts = match &run.plant {
        PlantConfig::Half(cfg) => {
            let node_names: Vec<String> = HalfCarModel::new(cfg)?
                .node_names()
                .iter()
                .map(|s| s.to_string())
                .collect();
            write_csv(&path, |w| {
                render::simulate::write_trajectory(w, traj, &node_names)
            })?;
            let floor = cfg
                .hydraulics
                .as_ref()
                .map(|h| h.fluid.air_release_pressure);
            render::simulate::charts(
                traj,
                &node_names,
                cfg.strut.travel_limit,
                cfg.vehicle.static_tyre_loads(),
                floor,
                title,
            )
        }
        PlantConfig::Full(car) => {
            write_csv(&path, |w| {
                render::simulate::write_full_car_trajectory(w, &run.full_rows)
            })?;
            let f0 = car.vehicle.static_tyre_loads();
            render::simulate::full_car_charts(&run.full_rows, &f0, title)
        }
    };
    Ok((path, charts))
}

/// `summary.json`'s object: what ran, the circuits' fluid content, then every metric.
fn summary(
    run: &Simulated,
    scenario: &Scenario,
    controller: &str,
    mode_name: &str,
) -> Result<serde_json::Value, CliError> {
    let traj = &run.trajectory;
    let mut summary = serde_json::Map::new();
    summary.insert("suspension".into(), run.plant.name().into());
    summary.insert("scenario".into(), scenario.name().into());
    summary.insert("controller".into(), controller.into());
    summary.insert("physics".into(), mode_name.into());
    summary.insert("speed".into(), scenario.speed().into());
    summary.insert("duration".into(), scenario.duration().into());
    if let Scenario::Road(run) = scenario {
        summary.insert("class".into(), run.road.class.letter().to_string().into());
        summary.insert("seed".into(), run.road.seed.into());
    }
    let (start, end) = &traj.circuit_contents;
    if !start.is_empty() {
        summary.insert(
            "circuit_contents_m3".into(),
            serde_json::json!({ "start": start, "end": end }),
        );
    }
    if let serde_json::Value::Object(m) =
        serde_json::to_value(&traj.metrics).map_err(|source| CliError::Json {
            what: "metrics",
            source,
        })?
    {
        summary.extend(m);
    }
    Ok(serde_json::Value::Object(summary))
}
