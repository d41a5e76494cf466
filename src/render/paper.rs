//! `paper.md`, the figures in the style of the paper's Figs 11–15 and `sensitivity.png` of a
//! [`PaperReport`].
use std::path::{Path, PathBuf};

use hisrl_envs::scenario::TrajectoryRow;
use hisrl_study::paper::{value, PaperReport, PeakRow, Results, SensitivityRow, CONFIGS};

use crate::plot::{bar_chart, line_chart, Chart, PlotError, Series};

/// The whole `paper.md`: the study, then its sensitivity section.
pub fn markdown(r: &PaperReport) -> String {
    let mut md = report(
        &r.results,
        &r.paper_peaks,
        &r.paper_policy.display().to_string(),
        &r.policy.display().to_string(),
    );
    md.push_str(&sensitivity_markdown(&r.sensitivity));
    md
}

fn direction(x: f64) -> &'static str {
    if x < -0.005 {
        "lower"
    } else if x > 0.005 {
        "higher"
    } else {
        "about equal"
    }
}

/// The report (markdown) from the results and the peak table.
pub fn report(results: &Results, peaks: &[PeakRow], paper_policy: &str, ppo: &str) -> String {
    let mut s = String::from("# The paper's study, reproduced with hisrl\n\n");
    s += &format!(
        "Columns: **passive** = the passive car (Table 1), uncontrolled; **HIS** = `his-paper`, \
         uncontrolled; **HIS + QNN** = `his-paper` driven by `{paper_policy}` (the paper's \
         method: trained through a learned plant emulator for the bump position cost); **HIS + \
         PPO** = `his-paper` driven by `{ppo}` (trained by PPO for ISO 2631 comfort).\n\n"
    );
    s += &format!(
        "Passive car (`passive` preset), HIS (`his-paper`, 1 atm, no dampers, zero actuator force), HIS + QNN (`his-paper` with ±2 kN strut forces from the QNN `{paper_policy}`, trained for what the paper trained for: body and wheel positions on the bump, through a learned plant emulator, eq 21) and, beside them, HIS + PPO (the same HIS with the QNN `{ppo}`, trained by PPO for ISO 2631 comfort on random roads), on the paper's 10 cm bump at 15 m/s under both wheels and under the right wheel, and on a class-C random road (held-out seed 10⁹, 10 s). Every run starts in static equilibrium (the settled state the paper plots from t = 3 s on), the bump arrives at 0.5 s.\n\n"
    );
    s += "## Peak overshoot (the paper's Figs 11–15)\n\n";
    s += "Absolute heights are anchored: the static body and wheel heights are set so that our passive `bump-both` peaks equal the paper's 0.73 m and 0.30 m; every other absolute number is a prediction. Displacements are from static equilibrium.\n\n";
    s += "| peak | paper passive / HIS / HIS+QNN [m] | ours passive / HIS / HIS+QNN / HIS+PPO [m] | ours displacement [mm] | HIS, HIS+QNN vs passive: paper | ours | HIS+QNN vs HIS: paper / ours (HIS+PPO vs HIS) |\n|---|---|---|---|---|---|---|\n";
    for r in peaks {
        s += &format!(
            "| {} | {:.2} / {:.2} / {:.2} | {:.3} / {:.3} / {:.3} / {:.3} | {:.1} / {:.1} / {:.1} / {:.1} | {:+.1} % / {:+.1} % | {:+.1} % / {:+.1} % | {:+.1} % / {:+.1} % ({:+.1} %) |\n",
            r.label,
            r.paper[0], r.paper[1], r.paper[2],
            r.ours_absolute[0], r.ours_absolute[1], r.ours_absolute[2], r.ours_absolute[3],
            1e3 * r.ours_displacement[0], 1e3 * r.ours_displacement[1], 1e3 * r.ours_displacement[2], 1e3 * r.ours_displacement[3],
            100.0 * r.paper_change[0], 100.0 * r.paper_change[1],
            100.0 * r.ours_change[0], 100.0 * r.ours_change[1],
            100.0 * r.qnn_vs_his[0], 100.0 * r.qnn_vs_his[1], 100.0 * r.qnn_vs_his[2],
        );
    }
    s += "\n## Comfort (ISO 2631) and travel\n\n| scenario | metric | passive | HIS | HIS + QNN | HIS + PPO |\n|---|---|---|---|---|---|\n";
    for scenario in ["bump-both", "bump-right", "road-C"] {
        for metric in [
            "rms_acc_w",
            "vdv_w",
            "rms_roll_acc_w",
            "max_travel",
            "contact_loss_frac",
            "cavitation_frac",
        ] {
            s += &format!("| {scenario} | `{metric}` |");
            for c in CONFIGS {
                s += &format!(" {:.4} |", value(results, scenario, c, metric));
            }
            s += "\n";
        }
    }
    s += "\n## Where we agree with the paper, and where not\n\n";
    let mut agree = Vec::new();
    let mut differ = Vec::new();
    for r in peaks {
        for (k, what) in [
            (0, "HIS vs passive"),
            (1, "HIS + QNN vs passive"),
            (2, "HIS + QNN vs HIS"),
        ] {
            let (p, o) = match k {
                2 => (r.qnn_vs_his[0], r.qnn_vs_his[1]),
                _ => (r.paper_change[k], r.ours_change[k]),
            };
            let line = format!(
                "{}, {what}: paper {} ({:+.1} %), ours {} ({:+.1} %)",
                r.label,
                direction(p),
                100.0 * p,
                direction(o),
                100.0 * o
            );
            if direction(p) == direction(o) {
                agree.push(line);
            } else {
                differ.push(line);
            }
        }
    }
    s += "Agree in direction:\n\n";
    for l in &agree {
        s += &format!("- {l}\n");
    }
    if agree.is_empty() {
        s += "- none\n";
    }
    s += "\nDiffer:\n\n";
    for l in &differ {
        s += &format!("- {l}\n");
    }
    if differ.is_empty() {
        s += "- none\n";
    }
    let his_acc = value(results, "road-C", "HIS", "rms_acc_w")
        / value(results, "road-C", "passive", "rms_acc_w")
        - 1.0;
    let ppo_acc = value(results, "road-C", "HIS + PPO", "rms_acc_w")
        / value(results, "road-C", "HIS", "rms_acc_w")
        - 1.0;
    let qnn_acc = value(results, "road-C", "HIS + QNN", "rms_acc_w")
        / value(results, "road-C", "HIS", "rms_acc_w")
        - 1.0;
    let cav = value(results, "bump-right", "HIS", "cavitation_frac");
    let body_higher = peaks
        .iter()
        .filter(|r| r.label.starts_with("body"))
        .all(|r| r.ours_change[0] > 0.0);
    let body_sentence = if body_higher {
        "A stiff suspension transmits the bump to the body, so the HIS body peaks come out higher than the passive car's, where the paper has them lower."
    } else {
        "Even so the HIS body peaks come out below the passive car's, as in the paper."
    };
    s += &format!(
        "\nWhy. The paper's circuit is closed at 1 atm without dampers; with the fluid's compressibility and entrained air modelled (`docs/physics.md`), it is soft for the first millimetre of stroke and liquid-stiff after it, so the HIS car rides on a much stiffer suspension than the passive car: on the class-C road its weighted heave acceleration is {:+.0} % against the passive car, and under the one-sided bump the falling chambers cavitate ({:.1} % of the time at the pressure floor). {body_sentence} The paper does not say what its QNN actuates; here both QNNs add ±2 kN strut forces. HIS + QNN learned them for the bump's position peaks (the paper's objective, under the right wheel only) and changes the HIS's random-road comfort by {:+.0} %; HIS + PPO learned them for comfort on random roads (not for bump peaks) and changes it by {:+.0} %. The paper's absolute heights depend on static heights it does not give, so only the anchored comparison and the changes are meaningful.\n",
        100.0 * his_acc,
        100.0 * cav,
        100.0 * qnn_acc,
        100.0 * ppo_acc
    );
    s += "\nPlots: `body_bump_both.png` (Fig 11), `body_bump_right.png` (Fig 12), `wheel_bump_both.png` (Fig 13), `right_wheel_bump_right.png` (Fig 14), `left_wheel_bump_right.png` (Fig 15), `body_acc_road.png` (random road).\n";
    s
}

