//! `hisrl paper`: the paper's study end to end on `his-paper` — the passive car, the HIS, the
//! HIS with the QNN trained for the paper's objective (the emulator trainer, bump position cost)
//! and, beside it, the HIS with the PPO comfort QNN — on `bump-both`, `bump-right` (10 cm,
//! 15 m/s) and a class-C random road; peak displacements beside the paper's own numbers
//! (Figs 11–15), ISO 2631 comfort, plots in the style of the paper's figures and a `paper.md`
//! report.
//!
//! Absolute heights: the paper reports peaks as absolute heights but gives no static heights.
//! We anchor them on the passive car: the static body and wheel heights are chosen so that our
//! passive `bump-both` peaks equal the paper's (0.73 m, 0.30 m); every other number in the
//! "absolute" columns is then a prediction, and the displacement columns need no anchor.
use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use hisrl::envs::controllers::{Controller, Passive};
use hisrl::envs::env::{env_config, EnvConfig, EpisodeSpec, HalfCarEnv, RoadKind};
use hisrl::envs::evaluate::{run_episode, EpisodeRecord};
use hisrl::envs::policy::QnnPolicy;
use hisrl::envs::roads::Iso8608Class;
use hisrl::plot::{line_chart, Chart, Series};
use serde::Serialize;

use super::compare::metric_map;
use super::controllers::{load_policy_file, policy_env, policy_path};
use super::output::{create_dir, to_json, write_json, Written};
use super::paper_sensitivity::{run_sensitivity, sensitivity_markdown};
use super::train::{self, TrainArgs};
use super::CliError;

/// Arguments of `hisrl paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// The HIS + PPO comfort controller: a policy file or checkpoint directory trained on
    /// HisPaper-Active-v0.
    #[arg(long, default_value = "checkpoints/ppo-his")]
    policy: PathBuf,
    /// The HIS + QNN trained for the paper's objective (bump position cost, e.g. by the
    /// emulator trainer): a policy file or checkpoint directory of an env on `his-paper` with
    /// active strut forces; run on the env it pins, under each scenario.
    #[arg(long, default_value = "checkpoints/emulator-paper")]
    paper_policy: PathBuf,
    /// Train a fresh controller first (PPO, the recipe of checkpoints/ppo-his — the
    /// passive-car config on HisPaper-Active-v0 — into `--out`/train) and use it instead of
    /// `--policy`.
    #[arg(long)]
    train: bool,
    /// With `--train`: replace a previous training run in `--out`/train.
    #[arg(long, requires = "train")]
    force: bool,
    /// Output directory (created).
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// Print paper.json's object on stdout.
    #[arg(long)]
    json: bool,
}

/// The configurations of the study, in order: the paper's three, then the PPO comfort QNN.
pub const CONFIGS: [&str; 4] = ["passive", "HIS", "HIS + QNN", "HIS + PPO"];

/// One row of the paper's peak table.
#[derive(Clone, Copy, Debug)]
pub struct PaperPeak {
    /// What it is, as the paper names it.
    pub label: &'static str,
    /// Scenario.
    pub scenario: &'static str,
    /// Our metric.
    pub metric: &'static str,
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
        metric: "peak_body",
        body: true,
        paper: [0.73, 0.70, 0.67],
    },
    PaperPeak {
        label: "body, right wheel (Fig 12)",
        scenario: "bump-right",
        metric: "peak_body",
        body: true,
        paper: [0.70, 0.67, 0.66],
    },
    PaperPeak {
        label: "wheel, both wheels (Fig 13)",
        scenario: "bump-both",
        metric: "peak_wheel_r",
        body: false,
        paper: [0.30, 0.27, 0.23],
    },
    PaperPeak {
        label: "right wheel, right only (Fig 14)",
        scenario: "bump-right",
        metric: "peak_wheel_r",
        body: false,
        paper: [0.29, 0.25, 0.22],
    },
    PaperPeak {
        label: "left wheel, right only (Fig 15)",
        scenario: "bump-right",
        metric: "peak_wheel_l",
        body: false,
        paper: [0.24, 0.23, 0.21],
    },
];

/// Metrics per scenario and configuration.
pub type Results = BTreeMap<String, BTreeMap<String, BTreeMap<String, f64>>>;

