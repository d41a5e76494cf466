//! The Pareto study beside `compare` on an active env: the `h2` performance envelope (its
//! travel penalty swept at three tyre penalties around the matched design), skyhook over its
//! gain, and the matched design's chatter penalty swept (comfort against the force above 20 Hz),
//! each simulated on the same held-out roads as the compared controllers, whose own figures
//! stand beside them as points. Comfort is read with its travel, tyre load and chatter: comfort
//! bought with tyre load costs road holding, comfort bought with chatter costs the actuator.
use hisrl_control::{DesignError, DesignModel, EnvelopePoint, Penalties, Predicted, Skyhook, H2};
use hisrl_envs::controller::Controller;
use hisrl_envs::env::{ActionMode, CarKind, EpisodeSpec, SuspensionEnv};
use hisrl_envs::metrics::Metric;
use serde::Serialize;

use crate::compare::{study_env, CompareReport, CompareSpec};
use crate::factory::{matched_design, ControllerName, MATCH_ROADS};
use crate::held_out::{run_roads, RoadRuns, VALIDATION_SEEDS};
use crate::StudyError;

/// Factors on the matched design's travel penalty that sweep each `h2` front [–] (to 32×, so
/// the fronts reach below the learned policies' travel).
pub const TRAVEL_FACTORS: [f64; 9] = [0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0];

/// Factors on the matched design's tyre penalty, one front each [–].
pub const TYRE_FACTORS: [f64; 3] = [0.1, 1.0, 10.0];

/// Chatter penalties of the matched design's chatter front [–], a decade apart: from near the
/// unpenalised `h2` (on `HisClassic-Realistic-v0` ρ_hf = 1 already cuts its 322 N above 20 Hz
/// to 210 N) to below a tenth of `h2-smooth`'s 30 N (`SMOOTH_CAP`).
pub const CHATTER_PENALTIES: [f64; 8] = [0.01, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5];

/// Skyhook gains of its front [N·s/m]: ⅓ to 6× the passive damper of Table 1 (1 500 N·s/m),
/// around the usual 1–4×.
pub const SKYHOOK_GAINS: [f64; 8] = [
    500.0, 1000.0, 1500.0, 2000.0, 3000.0, 4500.0, 6000.0, 9000.0,
];

/// One point: a design or controller and its means over the roads.
#[derive(Clone, Debug, Serialize)]
pub struct ParetoPoint {
    /// `h2 ρ_s=… ρ_t=…`, `skyhook c=…`, or the compare label.
    pub label: String,
    /// The `h2` design's penalties.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penalties: Option<Penalties>,
    /// The skyhook gain [N·s/m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skyhook_gain: Option<f64>,
    /// What the design model predicts (`h2` designs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted: Option<Predicted>,
    /// Mean `rms_acc_w` [m/s²].
    pub rms_acc_w: f64,
    /// Mean rms strut travel, both struts [m].
    pub rms_travel: f64,
    /// Mean `rms_tyre_dyn` [–].
    pub rms_tyre_dyn: f64,
    /// Mean actuator energy per episode [J].
    pub energy_j: f64,
    /// Mean `rms_force_hf`: the actuator force above 20 Hz [N].
    pub rms_force_hf: f64,
}

impl ParetoPoint {
    fn from_runs(label: String, runs: &RoadRuns) -> Self {
        Self {
            label,
            penalties: None,
            skyhook_gain: None,
            predicted: None,
            rms_acc_w: runs.mean(Metric::RmsAccW),
            rms_travel: 0.5 * (runs.mean(Metric::RmsTravelL) + runs.mean(Metric::RmsTravelR)),
            rms_tyre_dyn: runs.mean(Metric::RmsTyreDyn),
            energy_j: runs.mean(Metric::EnergyJ),
            rms_force_hf: runs.mean(Metric::RmsForceHf),
        }
    }
}

/// A front: points in order of their swept parameter.
#[derive(Clone, Debug, Serialize)]
pub struct Front {
    /// What is swept.
    pub name: String,
    /// Its points.
    pub points: Vec<ParetoPoint>,
}

/// The result of [`pareto`]; serialises as `pareto.json`.
#[derive(Clone, Debug, Serialize)]
pub struct ParetoReport {
    /// Env id.
    pub env: String,
    /// Road seeds, in order (those of the comparison).
    pub seeds: Vec<u64>,
    /// The uncontrolled suspension on the design model.
    pub uncontrolled_predicted: Predicted,
    /// The design `compare` runs as `h2`.
    pub matched: EnvelopePoint,
    /// What chose the matched design.
    pub tuned_on: String,
    /// The `h2` fronts, the skyhook front, then the chatter front.
    pub fronts: Vec<Front>,
    /// The compared controllers as points, in report order.
    pub controllers: Vec<ParetoPoint>,
}

