//! The paper's study (`hisrl paper`) on `his-paper` and on the retuned `his-classic`: the
//! passive car, the HIS, the HIS with the QNN trained by the paper's method (the emulator
//! trainer, eq 21: the bump position cost, random training bumps), and beside it the
//! HIS with the PPO comfort QNN, skyhook and the H2 reference — on `bump-both`, `bump-right`
//! (the paper's 10 cm bump at 15 m/s, never a training bump) and a class-C test road; the peak
//! tables against the paper's Figs 11–15, which of its claims hold with which controller on
//! which suspension, and the sensitivity of its claims to the values it does not give.
pub mod claims;
pub mod peaks;
pub mod runs;
pub mod sensitivity;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hisrl_control::Uncontrolled;
use hisrl_envs::controller::Controller;
use hisrl_envs::env::{env_config, ActionMode, EnvConfig, RoadKind, SuspensionEnv};
use hisrl_envs::physics::SuspensionConfig;
use hisrl_envs::physics::TyreContact;
use hisrl_envs::policy::QnnPolicy;
use hisrl_envs::runner::EpisodeRecord;
use serde::Serialize;

use crate::factory::{build, load_policy_file, policy_env, policy_path, ControllerName};
use crate::StudyError;
pub use claims::{claims, Claim};
pub use peaks::{peak_table, value, PeakRow, Results, CONFIGS, PAPER_PEAKS, QNN};
pub use runs::{paper_run, ROAD_SECONDS};
pub use sensitivity::{sensitivity, SensitivityRow};

/// The env of the paper's HIS runs.
pub const HIS_ENV: &str = "HisPaper-Active-v0";

/// The env of the retuned HIS's runs.
pub const CLASSIC_ENV: &str = "HisClassic-Active-v0";

/// The env of the passive-car runs.
pub const PASSIVE_CAR_ENV: &str = "Passive-Active-v0";

/// The shipped HIS + PPO comfort controller on `his-paper`.
pub const DEFAULT_PPO: &str = "checkpoints/ppo-his";

/// The shipped HIS + QNN controller trained by the paper's method on `his-paper`.
pub const DEFAULT_PAPER_POLICY: &str = "checkpoints/emulator-paper";

/// The shipped HIS + QNN controller trained by the paper's method on `his-classic`.
pub const DEFAULT_CLASSIC_POLICY: &str = "checkpoints/emulator-classic";

/// The shipped PPO controller on `his-classic` (the default `hisrl train`, on its realistic
/// actuator).
pub const DEFAULT_CLASSIC_PPO: &str = "checkpoints/ppo-default";

/// The study's scenarios, as its results name them.
pub const PAPER_SCENARIOS: [(RoadKind, &str); 3] = [
    (RoadKind::BumpBoth, "bump-both"),
    (RoadKind::BumpRight, "bump-right"),
    (RoadKind::Road, "road-C"),
];

/// What to run.
#[derive(Clone, Debug)]
pub struct PaperSpec {
    /// The HIS + PPO comfort controller on `his-paper` (a policy file or checkpoint directory
    /// on [`HIS_ENV`]).
    pub ppo: PathBuf,
    /// The HIS + QNN trained by the paper's method on `his-paper` (an env on `his-paper` with
    /// active strut forces); run on the env it pins, under each scenario.
    pub paper_policy: PathBuf,
    /// The same on `his-classic`.
    pub classic_policy: PathBuf,
    /// A PPO controller on `his-classic` (any env of it with active strut forces; run on the env
    /// it pins).
    pub classic_ppo: PathBuf,
}

/// One suspension's part of the study.
#[derive(Clone, Debug, Serialize)]
pub struct SuspensionStudy {
    /// The suspension preset.
    pub suspension: String,
    /// The env of its uncontrolled, skyhook and H2 runs.
    pub env: String,
    /// The policy file of "HIS + PPO".
    pub policy: PathBuf,
    /// The policy file of "HIS + QNN (the paper's method)".
    pub paper_policy: PathBuf,
    /// Our peaks beside the paper's.
    pub paper_peaks: Vec<PeakRow>,
    /// Per scenario, per configuration ([`CONFIGS`]): metric → value.
    pub results: Results,
    /// Per scenario: the recorded runs, in [`CONFIGS`] order.
    #[serde(skip)]
    pub records: BTreeMap<String, Vec<EpisodeRecord>>,
}

/// The result of [`paper`]; serialises as `paper.json`.
#[derive(Clone, Debug, Serialize)]
pub struct PaperReport {
    /// The study on the paper's `his-paper`.
    #[serde(flatten)]
    pub his_paper: SuspensionStudy,
    /// The study on the retuned `his-classic`.
    pub his_classic: SuspensionStudy,
    /// The paper's claims: per suspension and controller, whether each holds.
    pub claims: Vec<Claim>,
    /// The sensitivity rows.
    pub sensitivity: Vec<SensitivityRow>,
    /// The suspensions of the sensitivity rows, in row order.
    #[serde(skip)]
    pub variants: Vec<SuspensionConfig>,
}