/// One row of our peak table.
#[derive(Clone, Debug, Serialize)]
pub struct PeakRow {
    /// What it is.
    pub label: String,
    /// The paper's values [m].
    pub paper: [f64; 3],
    /// Our peaks, anchored to the paper's absolute heights, per [`CONFIGS`] [m].
    pub ours_absolute: [f64; 4],
    /// Our peak displacements from static equilibrium, per [`CONFIGS`] [m].
    pub ours_displacement: [f64; 4],
    /// The paper's changes vs passive (HIS, HIS + QNN) [–].
    pub paper_change: [f64; 2],
    /// Ours (HIS, HIS + QNN, HIS + PPO) [–].
    pub ours_change: [f64; 3],
    /// HIS + QNN vs HIS: the paper's, ours, and ours for HIS + PPO (absolute heights) [–].
    pub qnn_vs_his: [f64; 3],
}

fn value(results: &Results, scenario: &str, config: &str, metric: &str) -> f64 {
    results
        .get(scenario)
        .and_then(|s| s.get(config))
        .and_then(|m| m.get(metric))
        .copied()
        .unwrap_or(f64::NAN)
}

/// The peak table: static heights anchored on the passive `bump-both` peaks (body and wheel),
/// then every row in absolute heights beside the paper's, and changes vs passive.
pub fn peak_table(results: &Results) -> Vec<PeakRow> {
    let anchor_body = PAPER_PEAKS[0].paper[0] - value(results, "bump-both", "passive", "peak_body");
    let anchor_wheel =
        PAPER_PEAKS[2].paper[0] - value(results, "bump-both", "passive", "peak_wheel_r");
    PAPER_PEAKS
        .iter()
        .map(|p| {
            let d: [f64; 4] =
                std::array::from_fn(|i| value(results, p.scenario, CONFIGS[i], p.metric));
            let h = if p.body { anchor_body } else { anchor_wheel };
            let abs: [f64; 4] = std::array::from_fn(|i| h + d[i]);
            PeakRow {
                label: p.label.into(),
                paper: p.paper,
                ours_absolute: abs,
                ours_displacement: d,
                paper_change: [p.paper[1] / p.paper[0] - 1.0, p.paper[2] / p.paper[0] - 1.0],
                ours_change: std::array::from_fn(|i| abs[i + 1] / abs[0] - 1.0),
                qnn_vs_his: [
                    p.paper[2] / p.paper[1] - 1.0,
                    abs[2] / abs[1] - 1.0,
                    abs[3] / abs[1] - 1.0,
                ],
            }
        })
        .collect()
}

fn direction(x: f64) -> &'static str {
    if x < -0.005 {
        "lower"
    } else if x > 0.005 {
        "higher"
    } else {
        "about equal"
    }
}

