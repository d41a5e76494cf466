//! [`grid`]: the study itself, read top to bottom: the nominal env, the controllers designed on
//! it, one parallel task per controller over every cell, then each cell's statistics and notes.
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use hisrl_envs::controller::Controller;
use hisrl_envs::env::{CarKind, EnvConfig, RoadKind, SuspensionEnv, PAYLOAD_MASS};
use hisrl_envs::policy::PolicyFile;
use rayon::prelude::*;

use super::cells::{cell_env, cell_plans, check_axes, nominal_env, CellPlan, PASSIVE_CAR_PRESET};
use super::NOMINAL;
use super::{GridCell, GridReport, GridSpec, NamedPerturbation, NominalReport, Perturbation};
use crate::factory::{self, ControllerName, PASSIVE_CAR, UNCONTROLLED};
use crate::held_out::{run_roads, RoadRuns};
use crate::StudyError;

/// Runs the grid `spec`; `progress(done, total)` is called after each controller's cell (from
/// the worker threads).
pub fn grid(
    spec: &GridSpec,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<GridReport, StudyError> {
    check_axes(spec)?;
    let mut notes: Vec<String> = spec.roads.warning().into_iter().collect();
    let (nominal, like, env_overrides) = nominal_env(spec, &mut notes)?;
    note_the_env(spec, &nominal, &mut notes);
    let cfg = nominal.config().clone();
    let roster = Roster::design(spec, &nominal, like.as_ref(), &mut notes)?;

    let plans = cell_plans(spec);
    let seeds = road_seeds(spec, &cfg, NOMINAL.0, NOMINAL.1);
    let results = run_cells(spec, &nominal, &plans, &roster.names, roster.ctls, progress)?;

    let seed = spec.roads.bootstrap_seed();
    let mut cells = Vec::new();
    for (plan, runs) in plans.iter().zip(results) {
        let cell = cell_report(spec, &cfg, plan, &roster.names, &roster.labels, runs, seed)?;
        if let Some(p) = &plan.perturbation {
            note_unchanged(p, &cell, &nominal, &roster.names, &mut notes);
        }
        cells.push(cell);
    }
    Ok(GridReport {
        env: cfg.id.clone(),
        env_overrides,
        episodes: spec.roads.episodes(),
        roads: spec.roads.report(),
        seeds,
        reference: roster.labels[0].clone(),
        order: roster.labels,
        speeds: spec.speeds.clone(),
        classes: spec.classes.clone(),
        nominal: NominalReport {
            class: NOMINAL.0,
            speed: NOMINAL.1,
        },
        perturbations: spec.perturbations.clone(),
        cells,
        notes,
    })
}

/// The notes on the nominal env: how the full car carries a payload, and that the grid runs
/// random roads whatever the env's own road.
fn note_the_env(spec: &GridSpec, nominal: &SuspensionEnv, notes: &mut Vec<String>) {
    let full_car = nominal.plant().kind() == CarKind::FullCar;
    let payload = |p: &NamedPerturbation| matches!(p.perturbation, Perturbation::Payload { .. });
    if full_car && spec.perturbations.iter().any(payload) {
        notes.push(format!(
            "payload on the full car {}: both axles' planes, {} kg and twice the half car's roll \
             inertia at the centre of gravity (the pitch inertia and the front/rear split \
             unchanged: a judgement); its source's \"half on this plane\" is the half car's",
            nominal.config().id,
            2.0 * PAYLOAD_MASS
        ));
    }
    let cfg = nominal.config();
    if cfg.road.kind != RoadKind::Road {
        notes.push(format!(
            "{}'s own road is {}: the grid runs ISO 8608 random roads at its speeds and classes",
            cfg.id,
            serde_json::to_value(cfg.road.kind)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default()
        ));
    }
}

/// The controllers of a grid in report order, `uncontrolled` first, each built (designed) once
/// on the nominal env and run unchanged on every cell.
struct Roster {
    names: Vec<ControllerName>,
    labels: Vec<String>,
    ctls: Vec<Box<dyn Controller>>,
}

impl Roster {
    /// Builds `spec`'s controllers on `nominal`; those that cannot run are skipped with a note.
    fn design(
        spec: &GridSpec,
        nominal: &SuspensionEnv,
        like: Option<&PolicyFile>,
        notes: &mut Vec<String>,
    ) -> Result<Self, StudyError> {
        let cfg = nominal.config();
        let full_car = nominal.plant().kind() == CarKind::FullCar;
        let mut roster = Self {
            names: vec![ControllerName::Uncontrolled],
            labels: vec![UNCONTROLLED.to_string()],
            ctls: vec![factory::build(
                &ControllerName::Uncontrolled,
                nominal,
                like,
            )?],
        };
        for c in &spec.controllers {
            if roster.names.contains(c) {
                continue;
            }
            if *c == ControllerName::PassiveCar && cfg.suspension == PASSIVE_CAR_PRESET {
                notes.push(format!(
                    "skipping {PASSIVE_CAR}: {} is the passive car already",
                    cfg.id
                ));
                continue;
            }
            if *c == ControllerName::PassiveCar && full_car {
                notes.push(format!(
                    "skipping {PASSIVE_CAR}: the half car of Table 1; {} runs the full car",
                    cfg.id
                ));
                continue;
            }
            match factory::build(c, nominal, like) {
                Ok(ctl) => roster.push(c, ctl)?,
                Err(StudyError::Controller { name, reason }) => {
                    notes.push(format!("skipping {name}: {reason}"));
                }
                Err(StudyError::HalfCarOnly(e)) => {
                    notes.push(format!("skipping {}: {e}", c.label()));
                }
                Err(e) => return Err(e),
            }
        }
        Ok(roster)
    }

    /// Adds `ctl` as `name`, labelled `(oracle)` when it reads the true state; a label seen
    /// before is an error.
    fn push(&mut self, name: &ControllerName, ctl: Box<dyn Controller>) -> Result<(), StudyError> {
        let label = if ctl.is_oracle() {
            format!("{} (oracle)", name.label())
        } else {
            name.label()
        };
        if self.labels.contains(&label) {
            return Err(StudyError::DuplicateLabel { label });
        }
        self.names.push(name.clone());
        self.labels.push(label);
        self.ctls.push(ctl);
        Ok(())
    }
}

/// The road seeds of `spec`'s roads on `cfg` at `class` and `speed`.
fn road_seeds(
    spec: &GridSpec,
    cfg: &EnvConfig,
    class: hisrl_envs::roads::Iso8608Class,
    speed: f64,
) -> Vec<u64> {
    spec.roads
        .specs(&{
            let mut c = cfg.clone();
            c.road.classes = vec![class];
            c.road.speed = [speed; 2];
            c
        })
        .iter()
        .map(|s| s.road_seed)
        .collect()
}

/// One controller's runs on one cell, with the fields the cell's perturbation changed.
type CellRun = Result<(RoadRuns, Vec<String>), StudyError>;

/// Every controller on every cell: one task per controller (its state is reset at each
/// episode), on `spec.threads` workers; the results cell by cell, each cell's in controller
/// order.
fn run_cells(
    spec: &GridSpec,
    nominal: &SuspensionEnv,
    plans: &[CellPlan],
    names: &[ControllerName],
    ctls: Vec<Box<dyn Controller>>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Vec<CellRun>>, StudyError> {
    let total = plans.len() * names.len();
    let done = AtomicUsize::new(0);
    let run = |(c, mut ctl): (usize, Box<dyn Controller>)| -> Result<Vec<CellRun>, StudyError> {
        let car = names[c] == ControllerName::PassiveCar;
        Ok(plans
            .iter()
            .map(|plan| {
                let (mut env, changed) = cell_env(nominal, plan, car)?;
                let cell_specs = spec.roads.specs(env.config());
                let runs = run_roads(&mut env, ctl.as_mut(), &cell_specs, false)?;
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                progress(n, total);
                Ok((runs, changed))
            })
            .collect())
    };
    let per_controller: Vec<Result<Vec<CellRun>, StudyError>> = match spec.threads {
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|source| StudyError::Threads { threads: t, source })?
            .install(|| ctls.into_par_iter().enumerate().map(run).collect()),
        None => ctls.into_par_iter().enumerate().map(run).collect(),
    };
    // back to cell-major order: for each cell, every controller
    let mut columns = per_controller
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .map(Vec::into_iter)
        .collect::<Vec<_>>();
    Ok((0..plans.len())
        .map(|_| columns.iter_mut().filter_map(Iterator::next).collect())
        .collect())
}

/// One cell's report from its controllers' runs (in report order): each controller's
/// statistics, its change against the cell's uncontrolled suspension, its early ends.
fn cell_report(
    spec: &GridSpec,
    cfg: &EnvConfig,
    plan: &CellPlan,
    names: &[ControllerName],
    labels: &[String],
    results: Vec<CellRun>,
    seed: u64,
) -> Result<GridCell, StudyError> {
    let mut runs = Vec::new();
    let mut changed = Vec::new();
    let mut changed_car = Vec::new();
    for (name, result) in names.iter().zip(results) {
        let (r, ch) = result?;
        if *name == ControllerName::PassiveCar {
            changed_car = ch;
        } else {
            changed = ch;
        }
        runs.push(r);
    }
    let mut cell = GridCell {
        class: plan.class,
        speed: plan.speed,
        perturbation: plan.perturbation.as_ref().map(|p| p.name.clone()),
        changed,
        changed_passive_car: changed_car,
        seeds: road_seeds(spec, cfg, plan.class, plan.speed),
        controllers: BTreeMap::new(),
        change_vs_uncontrolled: BTreeMap::new(),
        early_terminations: BTreeMap::new(),
        score: crate::score::scores(labels, &runs, seed, &mut Vec::new()),
    };
    for (i, (label, r)) in labels.iter().zip(&runs).enumerate() {
        cell.controllers.insert(label.clone(), r.stats(seed));
        cell.early_terminations
            .insert(label.clone(), r.terminations());
        if i > 0 {
            cell.change_vs_uncontrolled
                .insert(label.clone(), r.change_against(&runs[0], seed));
        }
    }
    Ok(cell)
}

/// The notes of a perturbation `p` that changed nothing on the env or on the passive car.
fn note_unchanged(
    p: &NamedPerturbation,
    cell: &GridCell,
    nominal: &SuspensionEnv,
    names: &[ControllerName],
    notes: &mut Vec<String>,
) {
    let cfg = nominal.config();
    if cell.changed.is_empty() {
        notes.push(format!(
            "{} changes nothing on {}: {} (the cell equals nominal)",
            p.name,
            cfg.id,
            p.perturbation.why_not(nominal.plant_config(), cfg)
        ));
    }
    if names.contains(&ControllerName::PassiveCar) && cell.changed_passive_car.is_empty() {
        notes.push(format!(
            "{} changes nothing on {PASSIVE_CAR}: {}",
            p.name,
            match p.perturbation {
                Perturbation::Fluid { .. } => "it has no HIS fluid".into(),
                _ => "it applies no force and reads no sensor".to_string(),
            }
        ));
    }
}
