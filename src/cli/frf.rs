//! `hisrl frf`: frequency responses of the linear model to in-phase (bounce) and anti-phase
//! (roll) road input, beside the independent impedance-method assembly: `frf.csv` and one PNG
//! per output. On a full car the outputs are body heave, roll and pitch, and the rear wheels
//! meet the road `L / v` after the front ones.
use std::path::PathBuf;

use clap::Args;
use hisrl::envs::physics::full_car::{full_car_impedance_response, FullCarModel};
use hisrl::envs::physics::{impedance_response, HalfCarModel};
use hisrl::envs::{presets, ConfigError};
use hisrl::plot::{line_chart, Chart, Series};
use nalgebra::Complex;

use super::output::{create_dir, to_json, write_csv, Written};
use super::CliError;

/// Arguments of `hisrl frf`.
#[derive(Debug, Args)]
pub struct FrfArgs {
    /// Suspension preset: a half car (passive, his-paper, his-paper-precharged,
    /// his-paper-valves, his-classic) or a full car (full-car-passive, full-car-arb,
    /// full-car-his), or a .toml file of either.
    #[arg(long, default_value = "his-paper")]
    suspension: String,
    /// Full cars only: the speed [m/s] that delays the road under the rear wheels by L / v.
    #[arg(long, default_value_t = 15.0)]
    speed: f64,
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

/// The half car's outputs: (file stem, title, axis label).
const OUTPUTS: [(&str, &str, &str); 4] = [
    ("body_heave", "body heave", "|x_s / x_g| [m/m]"),
    ("roll", "roll", "|θ / x_g| [rad/m]"),
    ("wheel_left", "left wheel heave", "|x_ul / x_g| [m/m]"),
    ("wheel_right", "right wheel heave", "|x_ur / x_g| [m/m]"),
];
/// The full car's outputs.
const FULL_CAR_OUTPUTS: [(&str, &str, &str); 3] = [
    ("body_heave", "body heave", "|z / x_g| [m/m]"),
    ("roll", "roll", "|θ / x_g| [rad/m]"),
    ("pitch", "pitch", "|φ / x_g| [rad/m]"),
];

/// Responses per excitation, per frequency, per output (`None`: singular).
type Responses = Vec<Vec<Option<Vec<Complex<f64>>>>>;

/// A car's responses to each of [`EXCITATIONS`], both ways.
struct Computed {
    /// From the state-space linear model.
    state_space: Responses,
    /// From the impedance method.
    impedance: Responses,
    /// The preset's name.
    car: String,
    /// Its outputs: (file stem, title, axis label).
    outputs: &'static [(&'static str, &'static str, &'static str)],
}

/// Each excitation's responses as vectors.
fn vectors<const N: usize>(h: Vec<Option<[Complex<f64>; N]>>) -> Vec<Option<Vec<Complex<f64>>>> {
    h.into_iter().map(|h| h.map(|h| h.to_vec())).collect()
}

/// The responses of `name` (a half car, or a full car at `speed` [m/s]) at `freqs` [Hz].
fn compute(name: &str, freqs: &[f64], speed: f64) -> Result<Computed, CliError> {
    let (mut state_space, mut impedance) = (Vec::new(), Vec::new());
    if presets::is_full_car(name) {
        let cfg = presets::full_car(name)?;
        let lin = FullCarModel::new(&cfg)?.linear_model()?;
        let l = cfg.vehicle.wheelbase();
        for (_, e) in EXCITATIONS {
            state_space.push(vectors(lin.frequency_response(freqs, e, l, speed)));
            impedance.push(vectors(full_car_impedance_response(&cfg, freqs, e, speed)?));
        }
        return Ok(Computed {
            state_space,
            impedance,
            car: cfg.name,
            outputs: &FULL_CAR_OUTPUTS,
        });
    }
    let cfg = super::modes::half_car(name)?;
    let lin = HalfCarModel::new(&cfg)?.linear_model();
    for (_, e) in EXCITATIONS {
        state_space.push(vectors(lin.frequency_response(freqs, e)));
        impedance.push(vectors(impedance_response(&cfg, freqs, e)?));
    }
    Ok(Computed {
        state_space,
        impedance,
        car: cfg.name,
        outputs: &OUTPUTS,
    })
}

