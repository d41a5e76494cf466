//! The paper's study (`hisrl paper`) on `his-paper`: the passive car, the HIS, the HIS with the
//! QNN trained for the paper's objective (the emulator trainer, bump position cost) and, beside
//! it, the HIS with the PPO comfort QNN — on `bump-both`, `bump-right` (the paper's 10 cm bump
//! at 15 m/s) and a class-C test road; the peak table against the paper's Figs 11–15 and the
//! sensitivity of its claims to the values it does not give.
pub mod peaks;
pub mod runs;
pub mod sensitivity;

use std::collections::BTreeMap;
use std::path::PathBuf;

use hisrl_envs::controllers::Uncontrolled;
use hisrl_envs::env::{env_config, EnvConfig, HalfCarEnv, RoadKind};
use hisrl_envs::evaluate::EpisodeRecord;
use hisrl_envs::physics::SuspensionConfig;
use hisrl_envs::policy::QnnPolicy;
use serde::Serialize;

use crate::controllers::{load_policy_file, policy_env, policy_path};
use crate::held_out::metric_map;
use crate::StudyError;
pub use peaks::{peak_table, value, PeakRow, Results, CONFIGS, PAPER_PEAKS};
pub use runs::{paper_run, ROAD_SECONDS};
pub use sensitivity::{sensitivity, SensitivityRow};

/// The env of the HIS runs.
pub const HIS_ENV: &str = "HisPaper-Active-v0";

/// The env of the passive-car runs.
pub const PASSIVE_CAR_ENV: &str = "Passive-Active-v0";

/// The shipped HIS + PPO comfort controller.
pub const DEFAULT_PPO: &str = "checkpoints/ppo-his";

/// The shipped HIS + QNN controller trained for the paper's objective.
pub const DEFAULT_PAPER_POLICY: &str = "checkpoints/emulator-paper";

/// The study's scenarios, as its results name them.
pub const PAPER_SCENARIOS: [(RoadKind, &str); 3] = [
    (RoadKind::BumpBoth, "bump-both"),
    (RoadKind::BumpRight, "bump-right"),
    (RoadKind::Road, "road-C"),
];

/// What to run.
#[derive(Clone, Debug)]
pub struct PaperSpec {
    /// The HIS + PPO comfort controller (a policy file or checkpoint directory on
    /// [`HIS_ENV`]).
    pub ppo: PathBuf,
    /// The HIS + QNN trained for the paper's objective (an env on `his-paper` with active
    /// strut forces); run on the env it pins, under each scenario.
    pub paper_policy: PathBuf,
}

/// The result of [`paper`]; serialises as `paper.json`.
#[derive(Clone, Debug, Serialize)]
pub struct PaperReport {
    /// The policy file of "HIS + PPO".
    pub policy: PathBuf,
    /// The policy file of "HIS + QNN".
    pub paper_policy: PathBuf,
    /// Our peaks beside the paper's.
    pub paper_peaks: Vec<PeakRow>,
    /// Per scenario, per configuration: metric → value.
    pub results: Results,
    /// The sensitivity rows.
    pub sensitivity: Vec<SensitivityRow>,
    /// Per scenario: the recorded runs, in [`CONFIGS`] order.
    #[serde(skip)]
    pub records: BTreeMap<String, Vec<EpisodeRecord>>,
    /// The suspensions of the sensitivity rows, in row order.
    #[serde(skip)]
    pub variants: Vec<SuspensionConfig>,
}

/// The env config and the loaded policy of the paper-objective QNN `path`: the env it pins,
/// which must be `his-paper` with active strut forces like the HIS runs (its observation may
/// differ, e.g. the full state), and the policy checked against it.
fn paper_objective_policy(
    path: &std::path::Path,
    his_env: &HalfCarEnv,
) -> Result<(EnvConfig, QnnPolicy), StudyError> {
    let env = policy_env(
        &load_policy_file(path)?,
        path,
        None,
        &[],
        false,
        &mut Vec::new(),
    )?;
    let (cfg, his) = (env.config(), his_env.config());
    if cfg.suspension != his.suspension || cfg.action != his.action {
        return Err(StudyError::Controller {
            name: format!("--paper-policy {}", path.display()),
            reason: format!(
                "trained on suspension {:?} with {:?}; the study runs {:?} with {:?}",
                cfg.suspension, cfg.action, his.suspension, his.action
            ),
        });
    }
    let qnn = QnnPolicy::load_for(path, &env)?;
    Ok((cfg.clone(), qnn))
}

/// Runs the study `spec`.
pub fn paper(spec: &PaperSpec) -> Result<PaperReport, StudyError> {
    let file = policy_path(&spec.ppo)?;
    let his_cfg = env_config(HIS_ENV, &[])?;
    let car_cfg = env_config(PASSIVE_CAR_ENV, &[])?;
    let his_env = HalfCarEnv::new(his_cfg.clone())?;
    let mut ppo = QnnPolicy::load_for(&file, &his_env)?;
    let paper_file = policy_path(&spec.paper_policy)?;
    let (paper_cfg, mut paper_qnn) = paper_objective_policy(&paper_file, &his_env)?;
    let car_env = HalfCarEnv::new(car_cfg.clone())?;
    let mut results: Results = BTreeMap::new();
    let mut records: BTreeMap<String, Vec<EpisodeRecord>> = BTreeMap::new();
    for (kind, name) in PAPER_SCENARIOS {
        let recs = vec![
            paper_run(
                car_cfg.clone(),
                None,
                kind,
                &mut Uncontrolled::new(&car_env),
            )?,
            paper_run(
                his_cfg.clone(),
                None,
                kind,
                &mut Uncontrolled::new(&his_env),
            )?,
            paper_run(paper_cfg.clone(), None, kind, &mut paper_qnn)?,
            paper_run(his_cfg.clone(), None, kind, &mut ppo)?,
        ];
        let m = results.entry(name.into()).or_default();
        for (c, r) in CONFIGS.iter().zip(&recs) {
            m.insert((*c).into(), metric_map(&r.summary.metrics));
        }
        records.insert(name.into(), recs);
    }
    let (sensitivity, variants) = sensitivity(&his_env, &mut ppo, &results)?;
    Ok(PaperReport {
        policy: file,
        paper_policy: paper_file,
        paper_peaks: peak_table(&results),
        results,
        sensitivity,
        records,
        variants,
    })
}
