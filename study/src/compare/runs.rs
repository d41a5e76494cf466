//! What a comparison runs: the controllers that can run on its env, every controller on the
//! fixed scenarios, and the high-band PSD ratios of the recorded first road.
use std::collections::BTreeMap;

use hisrl_envs::controller::Controller;
use hisrl_envs::env::{ActionMode, EnvConfig, RoadKind, SuspensionEnv};
use hisrl_envs::runner::{run_episode, EpisodeRecord};

use super::{passive_car, CompareSpec, ScenarioTable};
use crate::factory::{ControllerName, PASSIVE_CAR};
use crate::fixed_scenarios::SCENARIOS;
use crate::held_out::RoadRuns;
use crate::StudyError;

/// The controllers to run, with `uncontrolled` first and those that cannot run here dropped
/// (with a note).
pub(super) fn runnable(
    spec: &CompareSpec,
    cfg: &EnvConfig,
    full_car: bool,
    notes: &mut Vec<String>,
) -> Vec<ControllerName> {
    let mut names = vec![ControllerName::Uncontrolled];
    for c in &spec.controllers {
        if names.contains(c) {
            continue;
        }
        let feedback = matches!(
            c,
            ControllerName::Lqr
                | ControllerName::H2
                | ControllerName::Lqg
                | ControllerName::H2Matched
                | ControllerName::LqgMatched
                | ControllerName::H2Smooth
        );
        // the full car has its own lqr; the ISO-weighted designs are the half car's
        let half_car_only = matches!(
            c,
            ControllerName::H2
                | ControllerName::Lqg
                | ControllerName::H2Matched
                | ControllerName::LqgMatched
                | ControllerName::H2Smooth
                | ControllerName::PassiveCar
        );
        if half_car_only && full_car {
            notes.push(format!(
                "skipping {}: built for the roll-plane half car, {} runs the full car",
                c.label(),
                cfg.id
            ));
        } else if feedback && cfg.action.mode == ActionMode::SemiActive {
            notes.push(format!(
                "skipping {}: state feedback needs active forces, {} drives valves",
                c.label(),
                cfg.id
            ));
        } else if *c == ControllerName::PassiveCar && cfg.suspension == "passive" {
            notes.push(format!(
                "skipping {PASSIVE_CAR}: {} is the passive car already",
                cfg.id
            ));
        } else {
            names.push(c.clone());
        }
    }
    names
}

/// Per controller after the first (the reference): its high-band PSD ratio on the first
/// recorded road.
pub(super) fn high_band_ratios(
    labels: &[String],
    runs: &[RoadRuns],
    dt: f64,
) -> BTreeMap<String, f64> {
    let acc = |r: &RoadRuns| -> Option<Vec<f64>> {
        r.first
            .as_ref()
            .map(|rec| rec.body_trace().iter().map(|s| s[4]).collect())
    };
    let Some(reference) = runs.first().and_then(acc) else {
        return BTreeMap::new();
    };
    labels
        .iter()
        .zip(runs)
        .skip(1)
        .filter_map(|(l, r)| {
            let ratio = crate::spectra::high_band_ratio(&acc(r)?, &reference, dt)?;
            Some((l.clone(), ratio))
        })
        .collect()
}

/// Every controller on every fixed scenario, on the same suspension and actuators.
pub(super) fn run_scenarios(
    spec: &CompareSpec,
    env: &SuspensionEnv,
    ctls: &mut [Box<dyn Controller>],
    labels: &[String],
    on_car: &[bool],
) -> Result<(ScenarioTable, Vec<EpisodeRecord>), StudyError> {
    let mut table = ScenarioTable::new();
    let mut bump_right = Vec::new();
    for sc in &SCENARIOS {
        let scfg = sc.config(env.config());
        let mut car_senv = on_car
            .contains(&true)
            .then(|| passive_car(&scfg))
            .transpose()?;
        let mut senv = SuspensionEnv::with_plant(scfg, env.plant_config().clone())?;
        let episode = sc.spec(env.config(), spec.roads.first_seed());
        for ((c, label), &car) in ctls.iter_mut().zip(labels).zip(on_car) {
            let plant = match (&mut car_senv, car) {
                (Some(car_senv), true) => car_senv,
                _ => &mut senv,
            };
            let record = spec.record && sc.kind == RoadKind::BumpRight;
            let rec = run_episode(plant, c.as_mut(), episode, record)?;
            table
                .entry(sc.name.into())
                .or_default()
                .insert(label.clone(), rec.summary.metrics.values());
            if record {
                bump_right.push(rec);
            }
        }
    }
    Ok((table, bump_right))
}
