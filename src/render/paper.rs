//! `paper.md`, the figures in the style of the paper's Figs 11–15 and `sensitivity.png` of a
//! [`PaperReport`].
use std::path::{Path, PathBuf};

use hisrl_envs::scenario::TrajectoryRow;
use hisrl_study::paper::{
    value, Claim, PaperReport, PeakRow, Results, SensitivityRow, SuspensionStudy, CONFIGS, QNN,
};

use crate::plot::{bar_chart, line_chart, Chart, PlotError, Series};

/// The whole `paper.md`: the study on `his-paper`, the same on `his-classic`, the claims, then
/// the sensitivity section.
pub fn markdown(r: &PaperReport) -> String {
    let p = &r.his_paper;
    let mut md = report(
        &p.results,
        &p.paper_peaks,
        &p.paper_policy.display().to_string(),
        &p.policy.display().to_string(),
    );
    md.push_str(&classic_markdown(&r.his_classic));
    md.push_str(&claims_markdown(&r.claims));
    md.push_str(&sensitivity_markdown(&r.sensitivity));
    md
}

/// The peak table of one suspension's study.
fn peak_markdown(peaks: &[PeakRow]) -> String {
    let mut s = String::from(
        "| peak | paper passive / HIS / HIS+QNN [m] | ours passive / HIS / HIS+QNN / HIS+PPO / skyhook / H2 [m] | ours displacement [mm] | HIS, HIS+QNN vs passive: paper | ours | vs HIS: paper HIS+QNN / ours HIS+QNN, HIS+PPO, skyhook, H2 |\n|---|---|---|---|---|---|---|\n",
    );
    let join = |v: &[f64], f: &dyn Fn(f64) -> String| {
        v.iter().map(|x| f(*x)).collect::<Vec<_>>().join(" / ")
    };
    for r in peaks {
        s += &format!(
            "| {} | {} | {} | {} | {:+.1} % / {:+.1} % | {:+.1} % / {:+.1} % | {:+.1} % / {} |\n",
            r.label,
            join(&r.paper, &|x| format!("{x:.2}")),
            join(&r.ours_absolute, &|x| format!("{x:.3}")),
            join(&r.ours_displacement, &|x| format!("{:.1}", 1e3 * x)),
            100.0 * r.paper_change[0],
            100.0 * r.paper_change[1],
            100.0 * r.ours_change[0],
            100.0 * r.ours_change[1],
            100.0 * r.vs_his[0],
            join(&r.vs_his[1..], &|x| format!("{:+.1} %", 100.0 * x)),
        );
    }
    s
}

/// The comfort and travel table of one suspension's study.
fn comfort_markdown(results: &Results) -> String {
    let mut s = String::from("| scenario | metric |");
    for c in CONFIGS {
        s += &format!(" {c} |");
    }
    s += "\n|---|---|";
    s += &"---|".repeat(CONFIGS.len());
    s += "\n";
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
    s
}

/// The `his-classic` section of `paper.md`.
fn classic_markdown(st: &SuspensionStudy) -> String {
    format!(
        "\n## The same study on the retuned HIS (`{}`)\n\nThe paper's bumps and road on `{}` \
         (the HIS of the HIS literature: precharged, damped, with accumulators); **HIS + QNN** is \
         `{}` (the paper's method trained on this suspension), **HIS + PPO** is `{}` on the env \
         it pins (by default `checkpoints/ppo-default`, whose actuator lags), skyhook and H2 as above.\n\n{}\n{}",
        st.suspension,
        st.env,
        st.paper_policy.display(),
        st.policy.display(),
        peak_markdown(&st.paper_peaks),
        comfort_markdown(&st.results)
    )
}

