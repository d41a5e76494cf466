//! The sensitivity section of the paper's study: the paper's HIS (and the HIS + QNN of the
//! paper's method, unchanged) against the passive car as one unsourced value at a time varies
//! around `his-paper` — viscosity, precharge, entrained air, pipe diameter, an accumulator — and
//! the retuned `his-classic` beside it; for each, which of the paper's claims (HIS below passive
//! on every peak of Figs 11–15; its QNN below the HIS on every peak) hold.
use hisrl_control::Uncontrolled;
use hisrl_envs::env::{EnvConfig, RoadKind, SuspensionEnv};
use hisrl_envs::metrics::Metric;
use hisrl_envs::physics::{AccumulatorConfig, SuspensionConfig};
use hisrl_envs::policy::QnnPolicy;
use hisrl_envs::presets;
use serde::Serialize;

use super::peaks::Results;
use super::runs::paper_run;
use crate::StudyError;

/// The paper's bump scenarios, as `hisrl paper` names them in its results.
const BUMPS: [(RoadKind, &str); 2] = [
    (RoadKind::BumpBoth, "bump-both"),
    (RoadKind::BumpRight, "bump-right"),
];

/// The peaks of Figs 11–15: (index into [`BUMPS`], metric).
const PEAKS: [(usize, Metric); 5] = [
    (0, Metric::PeakBody),   // Fig 11 body
    (1, Metric::PeakBody),   // Fig 12 body
    (0, Metric::PeakWheelR), // Fig 13 wheel
    (1, Metric::PeakWheelR), // Fig 14 right wheel
    (1, Metric::PeakWheelL), // Fig 15 left wheel
];

/// One row of the study.
#[derive(Clone, Debug, Serialize)]
pub struct SensitivityRow {
    /// What varies and its value.
    pub variant: String,
    /// HIS peaks of Figs 11–15 over the passive car's [–].
    pub his_over_passive: Vec<f64>,
    /// HIS + QNN (the paper's method, trained on `his-paper`) peaks over the HIS's [–].
    pub qnn_over_his: Vec<f64>,
    /// Class-C `rms_acc_w` of the HIS over the passive car's [–].
    pub road_his_over_passive: f64,
    /// Share of the road run with a node cavitated (HIS) [–].
    pub cavitation_frac: f64,
    /// Claim 1: HIS below passive on every peak.
    pub his_below_passive: bool,
    /// Claim 2: HIS + QNN (the paper's method) below HIS on every peak.
    pub qnn_below_his: bool,
}

/// 1 atm → `p` [Pa] in every chamber, the upper chambers at `A1/A2` times the gauge pressure so
/// the free pistons stay balanced (as `his-paper-precharged`).
fn precharge(cfg: &mut SuspensionConfig, p: f64) {
    let h = cfg.hydraulics.as_mut().expect("his-paper has hydraulics");
    let pa = h.fluid.atmospheric_pressure;
    let c = &h.cylinders[0];
    let ratio = c.bore * c.bore / (c.bore * c.bore - c.rod * c.rod);
    for n in &mut h.nodes {
        n.initial_pressure = if n.name.ends_with("upper") {
            pa + (p - pa) * ratio
        } else {
            p
        };
    }
}

/// A labelled change of `his-paper`.
type Variant = (String, Box<dyn Fn(&mut SuspensionConfig)>);