/// A design failure of the sweep, as the `h2` controller's error.
fn design_failed(e: DesignError) -> StudyError {
    StudyError::Controller {
        name: "h2".into(),
        reason: e.to_string(),
    }
}

/// `h2` designed on `design` at `penalties`: the probe whose estimator every point of a front
/// reuses with its own gain.
fn probe_at(
    env: &SuspensionEnv,
    design: &DesignModel,
    penalties: Penalties,
) -> Result<H2, StudyError> {
    let gain = design.gain(&penalties).map_err(design_failed)?;
    H2::from_design(env, design, gain, penalties).map_err(design_failed)
}

/// One `h2` point of a front: the gain for `penalties` on `design`, its prediction, and its runs
/// on `specs` with `probe`'s estimator, labelled `label`.
fn h2_point(
    env: &mut SuspensionEnv,
    design: &DesignModel,
    probe: &H2,
    penalties: Penalties,
    specs: &[EpisodeSpec],
    label: String,
) -> Result<ParetoPoint, StudyError> {
    let gain = design.gain(&penalties).map_err(design_failed)?;
    let predicted = probe.predict_with(design, &gain).map_err(design_failed)?;
    let mut h2 = probe.with_gain(gain, penalties);
    let runs = run_roads(env, &mut h2, specs, false)?;
    let mut p = ParetoPoint::from_runs(label, &runs);
    p.penalties = Some(penalties);
    p.predicted = Some(predicted);
    Ok(p)
}

/// The Pareto study of `spec` beside its comparison `report` (`None` on a semi-active env:
/// no force to design).
pub fn pareto(
    spec: &CompareSpec,
    report: &CompareReport,
) -> Result<Option<ParetoReport>, StudyError> {
    let (mut env, _) = study_env(spec, &mut Vec::new())?;
    // the h2 envelope and skyhook are the half car's designs
    if env.config().action.mode != ActionMode::Active || env.plant().kind() == CarKind::FullCar {
        return Ok(None);
    }
    let (design, matched) = matched_design(&env, &ControllerName::H2Matched)?;
    let uncontrolled = design.predict(&design.zero_gain()).map_err(design_failed)?;
    let specs = spec.roads.specs(env.config());
    let probe = probe_at(&env, &design, matched.penalties)?;
    let mut fronts = Vec::new();
    for tf in TYRE_FACTORS {
        let tyre = matched.penalties.tyre * tf;
        let mut points = Vec::new();
        for sf in TRAVEL_FACTORS {
            let penalties = Penalties {
                travel: matched.penalties.travel * sf,
                tyre,
                ..matched.penalties
            };
            let label = format!("h2 ρ_s={:.0} ρ_t={:.3}", penalties.travel, penalties.tyre);
            points.push(h2_point(
                &mut env, &design, &probe, penalties, &specs, label,
            )?);
        }
        fronts.push(Front {
            name: format!("h2, tyre penalty {tyre:.3}"),
            points,
        });
    }
    let mut points = Vec::new();
    for gain in SKYHOOK_GAINS {
        let mut sky = Skyhook::new(&env, gain);
        let runs = run_roads(&mut env, &mut sky as &mut dyn Controller, &specs, false)?;
        let mut p = ParetoPoint::from_runs(format!("skyhook c={gain:.0}"), &runs);
        p.skyhook_gain = Some(gain);
        points.push(p);
    }
    fronts.push(Front {
        name: "skyhook, gain swept".into(),
        points,
    });
    // the matched penalties on the model with the chatter filter: the same cost rows, plus ρ_hf
    let chatter_design = DesignModel::with_chatter(&env).map_err(design_failed)?;
    let chatter_probe = probe_at(&env, &chatter_design, matched.penalties)?;
    let mut points = Vec::new();
    for chatter in CHATTER_PENALTIES {
        let penalties = Penalties {
            chatter,
            ..matched.penalties
        };
        let label = format!("h2 ρ_hf={chatter:.0e}");
        points.push(h2_point(
            &mut env,
            &chatter_design,
            &chatter_probe,
            penalties,
            &specs,
            label,
        )?);
    }
    fronts.push(Front {
        name: "h2, chatter penalty swept".into(),
        points,
    });
    let controllers = report
        .order
        .iter()
        .zip(&report.runs)
        .map(|(label, runs)| ParetoPoint::from_runs(label.clone(), runs))
        .collect();
    Ok(Some(ParetoReport {
        env: report.env.clone(),
        seeds: report.seeds.clone(),
        uncontrolled_predicted: uncontrolled,
        matched,
        tuned_on: format!(
            "the design model (its Lyapunov prediction with the oracle's estimator), held to the \
             uncontrolled suspension's travel and tyre load on {MATCH_ROADS} validation roads \
             from seed {}: no test road chose it",
            VALIDATION_SEEDS.start
        ),
        fronts,
        controllers,
    }))
}