/// The env config and the loaded policy `path` (`what` names it in errors): the env it pins,
/// which must run `his_env`'s suspension, and with `same_action` its actions too (its
/// observation may differ, e.g. the full state).
fn pinned_policy(
    path: &Path,
    what: &str,
    his_env: &SuspensionEnv,
    same_action: bool,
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
    let active = cfg.action.mode == ActionMode::Active;
    if cfg.suspension != his.suspension || !active || (same_action && cfg.action != his.action) {
        return Err(StudyError::Controller {
            name: format!("{what} {}", path.display()),
            reason: format!(
                "trained on suspension {:?} with {:?}; the study runs {:?} with {:?}",
                cfg.suspension, cfg.action, his.suspension, his.action
            ),
        });
    }
    let qnn = QnnPolicy::load_for(path, &env)?;
    Ok((cfg.clone(), qnn))
}

/// The controllers of one suspension's study beside the passive car and the HIS.
struct Controllers {
    /// The paper's method: its env and policy.
    qnn: (EnvConfig, QnnPolicy),
    /// PPO: its env and policy.
    ppo: (EnvConfig, QnnPolicy),
}

/// Every configuration of [`CONFIGS`] on every scenario, on `his_env`'s suspension.
fn study(
    his_env: &SuspensionEnv,
    car_cfg: &EnvConfig,
    ctl: &mut Controllers,
    files: (PathBuf, PathBuf),
) -> Result<SuspensionStudy, StudyError> {
    let his_cfg = his_env.config().clone();
    let car_env = SuspensionEnv::new(car_cfg.clone())?;
    let mut skyhook = build(&ControllerName::Skyhook, his_env, None)?;
    let mut h2 = build(&ControllerName::H2Matched, his_env, None)?;
    let mut results: Results = BTreeMap::new();
    let mut records: BTreeMap<String, Vec<EpisodeRecord>> = BTreeMap::new();
    for (kind, name) in PAPER_SCENARIOS {
        let runs: [(&EnvConfig, &mut dyn Controller); 6] = [
            (car_cfg, &mut Uncontrolled::new(&car_env)),
            (&his_cfg, &mut Uncontrolled::new(his_env)),
            (&ctl.qnn.0, &mut ctl.qnn.1),
            (&ctl.ppo.0, &mut ctl.ppo.1),
            (&his_cfg, skyhook.as_mut()),
            (&his_cfg, h2.as_mut()),
        ];
        let mut recs = Vec::with_capacity(runs.len());
        for (cfg, c) in runs {
            recs.push(paper_run(cfg.clone(), None, kind, c)?);
        }
        let m = results.entry(name.into()).or_default();
        for (c, r) in CONFIGS.iter().zip(&recs) {
            m.insert((*c).into(), r.summary.metrics.values());
        }
        records.insert(name.into(), recs);
    }
    Ok(SuspensionStudy {
        suspension: his_cfg.suspension.clone(),
        env: his_cfg.id.clone(),
        policy: files.0,
        paper_policy: files.1,
        paper_peaks: peak_table(&results),
        results,
        records,
    })
}

/// `cfg` on the paper's point-follower tyre (`road.contact = "point"`): the study reproduces
/// the paper's model, whose tyre touches the road at a point, where every other command feels
/// the road through the tyre's footprint (`docs/road.md#the-tyres-footprint`).
pub(crate) fn point_contact(mut cfg: EnvConfig) -> EnvConfig {
    cfg.road.contact = Some(TyreContact::Point);
    cfg
}

/// Runs the study `spec`.
pub fn paper(spec: &PaperSpec) -> Result<PaperReport, StudyError> {
    let car_cfg = point_contact(env_config(PASSIVE_CAR_ENV, &[])?);
    let his_env = SuspensionEnv::new(point_contact(env_config(HIS_ENV, &[])?))?;
    let ppo_file = policy_path(&spec.ppo)?;
    let ppo = QnnPolicy::load_for(&ppo_file, &his_env)?;
    let paper_file = policy_path(&spec.paper_policy)?;
    let mut paper_ctl = Controllers {
        qnn: pinned_policy(&paper_file, "--paper-policy", &his_env, true)?,
        ppo: (his_env.config().clone(), ppo),
    };
    let his_paper = study(
        &his_env,
        &car_cfg,
        &mut paper_ctl,
        (ppo_file, paper_file.clone()),
    )?;
    let classic_env = SuspensionEnv::new(point_contact(env_config(CLASSIC_ENV, &[])?))?;
    let classic_file = policy_path(&spec.classic_policy)?;
    let classic_ppo_file = policy_path(&spec.classic_ppo)?;
    let mut classic_ctl = Controllers {
        qnn: pinned_policy(&classic_file, "--classic-policy", &classic_env, true)?,
        ppo: pinned_policy(&classic_ppo_file, "--classic-ppo", &classic_env, false)?,
    };
    let his_classic = study(
        &classic_env,
        &car_cfg,
        &mut classic_ctl,
        (classic_ppo_file, classic_file),
    )?;
    let (qnn_cfg, qnn) = &mut paper_ctl.qnn;
    let (sensitivity, variants) = sensitivity(&his_env, qnn_cfg, qnn, &his_paper.results)?;
    Ok(PaperReport {
        claims: [&his_paper, &his_classic]
            .into_iter()
            .flat_map(claims)
            .collect(),
        his_paper,
        his_classic,
        sensitivity,
        variants,
    })
}