/// The sensitivity section of `paper.md`.
pub fn sensitivity_markdown(rows: &[SensitivityRow]) -> String {
    let mut s = String::from(
        "\n## Sensitivity: under which assumptions the paper's claims hold\n\n\
         One value at a time around `his-paper` (the controller columns run the HIS + PPO comfort \
         policy unchanged on every variant, not the paper's QNN); ratios < 1 are the \
         paper's direction. Peaks: Fig 11 body (bump-both), Fig 12 body (bump-right), Fig 13 \
         wheel (bump-both), Fig 14 right wheel, Fig 15 left wheel (bump-right). Presets in \
         `variants/variant_NN.toml`; plot `sensitivity.png` (x = the row number).\n\n\
         | # | variant | HIS / passive, Figs 11-15 | HIS below passive on all | HIS+PPO / HIS | HIS+PPO below HIS on all | road rms_acc_w HIS / passive | cavitation |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    let f = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for (i, r) in rows.iter().enumerate() {
        s.push_str(&format!(
            "| {i} | {} | {} | {} | {} | {} | {:.2} | {:.1} % |\n",
            r.variant,
            f(&r.his_over_passive),
            if r.his_below_passive { "yes" } else { "no" },
            f(&r.ppo_over_his),
            if r.ppo_below_his { "yes" } else { "no" },
            r.road_his_over_passive,
            100.0 * r.cavitation_frac
        ));
    }
    let holds: Vec<&str> = rows
        .iter()
        .filter(|r| r.his_below_passive)
        .map(|r| r.variant.as_str())
        .collect();
    s.push_str(&format!(
        "\nHIS below passive on every peak holds for: {}.\n",
        if holds.is_empty() {
            "none of the variants".to_string()
        } else {
            holds.join("; ")
        }
    ));
    s
}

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
        |r| r.signals.acc_body,
    ),
];