/// The two road inputs: both tracks together (bounce) and against each other (roll).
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
    if !(args.speed > 0.0 && args.speed <= 100.0) {
        return Err(ConfigError::OutOfRange {
            field: "--speed".into(),
            value: args.speed,
            accepted: "(0, 100] m/s",
        }
        .into());
    }
    let ratio = (args.f_max / args.f_min).ln();
    let freqs: Vec<f64> = (0..args.points)
        .map(|i| args.f_min * (ratio * i as f64 / (args.points - 1) as f64).exp())
        .collect();
    let Computed {
        state_space: responses,
        impedance,
        car,
        outputs,
    } = compute(&args.suspension, &freqs, args.speed)?;
    let n_out = outputs.len();
    // worst |H_ss − H_imp| below 20 Hz relative to each output's peak (outputs that are zero
    // by symmetry, below 1e-9 of the excitation's largest response, skipped)
    let mut deviation: f64 = 0.0;
    for (r, z) in responses.iter().zip(&impedance) {
        let peaks: Vec<f64> = (0..n_out)
            .map(|o| r.iter().flatten().map(|h| h[o].norm()).fold(0.0, f64::max))
            .collect();
        let largest = peaks.iter().copied().fold(0.0, f64::max);
        for (o, &peak) in peaks.iter().enumerate() {
            if peak <= 1e-9 * largest {
                continue;
            }
            for ((f, a), b) in freqs.iter().zip(r).zip(z) {
                if let (Some(a), Some(b), true) = (a.as_ref(), b.as_ref(), *f <= 20.0) {
                    deviation = deviation.max((a[o] - b[o]).norm() / peak);
                }
            }
        }
    }

    create_dir(&args.out)?;
    let mut written = Written::default();
    let csv_path = args.out.join("frf.csv");
    let mut header = vec!["freq_hz".to_string()];
    for (ex, _) in EXCITATIONS {
        for (name, _, _) in outputs {
            header.push(format!("{name}_{ex}_gain"));
            header.push(format!("{name}_{ex}_phase_deg"));
            header.push(format!("{name}_{ex}_gain_impedance"));
        }
    }
    write_csv(&csv_path, |w| {
        w.write_record(&header)?;
        for (i, f) in freqs.iter().enumerate() {
            let mut rec = vec![format!("{f}")];
            for (r, z) in responses.iter().zip(&impedance) {
                for o in 0..n_out {
                    match &r[i] {
                        Some(h) => {
                            rec.push(format!("{}", h[o].norm()));
                            rec.push(format!("{}", h[o].arg().to_degrees()));
                        }
                        None => rec.extend(["nan".to_string(), "nan".to_string()]),
                    }
                    rec.push(
                        z[i].as_ref()
                            .map_or("nan".to_string(), |h| format!("{}", h[o].norm())),
                    );
                }
            }
            w.write_record(&rec)?;
        }
        Ok(())
    })?;
    written.push(csv_path);

    let mut peaks = Vec::new();
    for (o, (name, title, unit)) in outputs.iter().enumerate() {
        let mut series = Vec::new();
        for (e, (ex, _)) in EXCITATIONS.iter().enumerate() {
            let pts: Vec<(f64, f64)> = freqs
                .iter()
                .zip(&responses[e])
                .filter_map(|(f, h)| h.as_ref().map(|h| (*f, h[o].norm())))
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
                .filter_map(|(f, h)| h.as_ref().map(|h| (*f, h[o].norm())))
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
                    "{car}: {title} per road input (linear model; dashed: impedance method)"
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
                    "suspension": car,
                    "peaks": peaks,
                    "impedance_deviation_below_20hz": deviation,
                }),
                "frf"
            )?
        );
    } else {
        println!("frequency response peaks of {car:?}:");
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
