//! `hisrl full-car`: one scenario (the diagonal articulation course, a bump, a turn, the
//! fishhook, a stop) on each full car — the passive car, the bar car and the HIS by default:
//! a CSV per car, summary.json, and PNGs of the lightest tyre's load, the roll and the pitch.
use std::path::PathBuf;

use clap::Args;
use hisrl::envs::physics::full_car::{
    FullCarModel, FullCarRun, FullCarScenario, FullCarSimulator, RunSummary,
};
use hisrl::envs::presets;
use hisrl::plot::{line_chart, Chart, Series};
use serde::Serialize;

use super::output::{create_dir, to_json, write_csv, write_json, Written};
use super::CliError;

/// Control step of the runs [s], the envs' 5 ms.
const CONTROL_DT: f64 = 0.005;

/// Arguments of `hisrl full-car`.
#[derive(Debug, Args)]
pub struct FullCarArgs {
    /// Scenario: road (20 s of class C at 15 m/s), articulation (15 cm diagonal plateaus at
    /// 1 m/s), bump-left, bump-both (8 cm at 10 m/s), cornering (0.4 g), fishhook (0.6 g),
    /// braking (0.5 g).
    #[arg(long, default_value = "articulation")]
    scenario: String,
    /// Full cars to run (presets or .toml files), comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "full-car-passive,full-car-arb,full-car-his"
    )]
    suspension: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "out/full-car")]
    out: PathBuf,
    /// Print summary.json on stdout instead of the table.
    #[arg(long)]
    json: bool,
}

/// One car's run, summarised.
#[derive(Serialize)]
struct CarSummary {
    suspension: String,
    /// Its peaks and ride figures.
    #[serde(flatten)]
    run: RunSummary,
}

#[derive(Serialize)]
struct Report<'a> {
    scenario: &'a str,
    control_dt: f64,
    cars: Vec<CarSummary>,
}

fn run_car(name: &str, scenario: FullCarScenario) -> Result<FullCarRun, CliError> {
    let cfg = presets::full_car(name)?;
    let mut sim = FullCarSimulator::new(FullCarModel::new(&cfg)?, CONTROL_DT)?;
    Ok(scenario.run(&mut sim)?)
}

fn write_trace(path: &std::path::Path, run: &FullCarRun) -> Result<(), CliError> {
    write_csv(path, |w| {
        let mut header = vec!["t".to_string(), "roll_rad".into(), "pitch_rad".into()];
        for what in ["road", "travel", "tyre_load"] {
            header.extend(["fl", "fr", "rl", "rr"].map(|c| format!("{what}_{c}")));
        }
        header.push("acc_heave".into());
        w.write_record(&header)?;
        for (t, s) in &run.rows {
            let mut row = vec![*t, s.roll, s.pitch];
            row.extend(s.road);
            row.extend(s.travel);
            row.extend(s.tyre_load);
            row.push(s.acc_heave);
            w.write_record(row.iter().map(|v| format!("{v:.6e}")))?;
        }
        Ok(())
    })
}

/// Runs `hisrl full-car`.
pub fn run(args: FullCarArgs) -> Result<(), CliError> {
    let scenario = FullCarScenario::from_name(&args.scenario)?;
    create_dir(&args.out)?;
    let mut written = Written::default();
    let mut cars = Vec::new();
    let (mut lightest, mut roll, mut pitch) = (Vec::new(), Vec::new(), Vec::new());
    for name in &args.suspension {
        let run = run_car(name, scenario)?;
        let path = args.out.join(format!("{}.csv", stem(name)));
        write_trace(&path, &run)?;
        written.push(path);
        let series =
            |f: &dyn Fn(usize) -> f64| (0..run.rows.len()).map(|k| (run.rows[k].0, f(k))).collect();
        lightest.push(Series::solid(
            name.as_str(),
            series(&|k| run.lightest_tyre_ratio(k)),
        ));
        roll.push(Series::solid(
            name.as_str(),
            series(&|k| run.rows[k].1.roll.to_degrees()),
        ));
        pitch.push(Series::solid(
            name.as_str(),
            series(&|k| run.rows[k].1.pitch.to_degrees()),
        ));
        cars.push(CarSummary {
            suspension: name.to_string(),
            run: run.summary(),
        });
    }
    let title = scenario.name();
    for (file, chart_title, y_label, series) in [
        (
            "lightest_tyre.png",
            "lightest tyre's load",
            "tyre load / static load [-] (0: off the road)",
            lightest,
        ),
        ("roll.png", "body roll", "roll, + right side up [deg]", roll),
        ("pitch.png", "body pitch", "pitch, + nose up [deg]", pitch),
    ] {
        let path = args.out.join(file);
        line_chart(
            &path,
            &Chart {
                title: format!("{title}: {chart_title}"),
                x_label: "time [s]".into(),
                y_label: y_label.into(),
                series,
                log_x: false,
                log_y: false,
            },
        )?;
        written.push(path);
    }
    let report = Report {
        scenario: scenario.name(),
        control_dt: CONTROL_DT,
        cars,
    };
    let path = args.out.join("summary.json");
    write_json(&path, &report, "full-car summary")?;
    written.push(path);
    if args.json {
        println!("{}", to_json(&report, "full-car summary")?);
    } else {
        println!("{} on the full cars:", scenario.name());
        println!(
            "  {:<18} {:>23} {:>6} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10}",
            "suspension",
            "min tyre load / static",
            "lifted",
            "roll °",
            "pitch °",
            "travel mm",
            "acc_w m/s²",
            "roll_w",
            "pitch_w"
        );
        for CarSummary { suspension, run: c } in &report.cars {
            let m = c.min_tyre_load_ratio;
            println!(
                "  {:<18} {:>5.2} {:>5.2} {:>5.2} {:>5.2} {:>6} {:>9.2} {:>9.2} {:>9.1} \
                 {:>10.3} {:>10.3} {:>10.3}",
                suspension,
                m[0],
                m[1],
                m[2],
                m[3],
                c.wheel_lifted,
                c.peak_roll_deg,
                c.peak_pitch_deg,
                c.peak_travel_mm,
                c.ride.rms_acc_w,
                c.ride.rms_roll_acc_w,
                c.ride.rms_pitch_acc_w,
            );
        }
        println!(
            "  (peaks over the run; acc_w, roll_w, pitch_w: RMS of the ISO 2631 Wk / We \
             weighted heave, roll and pitch accelerations)"
        );
    }
    written.report();
    Ok(())
}

/// A file stem for a preset name or a .toml path.
fn stem(name: &str) -> String {
    std::path::Path::new(name)
        .file_stem()
        .map_or_else(|| name.to_string(), |s| s.to_string_lossy().into_owned())
}