/// The PNGs into `out` (the figures, `sensitivity.png`); returns their paths.
pub fn plots(r: &PaperReport, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    for (png, scenario, title, y, pick) in FIGURES {
        let series = CONFIGS
            .iter()
            .zip(&r.records[scenario])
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
        let path = out.join(png);
        line_chart(
            &path,
            &Chart {
                title: title.into(),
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

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use hisrl_study::paper::peak_table;

    use super::*;

    /// Results with `peaks[config] = [peak_body, peak_wheel_l, peak_wheel_r]` in both bump
    /// scenarios, and `rms_acc_w` 1 everywhere.
    fn results(peaks: [[f64; 3]; 4]) -> Results {
        let mut r: Results = BTreeMap::new();
        for s in ["bump-both", "bump-right", "road-C"] {
            for (c, p) in CONFIGS.iter().zip(peaks) {
                let m = r
                    .entry(s.into())
                    .or_default()
                    .entry((*c).into())
                    .or_default();
                m.insert("peak_body".into(), p[0]);
                m.insert("peak_wheel_l".into(), p[1]);
                m.insert("peak_wheel_r".into(), p[2]);
                m.insert("rms_acc_w".into(), 1.0);
            }
        }
        r
    }

    #[test]
    fn absolute_heights_are_anchored_on_the_passive_bump_both_peaks() {
        let t = peak_table(&results([
            [0.05, 0.10, 0.12],
            [0.04, 0.09, 0.11],
            [0.03, 0.08, 0.10],
            [0.045, 0.095, 0.115],
        ]));
        assert_eq!(t.len(), 5);
        // body anchor 0.73 − 0.05, wheel anchor 0.30 − 0.12
        assert!((t[0].ours_absolute[0] - 0.73).abs() < 1e-12);
        assert!((t[0].ours_absolute[1] - 0.72).abs() < 1e-12);
        assert!((t[2].ours_absolute[0] - 0.30).abs() < 1e-12);
        assert!(
            (t[4].ours_absolute[2] - (0.18 + 0.08)).abs() < 1e-12,
            "left wheel row"
        );
        // changes vs passive: HIS first, then HIS + QNN, then HIS + PPO
        assert!((t[0].ours_change[0] - (0.72 / 0.73 - 1.0)).abs() < 1e-12);
        assert!((t[0].ours_change[1] - (0.71 / 0.73 - 1.0)).abs() < 1e-12);
        assert!((t[0].ours_change[2] - (0.725 / 0.73 - 1.0)).abs() < 1e-12);
        assert!((t[0].paper_change[0] - (0.70 / 0.73 - 1.0)).abs() < 1e-12);
        // HIS + PPO against the HIS
        assert!((t[0].qnn_vs_his[2] - (0.725 / 0.72 - 1.0)).abs() < 1e-12);
        assert_eq!(t[1].ours_displacement, [0.05, 0.04, 0.03, 0.045]);
    }

    #[test]
    fn the_report_sorts_rows_by_agreement_in_direction() {
        // lower peaks with HIS and QNN, as the paper: every row agrees
        let four = [
            [0.05, 0.10, 0.12],
            [0.04, 0.09, 0.11],
            [0.03, 0.08, 0.10],
            [0.06, 0.11, 0.13],
        ];
        let md = report(&results(four), &peak_table(&results(four)), "p", "q");
        let differ = md.split("Differ:").nth(1).unwrap();
        assert!(differ.trim_start().starts_with("- none"), "{md}");
        // higher HIS peaks than passive: the HIS rows differ
        let r = results([
            [0.05, 0.10, 0.12],
            [0.08, 0.15, 0.16],
            [0.03, 0.08, 0.10],
            [0.03, 0.08, 0.10],
        ]);
        let md = report(&r, &peak_table(&r), "p", "q");
        let differ = md.split("Differ:").nth(1).unwrap();
        assert!(differ.contains("HIS vs passive: paper lower"), "{md}");
        assert!(md.contains("| body, right wheel (Fig 12) | 0.70 / 0.67 / 0.66 |"));
        // the columns name the policies that fill them
        assert!(
            md.contains("driven by `p`") && md.contains("driven by `q`"),
            "{md}"
        );
    }
}
