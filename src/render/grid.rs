//! `grid.md` and the heat maps of a [`GridReport`]: per controller, its change in `rms_acc_w`
//! against the uncontrolled suspension over speed × class; and one map of the one-at-a-time
//! perturbations (rows) by controller (columns).
use std::path::{Path, PathBuf};

use hisrl_envs::metrics::Metric;
use hisrl_study::grid::{GridCell, GridReport};
use hisrl_study::stats::Stat;

use crate::plot::{heat_map, HeatMap, PlotError};

/// The metric the heat maps show.
const MAP_METRIC: Metric = Metric::RmsAccW;

/// The metrics of `grid.md`'s one-at-a-time tables.
const TABLE_METRICS: [Metric; 4] = [
    Metric::RmsAccW,
    Metric::RmsTravelL,
    Metric::RmsTravelR,
    Metric::RmsTyreDyn,
];

/// The label of a cell's row in the one-at-a-time map and tables.
fn row_name(r: &GridReport, c: &GridCell) -> String {
    c.perturbation
        .clone()
        .unwrap_or_else(|| format!("nominal ({:?}, {} m/s)", r.nominal.class, r.nominal.speed))
}

/// The nominal cell, then one per perturbation.
fn one_at_a_time(r: &GridReport) -> Vec<&GridCell> {
    let mut cells: Vec<&GridCell> = r
        .cell(r.nominal.class, r.nominal.speed)
        .into_iter()
        .collect();
    cells.extend(r.perturbations.iter().filter_map(|p| r.perturbed(&p.name)));
    cells
}

/// The controllers with a change (every label but the reference).
fn compared(r: &GridReport) -> &[String] {
    &r.order[1..]
}

fn change<'a>(c: &'a GridCell, label: &str, metric: Metric) -> Option<&'a Stat> {
    c.change_vs_uncontrolled.get(label)?.get(&metric)
}

/// `−38.6 %` and, on a second line, the paired CI.
fn cell_text(s: Option<&Stat>) -> String {
    s.map_or("–".into(), |s| {
        format!(
            "{:+.1} %\n[{:+.1}, {:+.1}]",
            100.0 * s.mean,
            100.0 * s.ci95[0],
            100.0 * s.ci95[1]
        )
    })
}

/// A file-name part for a controller label (`lqr (oracle)` → `lqr-oracle`).
fn file_part(label: &str) -> String {
    let s: String = label
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    s.split('-')
        .filter(|p| !p.is_empty())
        .collect::<Vec<_>>()
        .join("-")
}

/// One colour scale for every map: the largest |change| rounded up to 10 %, within 10–100 %
/// (changes beyond saturate).
fn limit<'a>(changes: impl Iterator<Item = &'a Stat>) -> f64 {
    let m = changes.map(|s| s.mean.abs()).fold(0.0f64, f64::max);
    ((m / 0.1).ceil() * 0.1).clamp(0.1, 1.0)
}

/// The heat maps; returns the files written.
pub fn plots(r: &GridReport, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    let grid_cells: Vec<&GridCell> = r
        .cells
        .iter()
        .filter(|c| c.perturbation.is_none())
        .collect();
    let lim = limit(
        grid_cells
            .iter()
            .flat_map(|c| c.change_vs_uncontrolled.values())
            .filter_map(|m| m.get(&MAP_METRIC)),
    );
    let scale_label = "change [%]".to_string();
    for label in compared(r) {
        let mut values = Vec::new();
        let mut text = Vec::new();
        for class in &r.classes {
            let row: Vec<Option<&Stat>> = r
                .speeds
                .iter()
                .map(|&v| r.cell(*class, v).and_then(|c| change(c, label, MAP_METRIC)))
                .collect();
            values.push(row.iter().map(|s| s.map(|s| s.mean)).collect());
            text.push(row.iter().map(|s| cell_text(*s)).collect());
        }
        let map = HeatMap {
            title: format!(
                "{}: {label} — change in {MAP_METRIC} vs uncontrolled ({} test roads per cell)",
                r.env, r.episodes
            ),
            rows: r.classes.iter().map(|c| format!("class {c:?}")).collect(),
            columns: r.speeds.iter().map(|v| format!("{v} m/s")).collect(),
            row_label: "ISO 8608 class".into(),
            column_label: "speed".into(),
            values,
            text,
            scale_label: scale_label.clone(),
            limit: lim,
            tick_scale: 100.0,
        };
        let path = out.join(format!("grid_{}.png", file_part(label)));
        heat_map(&path, &map)?;
        written.push(path);
    }
    let cells = one_at_a_time(r);
    // nothing to map when every controller but the reference was skipped
    if cells.len() > 1 && !compared(r).is_empty() {
        let lim = limit(
            cells
                .iter()
                .flat_map(|c| c.change_vs_uncontrolled.values())
                .filter_map(|m| m.get(&MAP_METRIC)),
        );
        let map = HeatMap {
            title: format!(
                "{}: one at a time around nominal — change in {MAP_METRIC} vs that cell's \
                 uncontrolled ({} test roads)",
                r.env, r.episodes
            ),
            rows: cells.iter().map(|c| row_name(r, c)).collect(),
            columns: compared(r).to_vec(),
            row_label: "plant".into(),
            column_label: "controller (designed at nominal)".into(),
            values: cells
                .iter()
                .map(|c| {
                    compared(r)
                        .iter()
                        .map(|l| change(c, l, MAP_METRIC).map(|s| s.mean))
                        .collect()
                })
                .collect(),
            text: cells
                .iter()
                .map(|c| {
                    compared(r)
                        .iter()
                        .map(|l| cell_text(change(c, l, MAP_METRIC)))
                        .collect()
                })
                .collect(),
            scale_label,
            limit: lim,
            tick_scale: 100.0,
        };
        let path = out.join("grid_one_at_a_time.png");
        heat_map(&path, &map)?;
        written.push(path);
    }
    if let Some(path) = score_map(r, out)? {
        written.push(path);
    }
    Ok(written)
}

