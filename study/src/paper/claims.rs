//! Which of the paper's claims hold in one suspension's study, with which controller: the HIS
//! below the passive car on every peak of Figs 11–15 (its claim 1), a controller below the HIS
//! on every peak (claim 2, made for its QNN; checked for every controller), and the guard the
//! paper does not state: the controller keeps the HIS's random-road comfort.
use hisrl_envs::metrics::Metric;
use serde::Serialize;

use super::peaks::{value, CONFIGS, PAPER_PEAKS};
use super::SuspensionStudy;

/// How much worse than the HIS a controller's class-C `rms_acc_w` may be and still "keep" its
/// comfort [–]: 5 %, the margin the comparison was asked to keep (a judgement: about the paired
/// CI's half-width over 10 test roads).
pub const COMFORT_MARGIN: f64 = 0.05;

/// One claim, checked.
#[derive(Clone, Debug, Serialize)]
pub struct Claim {
    /// What is claimed.
    pub claim: String,
    /// On which suspension.
    pub suspension: String,
    /// With which controller (its configuration name and policy file, if any).
    pub controller: String,
    /// Whether it holds.
    pub holds: bool,
    /// The numbers behind it.
    pub evidence: String,
}

/// The five peaks of Figs 11–15 of `config` over `base`'s, as "Fig 11 −3 %, …".
fn peak_ratios(s: &SuspensionStudy, config: &str, base: &str) -> Vec<(String, f64)> {
    PAPER_PEAKS
        .iter()
        .map(|p| {
            let fig = p
                .label
                .rsplit_once("(Fig ")
                .map_or(p.label, |(_, f)| f.trim_end_matches(')'));
            let r = value(&s.results, p.scenario, config, p.metric)
                / value(&s.results, p.scenario, base, p.metric);
            (format!("Fig {fig}"), r)
        })
        .collect()
}

fn describe(ratios: &[(String, f64)]) -> String {
    ratios
        .iter()
        .map(|(f, r)| format!("{f} {:+.0} %", 100.0 * (r - 1.0)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The claims of `s`: the HIS against the passive car, then for each controller the peaks and
/// the road comfort against the HIS.
pub fn claims(s: &SuspensionStudy) -> Vec<Claim> {
    let suspension = s.suspension.clone();
    let his = peak_ratios(s, CONFIGS[1], CONFIGS[0]);
    let mut out = vec![Claim {
        claim: "the HIS's peak displacements are below the passive car's on all five of Figs 11-15"
            .into(),
        suspension: suspension.clone(),
        controller: "none (uncontrolled)".into(),
        holds: his.iter().all(|(_, r)| *r < 1.0),
        evidence: describe(&his),
    }];
    let road = |c: &str| value(&s.results, "road-C", c, Metric::RmsAccW);
    for (i, config) in CONFIGS.iter().enumerate().skip(2) {
        let controller = match i {
            2 => format!("{config}: {}", s.paper_policy.display()),
            3 => format!("{config}: {}", s.policy.display()),
            _ => (*config).to_string(),
        };
        let ratios = peak_ratios(s, config, CONFIGS[1]);
        out.push(Claim {
            claim: "the controller lowers the HIS's peak displacement on all five of Figs 11-15"
                .into(),
            suspension: suspension.clone(),
            controller: controller.clone(),
            holds: ratios.iter().all(|(_, r)| *r < 1.0),
            evidence: describe(&ratios),
        });
        let change = road(config) / road(CONFIGS[1]) - 1.0;
        out.push(Claim {
            claim: format!(
                "the controller keeps the HIS's class-C comfort (rms_acc_w at most {:+.0} %)",
                100.0 * COMFORT_MARGIN
            ),
            suspension: suspension.clone(),
            controller,
            holds: change <= COMFORT_MARGIN,
            evidence: format!(
                "rms_acc_w {:.3} against the HIS's {:.3} m/s² ({:+.1} %) on the study's class-C \
                 test road",
                road(config),
                road(CONFIGS[1]),
                100.0 * change
            ),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;
    use std::path::PathBuf;

    use super::*;
    use crate::paper::peaks::{peak_table, Results};

    /// A study whose configurations have `peaks[c]` (body, left, right wheel) on both bumps and
    /// `road[c]` as the road's `rms_acc_w`.
    fn study(peaks: [[f64; 3]; 6], road: [f64; 6]) -> SuspensionStudy {
        let mut results: Results = BTreeMap::new();
        for s in ["bump-both", "bump-right", "road-C"] {
            for (i, c) in CONFIGS.iter().enumerate() {
                let m = results
                    .entry(s.into())
                    .or_default()
                    .entry((*c).into())
                    .or_default();
                m.insert(Metric::PeakBody, peaks[i][0]);
                m.insert(Metric::PeakWheelL, peaks[i][1]);
                m.insert(Metric::PeakWheelR, peaks[i][2]);
                m.insert(Metric::RmsAccW, road[i]);
            }
        }
        SuspensionStudy {
            suspension: "his-paper".into(),
            env: "HisPaper-Active-v0".into(),
            policy: PathBuf::from("ppo.json"),
            paper_policy: PathBuf::from("qnn.json"),
            paper_peaks: peak_table(&results),
            results,
            records: BTreeMap::new(),
        }
    }

    #[test]
    fn a_claim_holds_only_on_all_five_peaks_and_within_the_comfort_margin() {
        let his = [0.04, 0.02, 0.10];
        let lower = [0.03, 0.01, 0.09];
        let one_higher = [0.03, 0.03, 0.09];
        let s = study(
            [[0.05, 0.01, 0.12], his, lower, one_higher, lower, lower],
            // QNN +4.9 %, PPO −10 %, skyhook +5.1 %, H2 +4 %
            [0.5, 1.0, 1.049, 0.9, 1.051, 1.04],
        );
        let c = claims(&s);
        assert_eq!(c.len(), 1 + 2 * 4);
        // claim 1: the HIS's body peak is above the passive car's
        assert!(
            !c[0].holds && c[0].evidence.contains("Fig 11 -20 %"),
            "{:?}",
            c[0]
        );
        let holds: Vec<(bool, bool)> = c[1..].chunks(2).map(|p| (p[0].holds, p[1].holds)).collect();
        // QNN: all peaks lower, comfort within the margin; PPO: the left wheel higher (Fig 15);
        // skyhook: just over the margin; H2: both hold
        assert_eq!(
            holds,
            [(true, true), (false, true), (true, false), (true, true)]
        );
        assert!(c[1].controller.contains("qnn.json") && c[3].controller.contains("ppo.json"));
        assert!(c[1..].iter().all(|x| x.suspension == "his-paper"));
    }
}