/// The report (markdown) from the results and the peak table.
pub fn report(results: &Results, peaks: &[PeakRow], paper_policy: &str, ppo: &str) -> String {
    let mut s = String::from("# The paper's study, reproduced with hisrl\n\n");
    s += &format!(
        "Passive car (`passive` preset), HIS (`his-paper`, 1 atm, no dampers, zero actuator force), HIS + QNN (`his-paper` with ±2 kN strut forces from the QNN `{paper_policy}`, trained for what the paper trained for: body and wheel positions on the bump, through a learned plant emulator, eq 21) and, beside them, HIS + PPO (the same HIS with the QNN `{ppo}`, trained by PPO for ISO 2631 comfort on random roads), on the paper's 10 cm bump at 15 m/s under both wheels and under the right wheel, and on a class-C random road (held-out seed 10⁹, 10 s). Every run starts in static equilibrium (the settled state the paper plots from t = 3 s on), the bump arrives at 0.5 s.\n\n"
    );
    s += "## Peak overshoot (the paper's Figs 11–15)\n\n";
    s += "Absolute heights are anchored: the static body and wheel heights are set so that our passive `bump-both` peaks equal the paper's 0.73 m and 0.30 m; every other absolute number is a prediction. Displacements are from static equilibrium.\n\n";
    s += "| peak | paper passive / HIS / HIS+QNN [m] | ours passive / HIS / HIS+QNN / HIS+PPO [m] | ours displacement [mm] | HIS, HIS+QNN vs passive: paper | ours | HIS+QNN vs HIS: paper / ours (HIS+PPO vs HIS) |\n|---|---|---|---|---|---|---|\n";
    for r in peaks {
        s += &format!(
            "| {} | {:.2} / {:.2} / {:.2} | {:.3} / {:.3} / {:.3} / {:.3} | {:.1} / {:.1} / {:.1} / {:.1} | {:+.1} % / {:+.1} % | {:+.1} % / {:+.1} % | {:+.1} % / {:+.1} % ({:+.1} %) |\n",
            r.label,
            r.paper[0], r.paper[1], r.paper[2],
            r.ours_absolute[0], r.ours_absolute[1], r.ours_absolute[2], r.ours_absolute[3],
            1e3 * r.ours_displacement[0], 1e3 * r.ours_displacement[1], 1e3 * r.ours_displacement[2], 1e3 * r.ours_displacement[3],
            100.0 * r.paper_change[0], 100.0 * r.paper_change[1],
            100.0 * r.ours_change[0], 100.0 * r.ours_change[1],
            100.0 * r.qnn_vs_his[0], 100.0 * r.qnn_vs_his[1], 100.0 * r.qnn_vs_his[2],
        );
    }
    s += "\n## Comfort (ISO 2631) and travel\n\n| scenario | metric | passive | HIS | HIS + QNN | HIS + PPO |\n|---|---|---|---|---|---|\n";
    for scenario in ["bump-both", "bump-right", "road-C"] {
        for metric in [
            "rms_acc_w",
            "vdv_w",
            "rms_roll_acc_w",
            "max_travel",
            "contact_loss_frac",
            "cavitation_frac",
        ] {
            s += &format!("| {scenario} | `{metric}` |");
            for c in CONFIGS {
                s += &format!(" {:.4} |", value(results, scenario, c, metric));
            }
            s += "\n";
        }
    }
    s += "\n## Where we agree with the paper, and where not\n\n";
    let mut agree = Vec::new();
    let mut differ = Vec::new();
    for r in peaks {
        for (k, what) in [
            (0, "HIS vs passive"),
            (1, "HIS + QNN vs passive"),
            (2, "HIS + QNN vs HIS"),
        ] {
            let (p, o) = match k {
                2 => (r.qnn_vs_his[0], r.qnn_vs_his[1]),
                _ => (r.paper_change[k], r.ours_change[k]),
            };
            let line = format!(
                "{}, {what}: paper {} ({:+.1} %), ours {} ({:+.1} %)",
                r.label,
                direction(p),
                100.0 * p,
                direction(o),
                100.0 * o
            );
            if direction(p) == direction(o) {
                agree.push(line);
            } else {
                differ.push(line);
            }
        }
    }
    s += "Agree in direction:\n\n";
    for l in &agree {
        s += &format!("- {l}\n");
    }
    if agree.is_empty() {
        s += "- none\n";
    }
    s += "\nDiffer:\n\n";
    for l in &differ {
        s += &format!("- {l}\n");
    }
    if differ.is_empty() {
        s += "- none\n";
    }
    let his_acc = value(results, "road-C", "HIS", "rms_acc_w")
        / value(results, "road-C", "passive", "rms_acc_w")
        - 1.0;
    let ppo_acc = value(results, "road-C", "HIS + PPO", "rms_acc_w")
        / value(results, "road-C", "HIS", "rms_acc_w")
        - 1.0;
    let qnn_acc = value(results, "road-C", "HIS + QNN", "rms_acc_w")
        / value(results, "road-C", "HIS", "rms_acc_w")
        - 1.0;
    let cav = value(results, "bump-right", "HIS", "cavitation_frac");
    let body_higher = peaks
        .iter()
        .filter(|r| r.label.starts_with("body"))
        .all(|r| r.ours_change[0] > 0.0);
    let body_sentence = if body_higher {
        "A stiff suspension transmits the bump to the body, so the HIS body peaks come out higher than the passive car's, where the paper has them lower."
    } else {
        "Even so the HIS body peaks come out below the passive car's, as in the paper."
    };
    s += &format!(
        "\nWhy. The paper's circuit is closed at 1 atm without dampers; with the fluid's compressibility and entrained air modelled (`physics.md`), it is soft for the first millimetre of stroke and liquid-stiff after it, so the HIS car rides on a much stiffer suspension than the passive car: on the class-C road its weighted heave acceleration is {:+.0} % against the passive car, and under the one-sided bump the falling chambers cavitate ({:.1} % of the time at the pressure floor). {body_sentence} The paper does not say what its QNN actuates; here both QNNs add ±2 kN strut forces. HIS + QNN learned them for the bump's position peaks (the paper's objective, under the right wheel only) and changes the HIS's random-road comfort by {:+.0} %; HIS + PPO learned them for comfort on random roads (not for bump peaks) and changes it by {:+.0} %. The paper's absolute heights depend on static heights it does not give, so only the anchored comparison and the changes are meaningful.\n",
        100.0 * his_acc,
        100.0 * cav,
        100.0 * qnn_acc,
        100.0 * ppo_acc
    );
    s += "\nPlots: `body_bump_both.png` (Fig 11), `body_bump_right.png` (Fig 12), `wheel_bump_both.png` (Fig 13), `right_wheel_bump_right.png` (Fig 14), `left_wheel_bump_right.png` (Fig 15), `body_acc_road.png` (random road).\n";
    s
}