/// The variants: (label, change of `his-paper`).
fn variants() -> Vec<Variant> {
    let mut v: Vec<Variant> = Vec::new();
    v.push((
        "his-paper as shipped (30 mm2/s, 1 atm, 0.5 % air, 7 mm)".into(),
        Box::new(|_| {}),
    ));
    for cst in [15.0, 50.0, 100.0] {
        v.push((
            format!("viscosity {cst} mm2/s"),
            Box::new(move |c| {
                c.hydraulics.as_mut().unwrap().fluid.kinematic_viscosity = cst * 1e-6
            }),
        ));
    }
    for mpa in [0.5, 2.0, 3.0] {
        v.push((
            format!("precharge {mpa} MPa"),
            Box::new(move |c| precharge(c, mpa * 1e6)),
        ));
    }
    for air in [0.1, 1.0] {
        v.push((
            format!("entrained air {air} %"),
            Box::new(move |c| c.hydraulics.as_mut().unwrap().fluid.air_fraction = air / 100.0),
        ));
    }
    for mm in [10.0, 13.0] {
        v.push((
            format!("pipe diameter {mm} mm"),
            Box::new(move |c| {
                for p in &mut c.hydraulics.as_mut().unwrap().pipes {
                    p.diameter = mm / 1000.0;
                }
            }),
        ));
    }
    for (label, p) in [
        ("accumulator 0.3 L per circuit, 1 atm", None),
        ("accumulator 0.3 L per circuit, 2 MPa", Some(2.0e6)),
    ] {
        v.push((
            label.into(),
            Box::new(move |c| {
                if let Some(p) = p {
                    precharge(c, p);
                }
                for n in &mut c.hydraulics.as_mut().unwrap().nodes {
                    // one per circuit: on each balancing-cylinder chamber, gas at 0.9 of the
                    // node's pressure (the 0.8-0.9 sizing rule), adiabatic nitrogen
                    if n.name.starts_with('b') {
                        n.accumulator = Some(AccumulatorConfig {
                            volume: 3.0e-4,
                            precharge: 0.9 * n.initial_pressure,
                            polytropic_index: 1.4,
                        });
                    }
                }
            }),
        ));
    }
    v
}

/// Runs the study with the paper's-method policy `qnn` (on its env `qnn_cfg`) on every variant;
/// returns the rows and the variants' suspensions (what was simulated: a caller can write them
/// as presets and rerun any with `--suspension FILE`).
pub fn sensitivity(
    his_env: &SuspensionEnv,
    qnn_cfg: &EnvConfig,
    qnn: &mut QnnPolicy,
    results: &Results,
) -> Result<(Vec<SensitivityRow>, Vec<SuspensionConfig>), StudyError> {
    let passive_peaks: Vec<f64> = PEAKS
        .iter()
        .map(|&(b, key)| results[BUMPS[b].1]["passive"][&key])
        .collect();
    let passive_road = results["road-C"]["passive"][&Metric::RmsAccW];
    let base = presets::suspension("his-paper")?;
    let mut cases: Vec<(String, SuspensionConfig)> = variants()
        .into_iter()
        .map(|(label, change)| {
            let mut cfg = base.clone();
            change(&mut cfg);
            (label, cfg)
        })
        .collect();
    cases.push((
        "his-classic (retuned)".into(),
        presets::suspension("his-classic")?,
    ));
    let cfg = his_env.config();
    let mut rows = Vec::new();
    for (label, suspension) in &cases {
        let run = |cfg: &EnvConfig, kind, ctl: &mut dyn hisrl_envs::controller::Controller| {
            paper_run(cfg.clone(), Some(suspension), kind, ctl)
        };
        let mut his = Vec::new();
        let mut with_qnn = Vec::new();
        for (kind, _) in BUMPS {
            his.push(
                run(cfg, kind, &mut Uncontrolled::new(his_env))?
                    .summary
                    .metrics
                    .values(),
            );
            with_qnn.push(run(qnn_cfg, kind, qnn)?.summary.metrics.values());
        }
        let his_peaks: Vec<f64> = PEAKS.iter().map(|&(b, key)| his[b][&key]).collect();
        let qnn_peaks: Vec<f64> = PEAKS.iter().map(|&(b, key)| with_qnn[b][&key]).collect();
        let road = run(cfg, RoadKind::Road, &mut Uncontrolled::new(his_env))?;
        let ratio =
            |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(a, b)| a / b).collect() };
        let his_over_passive = ratio(&his_peaks, &passive_peaks);
        let qnn_over_his = ratio(&qnn_peaks, &his_peaks);
        rows.push(SensitivityRow {
            variant: label.clone(),
            his_below_passive: his_over_passive.iter().all(|&r| r < 1.0),
            qnn_below_his: qnn_over_his.iter().all(|&r| r < 1.0),
            his_over_passive,
            qnn_over_his,
            road_his_over_passive: road.summary.metrics.rms_acc_w / passive_road,
            cavitation_frac: road.summary.metrics.cavitation_frac,
        });
    }
    Ok((rows, cases.into_iter().map(|(_, s)| s).collect()))
}
