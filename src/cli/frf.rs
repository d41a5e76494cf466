//! `hisrl frf`: frequency responses of the linear model to in-phase (bounce) and anti-phase
//! (roll) road input, beside the independent impedance-method assembly: `frf.csv` and one PNG
//! per output.
use std::path::PathBuf;

use clap::Args;
use hisrl::envs::physics::{impedance_response, HalfCarModel};
use hisrl::envs::{presets, ConfigError};
use hisrl::plot::{line_chart, Chart, Series};

use super::output::{create_dir, csv_error, csv_writer, to_json, Written};
use super::CliError;

/// Arguments of `hisrl frf`.
#[derive(Debug, Args)]
pub struct FrfArgs {
    /// Suspension preset (passive, his-paper, his-paper-precharged, his-paper-valves,
    /// his-classic) or a .toml file.
    #[arg(long, default_value = "his-paper")]
    suspension: String,
    /// Output directory (created).
    #[arg(long, default_value = "out/frf")]
    out: PathBuf,
    /// Lowest frequency [Hz].
    #[arg(long, default_value_t = 0.1)]
    f_min: f64,
    /// Highest frequency [Hz].
    #[arg(long, default_value_t = 50.0)]
    f_max: f64,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 400)]
    points: usize,
    /// Print a JSON summary (peak gains and their frequencies) on stdout.
    #[arg(long)]
    json: bool,
}

const OUTPUTS: [(&str, &str, &str); 4] = [
    ("body_heave", "body heave", "|x_s / x_g| [m/m]"),
    ("roll", "roll", "|θ / x_g| [rad/m]"),
    ("wheel_left", "left wheel heave", "|x_ul / x_g| [m/m]"),
    ("wheel_right", "right wheel heave", "|x_ur / x_g| [m/m]"),
];
const EXCITATIONS: [(&str, [f64; 2]); 2] = [("in_phase", [1.0, 1.0]), ("anti_phase", [1.0, -1.0])];

#[derive(serde::Serialize)]
struct Peak {
    output: &'static str,
    excitation: &'static str,
    gain: f64,
    freq_hz: f64,
}

