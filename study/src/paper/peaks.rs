//! The paper's numbers (Figs 11–15) and our peak table beside them.
//!
//! Absolute heights: the paper reports peaks as absolute heights but gives no static heights.
//! We anchor them on the passive car: the static body and wheel heights are chosen so that our
//! passive `bump-both` peaks equal the paper's (0.73 m, 0.30 m); every other number in the
//! "absolute" columns is then a prediction, and the displacement columns need no anchor.
use std::collections::BTreeMap;

use hisrl_envs::metrics::Metric;
use serde::Serialize;

/// The paper's controller: a QNN trained by its method (through a learned plant emulator).
pub const QNN: &str = "HIS + QNN (the paper's method)";

/// The configurations of the study, in order: the paper's three, then the PPO comfort QNN, then
/// the references (skyhook at its literature gain, the H2 oracle at matched travel).
pub const CONFIGS: [&str; 6] = [
    "passive",
    "HIS",
    QNN,
    "HIS + PPO",
    "HIS + skyhook",
    "HIS + H2",
];

/// One row of the paper's peak table.
#[derive(Clone, Copy, Debug)]
pub struct PaperPeak {
    /// What it is, as the paper names it.
    pub label: &'static str,
    /// Scenario.
    pub scenario: &'static str,
    /// Our metric.
    pub metric: Metric,
    /// Whether the anchor is the body (else a wheel).
    pub body: bool,
    /// The paper's values, passive / HIS / HIS + QNN [m].
    pub paper: [f64; 3],
}

/// The paper's peak overshoots (absolute heights, Figs 11–15).
pub const PAPER_PEAKS: [PaperPeak; 5] = [
    PaperPeak {
        label: "body, both wheels (Fig 11)",
        scenario: "bump-both",
        metric: Metric::PeakBody,
        body: true,
        paper: [0.73, 0.70, 0.67],
    },
    PaperPeak {
        label: "body, right wheel (Fig 12)",
        scenario: "bump-right",
        metric: Metric::PeakBody,
        body: true,
        paper: [0.70, 0.67, 0.66],
    },
    PaperPeak {
        label: "wheel, both wheels (Fig 13)",
        scenario: "bump-both",
        metric: Metric::PeakWheelR,
        body: false,
        paper: [0.30, 0.27, 0.23],
    },
    PaperPeak {
        label: "right wheel, right only (Fig 14)",
        scenario: "bump-right",
        metric: Metric::PeakWheelR,
        body: false,
        paper: [0.29, 0.25, 0.22],
    },
    PaperPeak {
        label: "left wheel, right only (Fig 15)",
        scenario: "bump-right",
        metric: Metric::PeakWheelL,
        body: false,
        paper: [0.24, 0.23, 0.21],
    },
];

/// Metrics per scenario and configuration.
pub type Results = BTreeMap<String, BTreeMap<String, BTreeMap<Metric, f64>>>;

/// One row of our peak table.
#[derive(Clone, Debug, Serialize)]
pub struct PeakRow {
    /// What it is.
    pub label: String,
    /// The paper's values [m].
    pub paper: [f64; 3],
    /// Our peaks, anchored to the paper's absolute heights, per [`CONFIGS`] [m].
    pub ours_absolute: [f64; 6],
    /// Our peak displacements from static equilibrium, per [`CONFIGS`] [m].
    pub ours_displacement: [f64; 6],
    /// The paper's changes vs passive (HIS, HIS + QNN) [–].
    pub paper_change: [f64; 2],
    /// Ours, every configuration after the passive car's ([`CONFIGS`]`[1..]`) [–].
    pub ours_change: [f64; 5],
    /// Against the HIS: the paper's HIS + QNN, then ours for every controller
    /// ([`CONFIGS`]`[2..]`; absolute heights) [–].
    pub vs_his: [f64; 5],
}

/// `metric` of `config` on `scenario` (NaN when absent).
pub fn value(results: &Results, scenario: &str, config: &str, metric: Metric) -> f64 {
    results
        .get(scenario)
        .and_then(|s| s.get(config))
        .and_then(|m| m.get(&metric))
        .copied()
        .unwrap_or(f64::NAN)
}

/// The peak table: static heights anchored on the passive `bump-both` peaks (body and wheel),
/// then every row in absolute heights beside the paper's, and changes vs passive.
pub fn peak_table(results: &Results) -> Vec<PeakRow> {
    let anchor_body =
        PAPER_PEAKS[0].paper[0] - value(results, "bump-both", "passive", Metric::PeakBody);
    let anchor_wheel =
        PAPER_PEAKS[2].paper[0] - value(results, "bump-both", "passive", Metric::PeakWheelR);
    PAPER_PEAKS
        .iter()
        .map(|p| {
            let d: [f64; 6] =
                std::array::from_fn(|i| value(results, p.scenario, CONFIGS[i], p.metric));
            let h = if p.body { anchor_body } else { anchor_wheel };
            let abs: [f64; 6] = std::array::from_fn(|i| h + d[i]);
            PeakRow {
                label: p.label.into(),
                paper: p.paper,
                ours_absolute: abs,
                ours_displacement: d,
                paper_change: [p.paper[1] / p.paper[0] - 1.0, p.paper[2] / p.paper[0] - 1.0],
                ours_change: std::array::from_fn(|i| abs[i + 1] / abs[0] - 1.0),
                vs_his: std::array::from_fn(|i| match i {
                    0 => p.paper[2] / p.paper[1] - 1.0,
                    i => abs[i + 1] / abs[1] - 1.0,
                }),
            }
        })
        .collect()
}
