//! `compare.md` and the PNGs of a [`CompareReport`]: bump-right responses, the body-acceleration
//! PSD on the first road, and bars of the key metrics relative to the uncontrolled suspension.
use std::path::{Path, PathBuf};

use hisrl_envs::metrics::Metric;
use hisrl_study::compare::{CompareReport, KEY_METRICS};

/// The full car's We-weighted pitch, reported after the key metrics where it exists.
const PITCH_METRIC: Metric = Metric::RmsPitchAccW;
use hisrl_study::factory::PASSIVE_CAR;
use hisrl_study::fixed_scenarios::SCENARIOS;
use hisrl_study::stats::Stat;

use crate::plot::{bar_chart, line_chart, stacked_bar_chart, Chart, PlotError, Series};

/// `value (change [CI])` of a change, in percent.
fn percent(c: &Stat) -> String {
    format!(
        "{:+.1} % [{:+.1}, {:+.1}]",
        100.0 * c.mean,
        100.0 * c.ci95[0],
        100.0 * c.ci95[1]
    )
}

/// The seed set's name (`test`, `validation`, …).
pub fn set_name(r: &CompareReport) -> String {
    serde_json::to_value(r.roads.set)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

/// `compare.md`.
pub fn markdown(r: &CompareReport) -> String {
    let labels = &r.order;
    let mut s = format!(
        "# compare on {}\n\n{} road episodes per controller on the **{} set** (seeds {}..{}; {}).\n\
         `{}` (no active force on this env's suspension: on an HIS env the uncontrolled HIS) \
         is the reference: mean [95 % bootstrap CI]; `{PASSIVE_CAR}` is the passive car of \
         Table 1 on the same roads. Others: mean (change vs {} [paired 95 % CI]; negative = \
         lower = better for every metric here).\n\n",
        r.env,
        r.episodes,
        set_name(r),
        r.roads.first_seed,
        r.roads.last_seed,
        r.roads.legend,
        r.reference,
        r.reference,
    );
    s += &objective(r);
    s += &format!(
        "\n## Metrics\n\n| metric | {} |\n|---|{}\n",
        labels.join(" | "),
        "---|".repeat(labels.len())
    );
    // the full car's pitch beside them, where it was measured
    let pitch = r.controllers[&r.reference].contains_key(&PITCH_METRIC);
    let keys = KEY_METRICS
        .iter()
        .copied()
        .chain(pitch.then_some(PITCH_METRIC));
    for key in keys {
        s += &format!("| `{key}` |");
        for l in labels {
            let Some(st) = r.controllers[l].get(&key) else {
                s += " – |";
                continue;
            };
            s += &match r.change_vs_uncontrolled.get(l).and_then(|c| c.get(&key)) {
                Some(c) => format!(" {:.4} ({}) |", st.mean, percent(c)),
                None => format!(" {:.4} [{:.4}, {:.4}] |", st.mean, st.ci95[0], st.ci95[1]),
            };
        }
        s += "\n";
    }
    s += "| early terminations |";
    for l in labels {
        let e = &r.early_terminations[l];
        let n: usize = e.values().sum();
        let why: Vec<String> = e.iter().map(|(why, k)| format!("{k} {why}")).collect();
        s += &if n == 0 {
            format!(" 0/{} |", r.episodes)
        } else {
            format!(" {n}/{} ({}) |", r.episodes, why.join(", "))
        };
    }
    s += "\n";
    if !r.psd_ratio_above_30hz.is_empty() {
        s += &format!(
            "\nBody heave acceleration above 30 Hz on the first road (`psd_body_acc.png`): the \
             largest third-octave PSD ratio to `{}` —",
            r.reference
        );
        let parts: Vec<String> = r
            .psd_ratio_above_30hz
            .iter()
            .map(|(l, v)| format!(" {l} {v:.2}×"))
            .collect();
        s += &parts.join(",");
        s += ".\n";
    }
    let others: Vec<&String> = labels
        .iter()
        .filter(|l| r.change_vs_passive_car.contains_key(*l))
        .collect();
    if !others.is_empty() {
        s += &format!(
            "\nChange against `{PASSIVE_CAR}` on the same roads [paired 95 % CI]:\n\n| metric | {} |\n|---|{}\n",
            others.iter().map(|l| l.as_str()).collect::<Vec<_>>().join(" | "),
            "---|".repeat(others.len())
        );
        for key in &KEY_METRICS[..6] {
            s += &format!("| `{key}` |");
            for l in &others {
                s += &match r.change_vs_passive_car[*l].get(key) {
                    Some(c) => format!(" {} |", percent(c)),
                    None => " – |".into(),
                };
            }
            s += "\n";
        }
    }
    for sc in &SCENARIOS {
        let Some(table) = r.scenarios.get(sc.name) else {
            continue;
        };
        s += &format!(
            "\n## {} ({})\n\n| metric | {} |\n|---|{}\n",
            sc.name,
            sc.heading,
            labels.join(" | "),
            "---|".repeat(labels.len())
        );
        for &key in sc.metrics {
            s += &format!("| `{key}` |");
            for l in labels {
                s += &format!(" {:.4} |", table[l].get(&key).copied().unwrap_or(f64::NAN));
            }
            s += "\n";
        }
    }
    s
}

/// The cost terms of the reward, as `cost_*` metrics, with their names in reports.
pub const COST_TERMS: [(Metric, &str); 9] = [
    (Metric::CostComfort, "comfort"),
    (Metric::CostRoll, "roll"),
    (Metric::CostRollAngle, "roll angle"),
    (Metric::CostTravel, "travel"),
    (Metric::CostTyre, "tyre"),
    (Metric::CostForce, "force"),
    (Metric::CostRate, "force rate"),
    (Metric::CostChatter, "chatter"),
    (Metric::CostEarlyEnd, "early end"),
];

/// `compare.md`'s first section: each controller's return, its episode cost against the
/// uncontrolled suspension, its score against the reward's LQ optima, and the cost by term.
fn objective(r: &CompareReport) -> String {
    let labels = &r.order;
    let mut s = "## The objective\n\nThe env's reward, summed over each episode: the return \
                 (mean [95 % CI]), the episode cost (minus the return; change vs the \
                 reference [paired CI]) and the score `(C_u − C)/(C_u − C_LQ)` against the LQ \
                 optimum of the same reward on the policy's sensors (`lqg`) and on the true \
                 state (`h2 (oracle)`): 1 = level with it, above 1 = beyond it \
                 (docs/evaluation.md#the-score).\n\n"
        .to_string();
    let references: Vec<&str> = hisrl_study::score::SCORE_REFERENCES
        .iter()
        .copied()
        .filter(|l| r.score.values().any(|m| m.contains_key(*l)))
        .collect();
    s += "| controller | return | episode cost |";
    for l in &references {
        s += &format!(" score vs `{l}` |");
    }
    s += &format!("\n|---|---|---|{}\n", "---|".repeat(references.len()));
    let interval = |st: &Stat, digits: usize| {
        format!(
            "{:.*} [{:.*}, {:.*}]",
            digits, st.mean, digits, st.ci95[0], digits, st.ci95[1]
        )
    };
    for l in labels {
        s += &format!("| {l} |");
        s += &r
            .returns
            .get(l)
            .map_or(" – |".into(), |st| format!(" {} |", interval(st, 1)));
        let cost = r.controllers[l].get(&Metric::EpisodeCost);
        let change = r
            .change_vs_uncontrolled
            .get(l)
            .and_then(|c| c.get(&Metric::EpisodeCost));
        s += &match (cost, change) {
            (Some(c), Some(d)) => format!(" {:.1} ({}) |", c.mean, percent(d)),
            (Some(c), None) => format!(" {:.1} |", c.mean),
            _ => " – |".into(),
        };
        for reference in &references {
            s += &r
                .score
                .get(l)
                .and_then(|m| m.get(*reference))
                .map_or(" – |".into(), |st| format!(" {} |", interval(st, 3)));
        }
        s += "\n";
    }
    s += &format!(
        "\nThe episode cost by the reward's terms (mean per episode; `cost_terms.png`):\n\n\
         | term | {} |\n|---|{}\n",
        labels.join(" | "),
        "---|".repeat(labels.len())
    );
    for (metric, name) in COST_TERMS {
        s += &format!("| {name} |");
        for l in labels {
            s += &r.controllers[l]
                .get(&metric)
                .map_or(" – |".into(), |st| format!(" {:.1} |", st.mean));
        }
        s += "\n";
    }
    s
}

/// The PNGs into `out`; returns their paths. Needs a report run with `record`.
pub fn plots(r: &CompareReport, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    let id = &r.env;
    let labels = &r.order;
    // per step: t, body heave, roll, the right (front right) wheel, heave acceleration
    let traces: Vec<Vec<[f64; 5]>> = r.bump_right.iter().map(|rec| rec.body_trace()).collect();
    let full_car = r.bump_right.iter().any(|rec| !rec.full_rows.is_empty());
    let time_chart = |what: &str, y: &str, f: &dyn Fn(&[f64; 5]) -> f64| Chart {
        title: format!("{id} — bump-right — {what}"),
        x_label: "time [s]".into(),
        y_label: y.into(),
        series: labels
            .iter()
            .zip(&traces)
            .map(|(l, trace)| {
                Series::solid(l.clone(), trace.iter().map(|s| (s[0], f(s))).collect())
            })
            .collect(),
        log_x: false,
        log_y: false,
    };
    let (wheel, wheel_axis) = if full_car {
        ("front right wheel", "front right wheel heave x_fr [mm]")
    } else {
        ("right wheel", "right wheel heave x_ur [mm]")
    };
    let time_charts = [
        (
            "bump_right_body.png",
            time_chart("body heave", "body heave x_s [mm]", &|s| 1e3 * s[1]),
        ),
        (
            "bump_right_roll.png",
            time_chart("roll", "roll θ [deg]", &|s| s[2].to_degrees()),
        ),
        (
            "bump_right_wheel.png",
            time_chart(wheel, wheel_axis, &|s| 1e3 * s[3]),
        ),
    ];
    let recorded = traces.iter().any(|t| !t.is_empty());
    for (file, chart) in time_charts.into_iter().filter(|_| recorded) {
        let path = out.join(file);
        line_chart(&path, &chart)?;
        written.push(path);
    }
    // PSD of body acceleration on the first held-out road
    let mut series = Vec::new();
    for (l, runs) in labels.iter().zip(&r.runs) {
        let Some(trace) = runs.first.as_ref().map(|rec| rec.body_trace()) else {
            continue;
        };
        if trace.is_empty() {
            continue;
        }
        let acc: Vec<f64> = trace.iter().map(|s| s[4]).collect();
        let dt = trace.get(1).map_or(0.005, |s| s[0] - trace[0][0]);
        let (freq, pxx) = hisrl_study::spectra::psd(&acc, dt);
        series.push(Series::solid(
            l.clone(),
            freq.iter()
                .zip(&pxx)
                .filter(|(f, _)| **f >= 0.3)
                .map(|(f, p)| (*f, *p))
                .collect(),
        ));
    }
    let path = out.join("psd_body_acc.png");
    if !series.is_empty() {
        line_chart(
            &path,
            &Chart {
                title: format!(
                    "{id} — body heave acceleration PSD, held-out road {}",
                    r.roads.first_seed
                ),
                x_label: "frequency [Hz]".into(),
                y_label: "PSD of ẍ_s [(m/s²)²/Hz]".into(),
                series,
                log_x: true,
                log_y: true,
            },
        )?;
        written.push(path);
    }
    // bars: mean relative to the reference per key metric
    let keys = &KEY_METRICS[..6];
    let cats: Vec<String> = keys.iter().map(Metric::to_string).collect();
    let reference = &r.controllers[&r.reference];
    let bars: Vec<(String, Vec<f64>)> = labels
        .iter()
        .map(|l| {
            (
                l.clone(),
                keys.iter()
                    .map(|k| match (r.controllers[l].get(k), reference.get(k)) {
                        (Some(a), Some(b)) => a.mean / b.mean,
                        _ => f64::NAN,
                    })
                    .collect(),
            )
        })
        .collect();
    let path = out.join("bars.png");
    bar_chart(
        &path,
        &format!("{id}: held-out road means relative to {}", r.reference),
        &format!("mean / {} mean [–]", r.reference),
        &cats,
        &bars,
    )?;
    written.push(path);
    // the episode cost by term, one stacked bar per controller
    let layers: Vec<(String, Vec<f64>)> = COST_TERMS
        .iter()
        .map(|(metric, name)| {
            let vals = labels
                .iter()
                .map(|l| r.controllers[l].get(metric).map_or(f64::NAN, |s| s.mean))
                .collect();
            (name.to_string(), vals)
        })
        .filter(|(_, v): &(String, Vec<f64>)| v.iter().any(|x| *x > 0.0))
        .collect();
    if !layers.is_empty() {
        let path = out.join("cost_terms.png");
        stacked_bar_chart(
            &path,
            &format!("{id}: the reward's episode cost by term, held-out road means"),
            "episode cost (minus the return) [–]",
            labels,
            &layers,
        )?;
        written.push(path);
    }
    Ok(written)
}