/// The claims table of `paper.md`.
fn claims_markdown(claims: &[Claim]) -> String {
    let mut s = String::from(
        "\n## The paper's claims: which hold, with which controller, on which suspension\n\n\
         Claim 1 (the HIS below the passive car) and claim 2 (a controller — in the paper its \
         QNN — below the HIS) on every peak of Figs 11-15, and the guard the paper does not \
         state: the controller keeps the HIS's random-road comfort. Bumps: the paper's (10 cm, \
         15 m/s), on which no controller here was trained (some of the emulator recipe's \
         settings were chosen on them earlier, `checkpoints/README.md`); road: the first class-C test \
         road.\n\n| claim | suspension | controller | holds | evidence |\n|---|---|---|---|---|\n",
    );
    for c in claims {
        s += &format!(
            "| {} | `{}` | {} | {} | {} |\n",
            c.claim,
            c.suspension,
            c.controller,
            if c.holds { "**yes**" } else { "no" },
            c.evidence
        );
    }
    s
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
         uncontrolled; **HIS + QNN** = {QNN}: `his-paper` driven by `{paper_policy}` (trained \
         through a learned plant emulator ensemble for the bump position cost, \
         on random bumps — never the paper's — and random and flat roads); **HIS + PPO** = \
         `his-paper` driven by `{ppo}` (trained by PPO for ISO 2631 comfort); **HIS + skyhook** \
         = skyhook at its literature gain; **HIS + H2** = the H2-optimal ISO-weighted oracle at \
         matched travel (designed on random roads).\n\n"
    );
    s += &format!(
        "Passive car (`passive` preset), HIS (`his-paper`, 1 atm, no dampers, zero actuator force), HIS + QNN (`his-paper` with ±2 kN strut forces from the QNN `{paper_policy}`, trained for what the paper trained for: body and wheel positions on bumps, through a learned plant emulator, eq 21) and, beside them, HIS + PPO (the same HIS with the QNN `{ppo}`, trained by PPO for ISO 2631 comfort on random roads), on the paper's 10 cm bump at 15 m/s under both wheels and under the right wheel, and on a class-C random road (held-out seed 10⁹, 10 s). Every run starts in static equilibrium (the settled state the paper plots from t = 3 s on), the bump arrives at 0.5 s.\n\n"
    );
    s += "## Peak overshoot (the paper's Figs 11–15)\n\n";
    s += "Absolute heights are anchored: the static body and wheel heights are set so that our passive `bump-both` peaks equal the paper's 0.73 m and 0.30 m; every other absolute number is a prediction. Displacements are from static equilibrium.\n\n";
    s += &peak_markdown(peaks);
    s += "\n## Comfort (ISO 2631) and travel\n\n";
    s += &comfort_markdown(results);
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
                2 => (r.vs_his[0], r.vs_his[1]),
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
    let qnn_acc = value(results, "road-C", QNN, "rms_acc_w")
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
        "\nWhy. The paper's circuit is closed at 1 atm without dampers; with the fluid's compressibility and entrained air modelled (`docs/physics.md`), it is soft for the first millimetre of stroke and liquid-stiff after it, so the HIS car rides on a much stiffer suspension than the passive car: on the class-C road its weighted heave acceleration is {:+.0} % against the passive car, and under the one-sided bump the falling chambers cavitate ({:.1} % of the time at the pressure floor). {body_sentence} The paper does not say what its QNN actuates; here both QNNs add ±2 kN strut forces. HIS + QNN learned them for bumps' position peaks (the paper's objective, on random training bumps under either or both wheels, beside random and flat roads) and changes the HIS's random-road comfort by {:+.0} %; HIS + PPO learned them for comfort on random roads (not for bump peaks) and changes it by {:+.0} %. The paper's absolute heights depend on static heights it does not give, so only the anchored comparison and the changes are meaningful.\n",
        100.0 * his_acc,
        100.0 * cav,
        100.0 * qnn_acc,
        100.0 * ppo_acc
    );
    s += "\nPlots: `body_bump_both.png` (Fig 11), `body_bump_right.png` (Fig 12), `wheel_bump_both.png` (Fig 13), `right_wheel_bump_right.png` (Fig 14), `left_wheel_bump_right.png` (Fig 15), `body_acc_road.png` (random road); the same with the prefix `his_classic_` for the retuned HIS below.\n";
    s
}