/// One recorded run of `ctl` on `env_id` under scenario `kind` (bumps: 3 s, bump at 0.5 s;
/// road: 10 s of class C on held-out seed 10⁹).
fn run(env_id: &str, kind: RoadKind, ctl: &mut dyn Controller) -> Result<EpisodeRecord, CliError> {
    run_with(env_config(env_id, &[])?, None, kind, ctl)
}

/// [`run`] on `HisPaper-Active-v0` with another suspension (a preset name or `.toml` path).
pub fn run_on(
    suspension: &str,
    kind: RoadKind,
    ctl: &mut dyn Controller,
) -> Result<EpisodeRecord, CliError> {
    run_with(
        env_config("HisPaper-Active-v0", &[])?,
        Some(suspension),
        kind,
        ctl,
    )
}

/// One run of `ctl` on `cfg` turned into the scenario `kind` (road, speed, bump, length).
fn run_with(
    mut cfg: EnvConfig,
    suspension: Option<&str>,
    kind: RoadKind,
    ctl: &mut dyn Controller,
) -> Result<EpisodeRecord, CliError> {
    if let Some(s) = suspension {
        cfg.suspension = s.to_string();
    }
    cfg.road.kind = kind;
    cfg.road.speed = [15.0, 15.0];
    cfg.road.classes = vec![Iso8608Class::C];
    cfg.episode.initial_noise = 0.0;
    if kind != RoadKind::Road {
        cfg.episode.seconds = 3.0;
        cfg.road.bump_height = 0.1;
        cfg.road.bump_time = 0.5;
    }
    let mut env = HalfCarEnv::new(cfg)?;
    let spec = EpisodeSpec {
        class: Iso8608Class::C,
        speed: 15.0,
        road_seed: 1_000_000_000,
    };
    Ok(run_episode(&mut env, ctl, spec, true)?)
}

/// The env config and the loaded policy of the paper-objective QNN `file`: the env it pins
/// ([`policy_env`]), which must be `his-paper` with active strut forces like the HIS runs (its
/// observation may differ, e.g. the full state), and the policy checked against it.
fn paper_objective_policy(
    file: &std::path::Path,
    his_env: &HalfCarEnv,
) -> Result<(EnvConfig, QnnPolicy), CliError> {
    let env = policy_env(&load_policy_file(file)?, file, None, &[], false)?;
    let (cfg, his) = (env.config(), his_env.config());
    if cfg.suspension != his.suspension || cfg.action != his.action {
        return Err(CliError::Config(hisrl::envs::ConfigError::Override {
            entry: format!("--paper-policy {}", file.display()),
            reason: format!(
                "trained on suspension {:?} with {:?}; the study runs {:?} with {:?}",
                cfg.suspension, cfg.action, his.suspension, his.action
            ),
        }));
    }
    let qnn = QnnPolicy::load_for(file, &env).map_err(CliError::Policy)?;
    Ok((cfg.clone(), qnn))
}