/// Runs `hisrl frf`.
pub fn run(args: FrfArgs) -> Result<(), CliError> {
    // the model's highest modes are below 1 kHz; 10 kHz leaves a decade above them
    if !(args.f_min > 0.0 && args.f_max > args.f_min && args.f_max <= 1e4) {
        return Err(ConfigError::OutOfRange {
            field: "--f-min/--f-max".into(),
            value: args.f_min,
            accepted: "0 < f_min < f_max <= 10 000 Hz",
        }
        .into());
    }
    if !(2..=100_000).contains(&args.points) {
        return Err(ConfigError::OutOfRange {
            field: "--points".into(),
            value: args.points as f64,
            accepted: "2 to 100 000",
        }
        .into());
    }
    let cfg = presets::suspension(&args.suspension)?;
    let lin = HalfCarModel::new(&cfg)?.linear_model();
    let ratio = (args.f_max / args.f_min).ln();
    let freqs: Vec<f64> = (0..args.points)
        .map(|i| args.f_min * (ratio * i as f64 / (args.points - 1) as f64).exp())
        .collect();
    let responses: Vec<_> = EXCITATIONS
        .iter()
        .map(|(_, e)| lin.frequency_response(&freqs, *e))
        .collect();
    let impedance: Vec<_> = EXCITATIONS
        .iter()
        .map(|(_, e)| impedance_response(&cfg, &freqs, *e))
        .collect::<Result<_, _>>()?;
    // worst |H_ss − H_imp| below 20 Hz relative to each output's peak (outputs that are zero
    // by symmetry, below 1e-9 of the excitation's largest response, skipped)
    let mut deviation: f64 = 0.0;
    for (r, z) in responses.iter().zip(&impedance) {
        let peaks: Vec<f64> = (0..4)
            .map(|o| r.iter().flatten().map(|h| h[o].norm()).fold(0.0, f64::max))
            .collect();
        let largest = peaks.iter().copied().fold(0.0, f64::max);
        for (o, &peak) in peaks.iter().enumerate() {
            if peak <= 1e-9 * largest {
                continue;
            }
            for ((f, a), b) in freqs.iter().zip(r).zip(z) {
                if let (Some(a), Some(b), true) = (a, b, *f <= 20.0) {
                    deviation = deviation.max((a[o] - b[o]).norm() / peak);
                }
            }
        }
    }

    create_dir(&args.out)?;
    let mut written = Written::default();
    let csv_path = args.out.join("frf.csv");
    let mut w = csv_writer(&csv_path)?;
    let mut header = vec!["freq_hz".to_string()];
    for (ex, _) in EXCITATIONS {
        for (name, _, _) in OUTPUTS {
            header.push(format!("{name}_{ex}_gain"));
            header.push(format!("{name}_{ex}_phase_deg"));
            header.push(format!("{name}_{ex}_gain_impedance"));
        }
    }
    w.write_record(&header).map_err(csv_error(&csv_path))?;
    for (i, f) in freqs.iter().enumerate() {
        let mut rec = vec![format!("{f}")];
        for (r, z) in responses.iter().zip(&impedance) {
            for o in 0..4 {
                match r[i] {
                    Some(h) => {
                        rec.push(format!("{}", h[o].norm()));
                        rec.push(format!("{}", h[o].arg().to_degrees()));
                    }
                    None => rec.extend(["nan".to_string(), "nan".to_string()]),
                }
                rec.push(z[i].map_or("nan".to_string(), |h| format!("{}", h[o].norm())));
            }
        }
        w.write_record(&rec).map_err(csv_error(&csv_path))?;
    }
    w.flush().map_err(|source| CliError::Io {
        path: csv_path.clone(),
        source,
    })?;
    written.push(csv_path);

    let mut peaks = Vec::new();
    for (o, (name, title, unit)) in OUTPUTS.iter().enumerate() {
        let mut series = Vec::new();
        for (e, (ex, _)) in EXCITATIONS.iter().enumerate() {
            let pts: Vec<(f64, f64)> = freqs
                .iter()
                .zip(&responses[e])
                .filter_map(|(f, h)| h.map(|h| (*f, h[o].norm())))
                .collect();
            let peak = pts
                .iter()
                .copied()
                .fold((0.0, 0.0), |a, p| if p.1 > a.1 { p } else { a });
            peaks.push(Peak {
                output: name,
                excitation: ex,
                gain: peak.1,
                freq_hz: peak.0,
            });
            series.push(Series::solid(ex.replace('_', "-"), pts));
            let imp: Vec<(f64, f64)> = freqs
                .iter()
                .zip(&impedance[e])
                .filter_map(|(f, h)| h.map(|h| (*f, h[o].norm())))
                .collect();
            series.push(Series::dashed(
                format!("{} (impedance method)", ex.replace('_', "-")),
                imp,
            ));
        }
        let path = args.out.join(format!("frf_{name}.png"));
        line_chart(
            &path,
            &Chart {
                title: format!(
                    "{}: {title} per road input (linear model; dashed: impedance method)",
                    cfg.name
                ),
                x_label: "frequency [Hz]".into(),
                y_label: unit.to_string(),
                series,
                log_x: true,
                log_y: false,
            },
        )?;
        written.push(path);
    }
    if args.json {
        println!(
            "{}",
            to_json(
                &serde_json::json!({
                    "suspension": cfg.name,
                    "peaks": peaks,
                    "impedance_deviation_below_20hz": deviation,
                }),
                "frf"
            )?
        );
    } else {
        println!("frequency response peaks of {:?}:", cfg.name);
        for p in &peaks {
            println!(
                "  {:<12} {:<11} gain {:>10.4} at {:>7.3} Hz",
                p.output, p.excitation, p.gain, p.freq_hz
            );
        }
        println!(
            "impedance method vs state-space linearisation below 20 Hz: worst deviation {:.2e} \
             of each output's peak",
            deviation
        );
    }
    written.report();
    Ok(())
}
