//! The PNGs of a [`PaperReport`]: the figures in the style of the paper's Figs 11–15 for both
//! suspensions, and `sensitivity.png`.
use std::path::{Path, PathBuf};

use hisrl_envs::scenario::TrajectoryRow;
use hisrl_study::paper::{PaperReport, CONFIGS};

use crate::plot::{bar_chart, line_chart, Chart, PlotError, Series};

/// A picker of one signal of a recorded row.
type Pick = fn(&TrajectoryRow) -> f64;

/// The figures: (file, scenario, title, y label, signal).
const FIGURES: [(&str, &str, &str, &str, Pick); 6] = [
    (
        "body_bump_both.png",
        "bump-both",
        "body heave, both wheels over the bump (Fig 11)",
        "body heave x_s [mm]",
        |r| 1e3 * r.heave[0],
    ),
    (
        "body_bump_right.png",
        "bump-right",
        "body heave, right wheel over the bump (Fig 12)",
        "body heave x_s [mm]",
        |r| 1e3 * r.heave[0],
    ),
    (
        "wheel_bump_both.png",
        "bump-both",
        "wheel heave, both wheels over the bump (Fig 13)",
        "wheel heave x_ur [mm]",
        |r| 1e3 * r.heave[3],
    ),
    (
        "right_wheel_bump_right.png",
        "bump-right",
        "right wheel, right wheel over the bump (Fig 14)",
        "right wheel heave x_ur [mm]",
        |r| 1e3 * r.heave[3],
    ),
    (
        "left_wheel_bump_right.png",
        "bump-right",
        "left wheel, right wheel over the bump (Fig 15)",
        "left wheel heave x_ul [mm]",
        |r| 1e3 * r.heave[2],
    ),
    (
        "body_acc_road.png",
        "road-C",
        "body heave acceleration, class-C road at 15 m/s",
        "body acceleration ẍ_s [m/s²]",
        |r| r.signals.acc_heave,
    ),
];

/// The PNGs into `out` (the figures, `sensitivity.png`); returns their paths.
pub fn plots(r: &PaperReport, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    let studies = [(&r.his_paper, ""), (&r.his_classic, "his_classic_")];
    for ((study, prefix), (png, scenario, title, y, pick)) in studies
        .into_iter()
        .flat_map(|s| FIGURES.into_iter().map(move |f| (s, f)))
    {
        let series = CONFIGS
            .iter()
            .zip(&study.records[scenario])
            .enumerate()
            .map(|(i, (c, rec))| {
                let pts: Vec<(f64, f64)> = rec
                    .rows
                    .iter()
                    .filter(|row| scenario != "road-C" || row.t <= 3.0)
                    .map(|row| (row.t, pick(row)))
                    .collect();
                if i == 1 {
                    Series::dashed((*c).to_string(), pts)
                } else {
                    Series::solid((*c).to_string(), pts)
                }
            })
            .collect();
        let path = out.join(format!("{prefix}{png}"));
        line_chart(
            &path,
            &Chart {
                title: format!("{}: {title}", study.suspension),
                x_label: "time [s]".into(),
                y_label: y.into(),
                series,
                log_x: false,
                log_y: false,
            },
        )?;
        written.push(path);
    }
    let rows = &r.sensitivity;
    let categories: Vec<String> = (0..rows.len()).map(|i| format!("{i}")).collect();
    let path = out.join("sensitivity.png");
    bar_chart(
        &path,
        "HIS over passive: class-C rms_acc_w and mean Fig 11-15 peak (variants: sensitivity table)",
        "ratio to the passive car [-]",
        &categories,
        &[
            (
                "road rms_acc_w".into(),
                rows.iter().map(|r| r.road_his_over_passive).collect(),
            ),
            (
                "mean peak Figs 11-15".into(),
                rows.iter()
                    .map(|r| {
                        r.his_over_passive.iter().sum::<f64>() / r.his_over_passive.len() as f64
                    })
                    .collect(),
            ),
        ],
    )?;
    written.push(path);
    Ok(written)
}