/// Runs `hisrl paper`.
pub fn run_paper(args: PaperArgs) -> Result<(), CliError> {
    let policy_arg = if args.train {
        let out = args.out.join("train");
        train::run(TrainArgs::for_paper(out.clone(), args.force))?;
        out.join("checkpoints/ppo-his")
    } else {
        args.policy.clone()
    };
    let file = policy_path(&policy_arg)?;
    let his_env = HalfCarEnv::new(env_config("HisPaper-Active-v0", &[])?)?;
    let mut ppo = QnnPolicy::load_for(&file, &his_env).map_err(CliError::Policy)?;
    let paper_file = policy_path(&args.paper_policy)?;
    let (paper_cfg, mut paper_qnn) = paper_objective_policy(&paper_file, &his_env)?;
    let passive_env = HalfCarEnv::new(env_config("Passive-Active-v0", &[])?)?;
    let mut results: Results = BTreeMap::new();
    let mut records: BTreeMap<String, Vec<EpisodeRecord>> = BTreeMap::new();
    for (kind, name) in [
        (RoadKind::BumpBoth, "bump-both"),
        (RoadKind::BumpRight, "bump-right"),
        (RoadKind::Road, "road-C"),
    ] {
        let mut recs = Vec::new();
        let mut p = Passive::new(&passive_env);
        recs.push(run("Passive-Active-v0", kind, &mut p)?);
        let mut h = Passive::new(&his_env);
        recs.push(run("HisPaper-Active-v0", kind, &mut h)?);
        recs.push(run_with(paper_cfg.clone(), None, kind, &mut paper_qnn)?);
        recs.push(run("HisPaper-Active-v0", kind, &mut ppo)?);
        let m = results.entry(name.into()).or_default();
        for (c, r) in CONFIGS.iter().zip(&recs) {
            m.insert((*c).into(), metric_map(&r.summary.metrics));
        }
        records.insert(name.into(), recs);
    }
    let peaks = peak_table(&results);
    let mut md = report(
        &results,
        &peaks,
        &paper_file.display().to_string(),
        &file.display().to_string(),
    );
    create_dir(&args.out)?;
    let sensitivity = run_sensitivity(&args.out, &his_env, &mut ppo, &results)?;
    md.push_str(&sensitivity_markdown(&sensitivity));
    let mut written = Written::default();
    written.push(args.out.join("sensitivity.png"));
    let json = serde_json::json!({
        "policy": file,
        "paper_policy": paper_file,
        "paper_peaks": peaks,
        "results": results,
        "sensitivity": sensitivity,
    });
    let path = args.out.join("paper.json");
    write_json(&path, &json, "paper")?;
    written.push(path);
    let path = args.out.join("paper.md");
    std::fs::write(&path, &md).map_err(|source| CliError::Io {
        path: path.clone(),
        source,
    })?;
    written.push(path);
    type Pick = fn(&hisrl::envs::scenario::TrajectoryRow) -> f64;
    let figures: [(&str, &str, &str, &str, Pick); 6] = [
        (
            "body_bump_both.png",
            "bump-both",
            "body heave, both wheels over the bump (Fig 11)",
            "body heave x_s [mm]",
            |r| 1e3 * r.heave[0],
        ),
        (
            "body_bump_right.png",
            "bump-right",
            "body heave, right wheel over the bump (Fig 12)",
            "body heave x_s [mm]",
            |r| 1e3 * r.heave[0],
        ),
        (
            "wheel_bump_both.png",
            "bump-both",
            "wheel heave, both wheels over the bump (Fig 13)",
            "wheel heave x_ur [mm]",
            |r| 1e3 * r.heave[3],
        ),
        (
            "right_wheel_bump_right.png",
            "bump-right",
            "right wheel, right wheel over the bump (Fig 14)",
            "right wheel heave x_ur [mm]",
            |r| 1e3 * r.heave[3],
        ),
        (
            "left_wheel_bump_right.png",
            "bump-right",
            "left wheel, right wheel over the bump (Fig 15)",
            "left wheel heave x_ul [mm]",
            |r| 1e3 * r.heave[2],
        ),
        (
            "body_acc_road.png",
            "road-C",
            "body heave acceleration, class-C road at 15 m/s",
            "body acceleration ẍ_s [m/s²]",
            |r| r.signals.acc_body,
        ),
    ];
    for (png, scenario, title, y, pick) in figures {
        let recs = &records[scenario];
        let series = CONFIGS
            .iter()
            .zip(recs)
            .enumerate()
            .map(|(i, (c, r))| {
                let pts: Vec<(f64, f64)> = r
                    .rows
                    .iter()
                    .filter(|row| scenario != "road-C" || row.t <= 3.0)
                    .map(|row| (row.t, pick(row)))
                    .collect();
                if i == 1 {
                    Series::dashed((*c).to_string(), pts)
                } else {
                    Series::solid((*c).to_string(), pts)
                }
            })
            .collect();
        let path = args.out.join(png);
        line_chart(
            &path,
            &Chart {
                title: title.into(),
                x_label: "time [s]".into(),
                y_label: y.into(),
                series,
                log_x: false,
                log_y: false,
            },
        )?;
        written.push(path);
    }
    if args.json {
        println!("{}", to_json(&json, "paper")?);
    } else {
        print!("{md}");
    }
    written.report();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn results(peaks: [[f64; 3]; 4]) -> Results {
        // peaks[config] = [peak_body, peak_wheel_l, peak_wheel_r], same in both scenarios
        let mut r: Results = BTreeMap::new();
        for s in ["bump-both", "bump-right", "road-C"] {
            for (c, p) in CONFIGS.iter().zip(peaks) {
                let m = r
                    .entry(s.into())
                    .or_default()
                    .entry((*c).into())
                    .or_default();
                m.insert("peak_body".into(), p[0]);
                m.insert("peak_wheel_l".into(), p[1]);
                m.insert("peak_wheel_r".into(), p[2]);
                m.insert("rms_acc_w".into(), 1.0);
            }
        }
        r
    }

    #[test]
    fn absolute_heights_are_anchored_on_the_passive_bump_both_peaks() {
        let t = peak_table(&results([
            [0.05, 0.10, 0.12],
            [0.04, 0.09, 0.11],
            [0.03, 0.08, 0.10],
            [0.045, 0.095, 0.115],
        ]));
        assert_eq!(t.len(), 5);
        // body anchor 0.73 − 0.05, wheel anchor 0.30 − 0.12
        assert!((t[0].ours_absolute[0] - 0.73).abs() < 1e-12);
        assert!((t[0].ours_absolute[1] - 0.72).abs() < 1e-12);
        assert!((t[2].ours_absolute[0] - 0.30).abs() < 1e-12);
        assert!(
            (t[4].ours_absolute[2] - (0.18 + 0.08)).abs() < 1e-12,
            "left wheel row"
        );
        // changes vs passive: HIS first, then HIS + QNN, then HIS + PPO
        assert!((t[0].ours_change[0] - (0.72 / 0.73 - 1.0)).abs() < 1e-12);
        assert!((t[0].ours_change[1] - (0.71 / 0.73 - 1.0)).abs() < 1e-12);
        assert!((t[0].ours_change[2] - (0.725 / 0.73 - 1.0)).abs() < 1e-12);
        assert!((t[0].paper_change[0] - (0.70 / 0.73 - 1.0)).abs() < 1e-12);
        // HIS + PPO against the HIS
        assert!((t[0].qnn_vs_his[2] - (0.725 / 0.72 - 1.0)).abs() < 1e-12);
        assert_eq!(t[1].ours_displacement, [0.05, 0.04, 0.03, 0.045]);
    }

    #[test]
    fn the_report_sorts_rows_by_agreement_in_direction() {
        // lower peaks with HIS and QNN, as the paper: every row agrees
        let four = [
            [0.05, 0.10, 0.12],
            [0.04, 0.09, 0.11],
            [0.03, 0.08, 0.10],
            [0.06, 0.11, 0.13],
        ];
        let md = report(&results(four), &peak_table(&results(four)), "p", "q");
        let differ = md.split("Differ:").nth(1).unwrap();
        assert!(differ.trim_start().starts_with("- none"), "{md}");
        // higher HIS peaks than passive: the HIS rows differ
        let r = results([
            [0.05, 0.10, 0.12],
            [0.08, 0.15, 0.16],
            [0.03, 0.08, 0.10],
            [0.03, 0.08, 0.10],
        ]);
        let md = report(&r, &peak_table(&r), "p", "q");
        let differ = md.split("Differ:").nth(1).unwrap();
        assert!(differ.contains("HIS vs passive: paper lower"), "{md}");
        assert!(md.contains("| body, right wheel (Fig 12) | 0.70 / 0.67 / 0.66 |"));
    }
}