/// The sensitivity section of `paper.md`.
pub fn sensitivity_markdown(rows: &[SensitivityRow]) -> String {
    let mut s = String::from(
        "\n## Sensitivity: under which assumptions the paper's claims hold\n\n\
         One value at a time around `his-paper` (the controller columns run the HIS + QNN of the \
         paper's method, trained on `his-paper`, unchanged on every variant); ratios < 1 are the \
         paper's direction. Peaks: Fig 11 body (bump-both), Fig 12 body (bump-right), Fig 13 \
         wheel (bump-both), Fig 14 right wheel, Fig 15 left wheel (bump-right). Presets in \
         `variants/variant_NN.toml`; plot `sensitivity.png` (x = the row number).\n\n\
         | # | variant | HIS / passive, Figs 11-15 | HIS below passive on all | HIS+QNN (the paper's method) / HIS | HIS+QNN below HIS on all | road rms_acc_w HIS / passive | cavitation |\n\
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
            f(&r.qnn_over_his),
            if r.qnn_below_his { "yes" } else { "no" },
            r.road_his_over_passive,
            100.0 * r.cavitation_frac
        ));
    }
    let holds: Vec<&str> = rows
        .iter()
        .filter(|r| r.his_below_passive)
        .map(|r| r.variant.as_str())
        .collect();
    let qnn_holds: Vec<&str> = rows
        .iter()
        .filter(|r| r.qnn_below_his)
        .map(|r| r.variant.as_str())
        .collect();
    let list = |v: &[&str]| {
        if v.is_empty() {
            "none of the variants".to_string()
        } else {
            v.join("; ")
        }
    };
    s.push_str(&format!(
        "\nHIS below passive on every peak holds for: {}.\n\nHIS + QNN (the paper's method) below \
         the HIS on every peak holds for {} of {} variants: {}.\n",
        list(&holds),
        qnn_holds.len(),
        rows.len(),
        list(&qnn_holds)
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

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use hisrl_study::paper::peak_table;

    use super::*;

    /// Results with `peaks[config] = [peak_body, peak_wheel_l, peak_wheel_r]` in both bump
    /// scenarios, and `rms_acc_w` 1 everywhere.
    fn results(peaks: [[f64; 3]; 6]) -> Results {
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
            [0.035, 0.085, 0.105],
            [0.05, 0.10, 0.12],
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
        assert!((t[0].vs_his[2] - (0.725 / 0.72 - 1.0)).abs() < 1e-12);
        // the references after it
        assert!((t[0].vs_his[3] - (0.715 / 0.72 - 1.0)).abs() < 1e-12);
        assert_eq!(
            t[1].ours_displacement,
            [0.05, 0.04, 0.03, 0.045, 0.035, 0.05]
        );
    }

    #[test]
    fn the_report_sorts_rows_by_agreement_in_direction() {
        // lower peaks with HIS and QNN, as the paper: every row agrees
        let four = [
            [0.05, 0.10, 0.12],
            [0.04, 0.09, 0.11],
            [0.03, 0.08, 0.10],
            [0.06, 0.11, 0.13],
            [0.06, 0.11, 0.13],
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

    #[test]
    fn the_sensitivity_section_lists_where_each_claim_holds() {
        let row = |variant: &str, his: bool, qnn: bool| SensitivityRow {
            variant: variant.into(),
            his_over_passive: vec![1.1; 5],
            qnn_over_his: vec![0.9; 5],
            road_his_over_passive: 1.5,
            cavitation_frac: 0.0,
            his_below_passive: his,
            qnn_below_his: qnn,
        };
        let md = sensitivity_markdown(&[row("a", false, true), row("b", false, false)]);
        assert!(md.contains("HIS below passive on every peak holds for: none of the variants."));
        assert!(
            md.contains("below the HIS on every peak holds for 1 of 2 variants: a."),
            "{md}"
        );
    }
}
