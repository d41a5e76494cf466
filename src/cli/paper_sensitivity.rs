//! The sensitivity section of `hisrl paper`: the paper's HIS (and HIS + QNN, the shipped PPO
//! policy unchanged) against the passive car as one unsourced value at a time varies around
//! `his-paper` — viscosity, precharge, entrained air, pipe diameter, an accumulator — and the
//! retuned `his-classic` beside it; for each, which of the paper's claims (HIS below passive,
//! HIS + QNN below HIS, on every peak of Figs 11–15) hold.
use std::path::Path;

use hisrl::envs::controllers::Passive;
use hisrl::envs::env::{HalfCarEnv, RoadKind};
use hisrl::envs::physics::{AccumulatorConfig, SuspensionConfig};
use hisrl::envs::policy::QnnPolicy;
use hisrl::envs::presets;
use hisrl::plot::bar_chart;
use serde::Serialize;

use super::compare::metric_map;
use super::output::create_dir;
use super::paper::{run_on, Results};
use super::CliError;

/// The paper's bump scenarios, as `hisrl paper` names them in its results.
const BUMPS: [(RoadKind, &str); 2] = [
    (RoadKind::BumpBoth, "bump-both"),
    (RoadKind::BumpRight, "bump-right"),
];

/// The peaks of Figs 11–15: (index into [`BUMPS`], metric).
const PEAKS: [(usize, &str); 5] = [
    (0, "peak_body"),    // Fig 11 body
    (1, "peak_body"),    // Fig 12 body
    (0, "peak_wheel_r"), // Fig 13 wheel
    (1, "peak_wheel_r"), // Fig 14 right wheel
    (1, "peak_wheel_l"), // Fig 15 left wheel
];

/// One row of the study.
#[derive(Clone, Debug, Serialize)]
pub struct SensitivityRow {
    /// What varies and its value.
    pub variant: String,
    /// HIS peaks of Figs 11–15 over the passive car's [–].
    pub his_over_passive: Vec<f64>,
    /// HIS + QNN peaks over the HIS's [–].
    pub qnn_over_his: Vec<f64>,
    /// Class-C `rms_acc_w` of the HIS over the passive car's [–].
    pub road_his_over_passive: f64,
    /// Share of the road run with a node cavitated (HIS) [–].
    pub cavitation_frac: f64,
    /// Claim 1: HIS below passive on every peak.
    pub his_below_passive: bool,
    /// Claim 2: HIS + QNN below HIS on every peak.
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

/// Runs the study; the variant presets are written to `out/variants/*.toml` (they are what was
/// simulated, and a user can rerun any of them with `--suspension FILE`).
pub fn run_sensitivity(
    out: &Path,
    his_env: &HalfCarEnv,
    qnn: &mut QnnPolicy,
    results: &Results,
) -> Result<Vec<SensitivityRow>, CliError> {
    let passive_peaks: Vec<f64> = PEAKS
        .iter()
        .map(|&(b, key)| results[BUMPS[b].1]["passive"][key])
        .collect();
    let passive_road = results["road-C"]["passive"]["rms_acc_w"];
    let dir = out.join("variants");
    create_dir(&dir)?;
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
    let mut rows = Vec::new();
    for (i, (label, cfg)) in cases.iter().enumerate() {
        let path = dir.join(format!("variant_{i:02}.toml"));
        let text = toml::to_string(cfg).map_err(|e| CliError::Io {
            path: path.clone(),
            source: std::io::Error::other(e),
        })?;
        std::fs::write(&path, text).map_err(|source| CliError::Io {
            path: path.clone(),
            source,
        })?;
        let suspension = path.display().to_string();
        let mut his = Vec::new();
        let mut with_qnn = Vec::new();
        for (kind, _) in BUMPS {
            his.push(metric_map(
                &run_on(&suspension, kind, &mut Passive::new(his_env))?
                    .summary
                    .metrics,
            ));
            with_qnn.push(metric_map(&run_on(&suspension, kind, qnn)?.summary.metrics));
        }
        let his_peaks: Vec<f64> = PEAKS.iter().map(|&(b, key)| his[b][key]).collect();
        let qnn_peaks: Vec<f64> = PEAKS.iter().map(|&(b, key)| with_qnn[b][key]).collect();
        let road = run_on(&suspension, RoadKind::Road, &mut Passive::new(his_env))?;
        let his_over_passive: Vec<f64> = his_peaks
            .iter()
            .zip(&passive_peaks)
            .map(|(a, b)| a / b)
            .collect();
        let qnn_over_his: Vec<f64> = qnn_peaks
            .iter()
            .zip(&his_peaks)
            .map(|(a, b)| a / b)
            .collect();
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
    let categories: Vec<String> = (0..rows.len()).map(|i| format!("{i}")).collect();
    bar_chart(
        &out.join("sensitivity.png"),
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
    Ok(rows)
}

/// The markdown section.
pub fn sensitivity_markdown(rows: &[SensitivityRow]) -> String {
    let mut s = String::from(
        "\n## Sensitivity: under which assumptions the paper's claims hold\n\n\
         One value at a time around `his-paper` (the QNN columns run the HIS + PPO policy unchanged \
         on every variant); ratios < 1 are the \
         paper's direction. Peaks: Fig 11 body (bump-both), Fig 12 body (bump-right), Fig 13 \
         wheel (bump-both), Fig 14 right wheel, Fig 15 left wheel (bump-right). Presets in \
         `variants/variant_NN.toml`; plot `sensitivity.png` (x = the row number).\n\n\
         | # | variant | HIS / passive, Figs 11-15 | HIS below passive on all | HIS+QNN / HIS | QNN below HIS on all | road rms_acc_w HIS / passive | cavitation |\n\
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
