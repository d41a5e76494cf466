//! The score of a controller against the LQ optimum of the env's own reward:
//! `score = (C_u − C) / (C_u − C_LQ)` with `C` the mean episode cost (minus the return) over
//! the same roads, `u` the uncontrolled suspension and `LQ` the reward's linear optimum on the
//! policy's sensors (`lqg`) or on the true state (`h2`, the oracle). 1 is level with the optimum;
//! above 1 is beyond it, which on a linear-Gaussian plant is impossible and elsewhere comes only
//! from nonlinearity, constraints or model error (docs/evaluation.md#the-score).
use std::collections::BTreeMap;

use hisrl_envs::metrics::Metric;

use crate::held_out::RoadRuns;
use crate::stats::{bootstrap, paired_score, Stat};

/// The references a score is taken against, by report label: the LQ optimum on the policy's
/// sensors, then the oracle.
pub const SCORE_REFERENCES: [&str; 2] = ["lqg", "h2 (oracle)"];

/// Per controller of `labels` (its `runs`, the uncontrolled first): its score against each
/// reference of [`SCORE_REFERENCES`] that ran, with the paired bootstrap interval (`seed`). A
/// reference that does not lower the mean cost gives no score, and `notes` says so with the
/// costs.
pub fn scores(
    labels: &[String],
    runs: &[RoadRuns],
    seed: u64,
    notes: &mut Vec<String>,
) -> BTreeMap<String, BTreeMap<String, Stat>> {
    let mut out: BTreeMap<String, BTreeMap<String, Stat>> = BTreeMap::new();
    let Some(uncontrolled) = runs.first() else {
        return out;
    };
    let cost = |r: &RoadRuns| r.column(Metric::EpisodeCost);
    let u = cost(uncontrolled);
    for reference in SCORE_REFERENCES {
        let Some(k) = labels.iter().position(|l| l == reference) else {
            continue;
        };
        let c_ref = cost(&runs[k]);
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let lowers = mean(&u) > mean(&c_ref);
        if !lowers {
            notes.push(format!(
                "score against {reference} not defined: its mean episode cost {:.1} does not \
                 lower the uncontrolled {:.1}",
                mean(&c_ref),
                mean(&u)
            ));
            continue;
        }
        for (label, r) in labels.iter().zip(runs) {
            if let Some(s) = paired_score(&cost(r), &u, &c_ref, seed) {
                out.entry(label.clone())
                    .or_default()
                    .insert(reference.to_string(), s);
            }
        }
    }
    out
}

/// Per controller: its mean return with its bootstrap interval (`seed`).
pub fn returns(labels: &[String], runs: &[RoadRuns], seed: u64) -> BTreeMap<String, Stat> {
    labels
        .iter()
        .zip(runs)
        .filter_map(|(l, r)| {
            let values: Vec<f64> = r.returns.iter().map(|(g, _)| *g).collect();
            bootstrap(&values, seed).map(|s| (l.clone(), s))
        })
        .collect()
}