/// The score of every controller against `lqg` in every cell (`grid_score.png`, coloured by
/// `score − 1`), `None` when no cell has one.
fn score_map(r: &GridReport, out: &Path) -> Result<Option<PathBuf>, PlotError> {
    let reference = hisrl_study::score::SCORE_REFERENCES[0];
    let score = |c: &GridCell, l: &str| c.score.get(l).and_then(|m| m.get(reference)).copied();
    let columns: Vec<String> = compared(r)
        .iter()
        .filter(|l| r.cells.iter().any(|c| score(c, l).is_some()))
        .cloned()
        .collect();
    if columns.is_empty() {
        return Ok(None);
    }
    let map = HeatMap {
        title: format!(
            "{}: score vs {reference}, (C_u − C)/(C_u − C_lqg), designed at nominal ({} test roads)",
            r.env, r.episodes
        ),
        rows: r
            .cells
            .iter()
            .map(|c| {
                c.perturbation
                    .clone()
                    .unwrap_or_else(|| format!("class {:?}, {} m/s", c.class, c.speed))
            })
            .collect(),
        columns: columns.clone(),
        row_label: "cell".into(),
        column_label: "controller".into(),
        values: r
            .cells
            .iter()
            .map(|c| columns.iter().map(|l| score(c, l).map(|s| s.mean - 1.0)).collect())
            .collect(),
        text: r
            .cells
            .iter()
            .map(|c| {
                columns
                    .iter()
                    .map(|l| {
                        score(c, l).map_or("–".into(), |s| {
                            format!("{:.2}\n[{:.2}, {:.2}]", s.mean, s.ci95[0], s.ci95[1])
                        })
                    })
                    .collect()
            })
            .collect(),
        scale_label: "score − 1 [%]".into(),
        limit: 1.0,
        tick_scale: 100.0,
    };
    let path = out.join("grid_score.png");
    heat_map(&path, &map)?;
    Ok(Some(path))
}

/// `+1.2 % [+1.0, +1.3]`, or `–`.
fn percent(s: Option<&Stat>) -> String {
    cell_text(s).replace('\n', " ")
}

/// `grid.md`.
pub fn markdown(r: &GridReport) -> String {
    let labels = compared(r);
    let mut s = format!(
        "# Robustness grid on {}\n\n{} test roads per cell (seeds {}..{}, the same in every \
         cell). Every controller is designed or trained on the nominal env and runs unchanged \
         in each cell. Each figure is the change against the uncontrolled suspension of that \
         cell on the same roads [paired 95 % CI]; negative = lower = better.\n\n",
        r.env, r.episodes, r.roads.first_seed, r.roads.last_seed
    );
    s += &format!("## `{MAP_METRIC}` over speed × class\n\n");
    for label in labels {
        s += &format!(
            "### {label}\n\n| class | {} |\n|---|{}\n",
            r.speeds
                .iter()
                .map(|v| format!("{v} m/s"))
                .collect::<Vec<_>>()
                .join(" | "),
            "---|".repeat(r.speeds.len())
        );
        for class in &r.classes {
            s += &format!("| {class:?} |");
            for &v in &r.speeds {
                let c = r.cell(*class, v).and_then(|c| change(c, label, MAP_METRIC));
                s += &format!(" {} |", percent(c));
            }
            s += "\n";
        }
        s += "\n";
    }
    let cells = one_at_a_time(r);
    if cells.len() > 1 {
        s += "## One at a time around nominal\n\n";
        for p in &r.perturbations {
            let changed = r
                .perturbed(&p.name)
                .map(|c| c.changed.join("; "))
                .unwrap_or_default();
            let changed = if changed.is_empty() {
                "nothing on this env".to_string()
            } else {
                changed
            };
            s += &format!("- **{}**: {changed} ({})\n", p.name, p.source);
        }
        s += "\n";
        for metric in TABLE_METRICS {
            s += &format!(
                "### `{metric}`\n\n| plant | uncontrolled (mean) | {} |\n|---|---|{}\n",
                labels.join(" | "),
                "---|".repeat(labels.len())
            );
            for c in &cells {
                let reference = c
                    .controllers
                    .get(&r.reference)
                    .and_then(|m| m.get(&metric))
                    .map_or("–".into(), |s| format!("{:.4}", s.mean));
                s += &format!("| {} | {reference} |", row_name(r, c));
                for l in labels {
                    s += &format!(" {} |", percent(change(c, l, metric)));
                }
                s += "\n";
            }
            s += "\n";
        }
    }
    let early: Vec<String> = r
        .cells
        .iter()
        .flat_map(|c| {
            c.early_terminations
                .iter()
                .filter(|(_, m)| !m.is_empty())
                .map(move |(l, m)| {
                    format!(
                        "{} / {l}: {m:?}",
                        c.perturbation
                            .clone()
                            .unwrap_or_else(|| { format!("{:?} {} m/s", c.class, c.speed) })
                    )
                })
        })
        .collect();
    if !early.is_empty() {
        s += "## Early terminations\n\n";
        for e in early {
            s += &format!("- {e}\n");
        }
        s += "\n";
    }
    if !r.notes.is_empty() {
        s += "## Notes\n\n";
        for n in &r.notes {
            s += &format!("- {n}\n");
        }
    }
    s
}
