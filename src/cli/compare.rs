//! `hisrl compare`: every controller on the same held-out roads and the bump scenarios; mean
//! and 95 % bootstrap CI per metric, each controller's change against passive with a *paired*
//! bootstrap CI (same roads), early terminations per controller; `compare.json`, `compare.md`,
//! PNGs (time responses on `bump-right`, PSD of body acceleration, bar chart).
//!
//! Road seeds are `--seed + i`, by default the test set (from 10⁹), disjoint from the training
//! roads (top bit set) and the validation roads (from 2·10⁹) that training evaluates on; a
//! report on other roads says so.
use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use hisrl::envs::controllers::{Controller, Passive};
use hisrl::envs::env::{env_config, ActionMode, EnvConfig, EpisodeSpec, HalfCarEnv, RoadKind};
use hisrl::envs::evaluate::{held_out_specs, run_episode, EpisodeRecord, SeedSet};
use hisrl::envs::limits::{count, EPISODES_RANGE, MAX_EPISODES};
use hisrl::envs::manoeuvre::ManoeuvreKind;
use hisrl::envs::presets;
use hisrl::envs::roads::spectrum::welch;
use hisrl::envs::ConfigError;
use hisrl::plot::{bar_chart, line_chart, Chart, Series};

use super::controllers;
use super::output::{create_dir, to_json, write_json, Written};
use super::stats::{bootstrap, paired_change, Stat};
use super::CliError;

/// Arguments of `hisrl compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Environment id (see `hisrl envs`); default: the env pinned in the first `--policy`,
    /// else `HisPaper-Active-v0`.
    #[arg(long)]
    env: Option<String>,
    /// Controllers to compare, comma separated (passive — no force on this env's suspension,
    /// i.e. the uncontrolled HIS on an HIS env — is always included): passive, passive-car (the
    /// passive car of Table 1 on the same roads), skyhook, groundhook, lqr, untrained.
    #[arg(long, default_value = "passive,passive-car,skyhook,groundhook,lqr")]
    baselines: String,
    /// A frozen policy file to compare (repeatable); reported as `policy:<file stem>`.
    #[arg(long)]
    policy: Vec<PathBuf>,
    /// Held-out road episodes per controller.
    #[arg(long, default_value_t = 10)]
    episodes: usize,
    /// First held-out road seed.
    #[arg(long, default_value_t = 1_000_000_000)]
    seed: u64,
    /// Overrides of the environment, `key=value` (repeatable).
    #[arg(long = "set")]
    set: Vec<String>,
    /// Compare on `--env`/`--set` even where they differ from a policy's training env.
    #[arg(long)]
    allow_env_mismatch: bool,
    /// Output directory (created).
    #[arg(long, default_value = "out/compare")]
    out: PathBuf,
    /// Print compare.json's object on stdout.
    #[arg(long)]
    json: bool,
    /// Print nothing on stdout (a caller reports the result).
    #[arg(skip)]
    quiet: bool,
}

impl CompareArgs {
    /// The comparison `hisrl train` ends with: `policy` against passive, LQR and the same
    /// network untrained, on the env pinned in the policy, with the default test seeds;
    /// `quiet` keeps stdout free of the markdown table.
    pub fn for_policy(policy: PathBuf, episodes: usize, out: PathBuf, quiet: bool) -> Self {
        Self {
            env: None,
            baselines: "passive,passive-car,skyhook,lqr,untrained".into(),
            policy: vec![policy],
            episodes,
            seed: 1_000_000_000,
            set: Vec::new(),
            allow_env_mismatch: false,
            out,
            json: false,
            quiet,
        }
    }
}

/// The baseline that runs the passive car (not the env's suspension) on the same roads.
const PASSIVE_CAR: &str = "passive-car";

/// The passive car of Table 1 under `cfg`'s roads, episodes and actuators (active: a car
/// without valves has nothing to drive semi-actively).
fn passive_car(cfg: &EnvConfig) -> Result<HalfCarEnv, CliError> {
    let mut car = cfg.clone();
    car.suspension = "passive".into();
    car.action.mode = ActionMode::Active;
    Ok(HalfCarEnv::with_suspension(
        car,
        presets::suspension("passive")?,
    )?)
}

/// The env compared on when neither `--env` nor a policy names one.
const DEFAULT_ENV: &str = "HisPaper-Active-v0";

/// The metrics as a name → value map (absent optional metrics left out).
pub fn metric_map(m: &hisrl::envs::metrics::Metrics) -> BTreeMap<String, f64> {
    match serde_json::to_value(m) {
        Ok(serde_json::Value::Object(o)) => o
            .into_iter()
            .filter_map(|(k, v)| v.as_f64().map(|x| (k, x)))
            .collect(),
        _ => BTreeMap::new(),
    }
}

/// A fixed scenario every controller also runs after the held-out roads.
struct FixedScenario {
    kind: RoadKind,
    name: &'static str,
    /// Episode length [s].
    seconds: f64,
    /// Peak lateral acceleration of a manoeuvre [g] (unused by bumps).
    lateral_g: f64,
    /// What the markdown heading says of it.
    heading: &'static str,
    /// Metrics in its markdown table.
    metrics: &'static [&'static str],
}

const BUMP_METRICS: &[&str] = &[
    "peak_body",
    "peak_roll",
    "peak_wheel_l",
    "peak_wheel_r",
    "rms_acc_w",
    "max_travel",
];
const MANOEUVRE_METRICS: &[&str] = &[
    "steady_roll",
    "peak_roll",
    "peak_roll_rate",
    "peak_ltr",
    "contact_loss_frac",
    "max_travel",
];

/// What a controller does on its own: a car at rest on a flat road does not move, so any roll,
/// acceleration or force here is the controller's (a lean, a limit cycle, chatter).
const FLAT_METRICS: &[&str] = &[
    "steady_roll",
    "peak_roll",
    "peak_roll_rate",
    "rms_acc_w",
    "rms_force_hf",
];

/// The paper's bumps (10 cm, 15 m/s), a flat road, and the driver manoeuvres on a flat road.
const SCENARIOS: [FixedScenario; 5] = [
    FixedScenario {
        kind: RoadKind::BumpBoth,
        name: "bump-both",
        seconds: 3.0,
        lateral_g: 0.0,
        heading: "10 cm, 15 m/s",
        metrics: BUMP_METRICS,
    },
    FixedScenario {
        kind: RoadKind::BumpRight,
        name: "bump-right",
        seconds: 3.0,
        lateral_g: 0.0,
        heading: "10 cm, 15 m/s",
        metrics: BUMP_METRICS,
    },
    FixedScenario {
        // a turn of 0 g: the flat road with nothing else
        kind: RoadKind::Cornering,
        name: "flat",
        seconds: 5.0,
        lateral_g: 0.0,
        heading: "flat road at 15 m/s for 5 s, no turn: all motion is the controller's own; \
                  steady_roll over the last second",
        metrics: FLAT_METRICS,
    },
    FixedScenario {
        kind: RoadKind::Cornering,
        name: "cornering",
        seconds: ManoeuvreKind::Cornering.default_duration(),
        lateral_g: ManoeuvreKind::Cornering.default_peak_g(),
        heading: "0.4 g steady turn, flat road; steady_roll over the last second",
        metrics: MANOEUVRE_METRICS,
    },
    FixedScenario {
        kind: RoadKind::Fishhook,
        name: "fishhook",
        seconds: ManoeuvreKind::Fishhook.default_duration(),
        lateral_g: ManoeuvreKind::Fishhook.default_peak_g(),
        heading: "NHTSA fishhook at 0.6 g, flat road",
        metrics: MANOEUVRE_METRICS,
    },
];

/// Metrics shown in the markdown table and the bar chart, in this order.
pub const KEY_METRICS: [&str; 11] = [
    "rms_acc_w",
    "rms_roll_acc_w",
    "vdv_w",
    "rms_travel_l",
    "rms_travel_r",
    "rms_tyre_dyn",
    "contact_loss_frac",
    "cavitation_frac",
    "energy_j",
    "rms_force_hf",
    "rms_roll",
];

/// Checks `--episodes` (1 to [`MAX_EPISODES`]) and `--seed` (the roads lie in one seed set,
/// not the training roads); returns the set, warning when it is not the test set.
pub fn check_held_out(episodes: usize, seed: u64) -> Result<SeedSet, CliError> {
    count("--episodes", episodes, MAX_EPISODES, EPISODES_RANGE)?;
    match SeedSet::of(seed, episodes as u64) {
        Some(SeedSet::Test) => Ok(SeedSet::Test),
        Some(set @ (SeedSet::Validation | SeedSet::Unassigned)) => {
            eprintln!(
                "warning: seeds {seed}.. are {} roads, not test roads: figures from them are \
                 not test figures ({})",
                if set == SeedSet::Validation {
                    "validation"
                } else {
                    "unassigned"
                },
                SeedSet::LEGEND
            );
            Ok(set)
        }
        _ => Err(ConfigError::OutOfRange {
            field: "--seed".into(),
            value: seed as f64,
            accepted: "a start whose --episodes roads lie inside one seed set and below 2^63 \
                       (test 1e9…2e9, validation 2e9…3e9; the top bit marks training roads)",
        }
        .into()),
    }
}

/// Per-road values of `key` for one controller.
pub fn column(rows: &[BTreeMap<String, f64>], key: &str) -> Vec<f64> {
    rows.iter()
        .map(|r| r.get(key).copied().unwrap_or(f64::NAN))
        .collect()
}

/// Why episodes ended early, counted (`{}` when none did).
pub fn terminations(reasons: &[Option<&'static str>]) -> BTreeMap<String, usize> {
    let mut m = BTreeMap::new();
    for r in reasons.iter().flatten() {
        *m.entry((*r).to_string()).or_insert(0) += 1;
    }
    m
}

/// Runs `hisrl compare`; returns compare.json's object.
pub fn run(args: CompareArgs) -> Result<serde_json::Value, CliError> {
    let seed_set = check_held_out(args.episodes, args.seed)?;
    // `untrained` is the compared policy's own network at its initialisation, when there is one
    let reference = match args.policy.first() {
        Some(p) => Some(controllers::load_policy_file(p)?),
        None => None,
    };
    let mut env = match (&reference, args.policy.first()) {
        (Some(file), Some(path)) => controllers::policy_env(
            file,
            &controllers::policy_path(path)?,
            args.env.as_deref(),
            &args.set,
            args.allow_env_mismatch,
        )?,
        _ => HalfCarEnv::new(env_config(
            args.env.as_deref().unwrap_or(DEFAULT_ENV),
            &args.set,
        )?)?,
    };
    let cfg = env.config().clone();
    let here = env.pinned(&[]);
    for p in args.policy.iter().skip(1) {
        let file = controllers::load_policy_file(p)?;
        let difference = file.env.as_ref().and_then(|e| e.first_difference(&here));
        if let Some(difference) = difference.filter(|_| !args.allow_env_mismatch) {
            return Err(CliError::EnvMismatch {
                policy: p.clone(),
                trained: file.env_id.clone(),
                difference: format!("{difference} (against the env of the first --policy)"),
            });
        }
    }
    let mut names: Vec<String> = vec!["passive".into()];
    for n in args
        .baselines
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
    {
        if !names.iter().any(|x| x == n) {
            names.push(n.to_string());
        }
    }
    if cfg.action.mode == ActionMode::SemiActive && names.iter().any(|n| n == "lqr") {
        eprintln!(
            "skipping lqr: state feedback needs active forces, {} drives valves",
            cfg.id
        );
        names.retain(|n| n != "lqr");
    }
    for p in &args.policy {
        names.push(format!("policy:{}", p.display()));
    }
    // `passive-car`: the passive car of Table 1 on the same roads, for an env on another
    // suspension (the `passive` controller there is that suspension uncontrolled)
    let mut car_env = passive_car(&cfg)?;
    if cfg.suspension == "passive" && names.iter().any(|n| n == PASSIVE_CAR) {
        eprintln!(
            "skipping {PASSIVE_CAR}: {} is the passive car already",
            cfg.id
        );
        names.retain(|n| n != PASSIVE_CAR);
    }
    let on_car: Vec<bool> = names.iter().map(|n| n == PASSIVE_CAR).collect();
    let mut ctls = names
        .iter()
        .map(|n| match (n.as_str(), &reference) {
            ("untrained", Some(file)) => Ok(controllers::untrained_like(file)),
            (PASSIVE_CAR, _) => Ok(Box::new(Passive::new(&car_env)) as Box<dyn Controller>),
            _ => controllers::build(n, &env),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let labels: Vec<String> = ctls
        .iter()
        .zip(&on_car)
        .map(|(c, &car)| {
            if car {
                PASSIVE_CAR.to_string()
            } else if c.is_oracle() {
                format!("{} (oracle)", c.name())
            } else {
                c.name()
            }
        })
        .collect();

    let specs = held_out_specs(&cfg, args.episodes, args.seed);
    eprintln!(
        "comparing {} on {} ({} held-out episodes, seeds {}..{})",
        labels.join(", "),
        cfg.id,
        args.episodes,
        args.seed,
        args.seed + args.episodes as u64 - 1
    );
    let mut per_ctl: Vec<Vec<BTreeMap<String, f64>>> = Vec::new();
    let mut ended: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    let mut first: Vec<EpisodeRecord> = Vec::new();
    for ((c, label), &car) in ctls.iter_mut().zip(&labels).zip(&on_car) {
        let (mut runs, mut reasons) = (Vec::new(), Vec::new());
        let plant = if car { &mut car_env } else { &mut env };
        for (i, spec) in specs.iter().enumerate() {
            let rec = run_episode(plant, c.as_mut(), *spec, i == 0)?;
            runs.push(metric_map(&rec.summary.metrics));
            reasons.push(rec.reason);
            if i == 0 {
                first.push(rec);
            }
        }
        per_ctl.push(runs);
        ended.insert(label.clone(), terminations(&reasons));
    }

    // the bump and manoeuvre scenarios on the same suspension and actuators
    let mut scenarios: BTreeMap<String, BTreeMap<String, BTreeMap<String, f64>>> = BTreeMap::new();
    let mut bump_right: Vec<EpisodeRecord> = Vec::new();
    for sc in &SCENARIOS {
        let (kind, name) = (sc.kind, sc.name);
        let mut scfg = cfg.clone();
        scfg.road.kind = kind;
        scfg.road.speed = [15.0, 15.0];
        scfg.road.lateral_g = sc.lateral_g;
        scfg.episode.seconds = sc.seconds;
        scfg.episode.initial_noise = 0.0;
        let mut car_senv = passive_car(&scfg)?;
        let mut senv = HalfCarEnv::with_suspension(scfg, env.suspension().clone())?;
        let spec = EpisodeSpec {
            class: cfg.road.classes[0],
            speed: 15.0,
            road_seed: args.seed,
        };
        for ((c, label), &car) in ctls.iter_mut().zip(&labels).zip(&on_car) {
            let plant = if car { &mut car_senv } else { &mut senv };
            let rec = run_episode(plant, c.as_mut(), spec, true)?;
            scenarios
                .entry(name.into())
                .or_default()
                .insert(label.clone(), metric_map(&rec.summary.metrics));
            if kind == RoadKind::BumpRight {
                bump_right.push(rec);
            }
        }
    }

    // statistics: per controller, and each one's change against passive on the same roads
    let keys: Vec<String> = per_ctl[0][0].keys().cloned().collect();
    let mut stats: BTreeMap<String, BTreeMap<String, Stat>> = BTreeMap::new();
    let mut change: BTreeMap<String, BTreeMap<String, Stat>> = BTreeMap::new();
    for (ci, label) in labels.iter().enumerate() {
        let mut m = BTreeMap::new();
        let mut d = BTreeMap::new();
        for (ki, key) in keys.iter().enumerate() {
            let v = column(&per_ctl[ci], key);
            let salt = args.seed ^ ((ci * 100 + ki) as u64);
            m.insert(key.clone(), bootstrap(&v, salt));
            if ci > 0 {
                if let Some(c) = paired_change(&v, &column(&per_ctl[0], key), salt) {
                    d.insert(key.clone(), c);
                }
            }
        }
        stats.insert(label.clone(), m);
        if ci > 0 {
            change.insert(label.clone(), d);
        }
    }
    // and against the passive car on the same roads, when it ran
    let mut change_car: BTreeMap<String, BTreeMap<String, Stat>> = BTreeMap::new();
    if let Some(car) = on_car.iter().position(|&c| c) {
        for (ci, label) in labels.iter().enumerate().filter(|(ci, _)| *ci != car) {
            let d = keys
                .iter()
                .enumerate()
                .filter_map(|(ki, key)| {
                    let salt = args.seed ^ ((ci * 100 + ki) as u64) ^ 0x636172; // "car"
                    paired_change(
                        &column(&per_ctl[ci], key),
                        &column(&per_ctl[car], key),
                        salt,
                    )
                    .map(|c| (key.clone(), c))
                })
                .collect();
            change_car.insert(label.clone(), d);
        }
    }
    let report = serde_json::json!({
        "env": cfg.id,
        "episodes": args.episodes,
        "roads": {
            "set": seed_set,
            "first_seed": args.seed,
            "last_seed": args.seed + args.episodes as u64 - 1,
            "legend": SeedSet::LEGEND,
        },
        "seeds": specs.iter().map(|s| s.road_seed).collect::<Vec<_>>(),
        "speeds": specs.iter().map(|s| s.speed).collect::<Vec<_>>(),
        "reference": labels[0],
        "controllers": stats,
        "change_vs_passive": change,
        "change_vs_passive_car": change_car,
        "early_terminations": ended,
        "scenarios": scenarios,
    });

    create_dir(&args.out)?;
    let mut written = Written::default();
    let path = args.out.join("compare.json");
    write_json(&path, &report, "compare")?;
    written.push(path);
    let md = markdown(
        &args,
        &cfg.id,
        seed_set,
        &labels,
        &stats,
        &change,
        &change_car,
        &ended,
        &scenarios,
    );
    let path = args.out.join("compare.md");
    std::fs::write(&path, &md).map_err(|source| CliError::Io {
        path: path.clone(),
        source,
    })?;
    written.push(path);
    plots(
        &args,
        &cfg.id,
        &labels,
        &first,
        &bump_right,
        &stats,
        &mut written,
    )?;

    if args.json {
        println!("{}", to_json(&report, "compare")?);
    } else if !args.quiet {
        print!("{md}");
    }
    written.report();
    Ok(report)
}

#[allow(clippy::too_many_arguments)]
fn markdown(
    args: &CompareArgs,
    id: &str,
    seed_set: SeedSet,
    labels: &[String],
    stats: &BTreeMap<String, BTreeMap<String, Stat>>,
    change: &BTreeMap<String, BTreeMap<String, Stat>>,
    change_car: &BTreeMap<String, BTreeMap<String, Stat>>,
    ended: &BTreeMap<String, BTreeMap<String, usize>>,
    scenarios: &BTreeMap<String, BTreeMap<String, BTreeMap<String, f64>>>,
) -> String {
    let mut s = format!(
        "# compare on {id}\n\n{} road episodes per controller on the **{} set** (seeds {}..{}; {}).\n\
         `passive` (no active force on this env's suspension: on an HIS env the uncontrolled HIS) \
         is the reference: mean [95 % bootstrap CI]; `passive-car` is the passive car of Table 1 \
         on the same roads. Others: mean (change vs passive [paired 95 % CI]; negative = lower = \
         better for every metric here).\n\n",
        args.episodes,
        serde_json::to_value(seed_set)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default(),
        args.seed,
        args.seed + args.episodes as u64 - 1,
        SeedSet::LEGEND
    );
    s += &format!(
        "| metric | {} |\n|---|{}\n",
        labels.join(" | "),
        "---|".repeat(labels.len())
    );
    for key in KEY_METRICS {
        s += &format!("| `{key}` |");
        for l in labels {
            let st = &stats[l][key];
            s += &match change.get(l).and_then(|c| c.get(key)) {
                Some(c) => format!(
                    " {:.4} ({:+.1} % [{:+.1}, {:+.1}]) |",
                    st.mean,
                    100.0 * c.mean,
                    100.0 * c.ci95[0],
                    100.0 * c.ci95[1]
                ),
                None => format!(" {:.4} [{:.4}, {:.4}] |", st.mean, st.ci95[0], st.ci95[1]),
            };
        }
        s += "\n";
    }
    s += "| early terminations |";
    for l in labels {
        let e = &ended[l];
        let n: usize = e.values().sum();
        let why: Vec<String> = e.iter().map(|(r, k)| format!("{k} {r}")).collect();
        s += &if n == 0 {
            format!(" 0/{} |", args.episodes)
        } else {
            format!(" {n}/{} ({}) |", args.episodes, why.join(", "))
        };
    }
    s += "\n";
    if !change_car.is_empty() {
        let others: Vec<&String> = labels
            .iter()
            .filter(|l| change_car.contains_key(*l))
            .collect();
        s += &format!(
            "\nChange against `{PASSIVE_CAR}` on the same roads [paired 95 % CI]:\n\n| metric | {} |\n|---|{}\n",
            others.iter().map(|l| l.as_str()).collect::<Vec<_>>().join(" | "),
            "---|".repeat(others.len())
        );
        for key in &KEY_METRICS[..6] {
            s += &format!("| `{key}` |");
            for l in &others {
                s += &match change_car[*l].get(*key) {
                    Some(c) => format!(
                        " {:+.1} % [{:+.1}, {:+.1}] |",
                        100.0 * c.mean,
                        100.0 * c.ci95[0],
                        100.0 * c.ci95[1]
                    ),
                    None => " – |".into(),
                };
            }
            s += "\n";
        }
    }
    for sc in &SCENARIOS {
        let Some(table) = scenarios.get(sc.name) else {
            continue;
        };
        s += &format!(
            "\n## {} ({})\n\n| metric | {} |\n|---|{}\n",
            sc.name,
            sc.heading,
            labels.join(" | "),
            "---|".repeat(labels.len())
        );
        for &key in sc.metrics {
            s += &format!("| `{key}` |");
            for l in labels {
                s += &format!(" {:.4} |", table[l].get(key).copied().unwrap_or(f64::NAN));
            }
            s += "\n";
        }
    }
    s
}

fn plots(
    args: &CompareArgs,
    id: &str,
    labels: &[String],
    first: &[EpisodeRecord],
    bump_right: &[EpisodeRecord],
    stats: &BTreeMap<String, BTreeMap<String, Stat>>,
    written: &mut Written,
) -> Result<(), CliError> {
    let time_chart =
        |what: &str, y: &str, f: &dyn Fn(&hisrl::envs::scenario::TrajectoryRow) -> f64| Chart {
            title: format!("{id} — bump-right — {what}"),
            x_label: "time [s]".into(),
            y_label: y.into(),
            series: labels
                .iter()
                .zip(bump_right)
                .map(|(l, r)| {
                    Series::solid(
                        l.clone(),
                        r.rows.iter().map(|row| (row.t, f(row))).collect(),
                    )
                })
                .collect(),
            log_x: false,
            log_y: false,
        };
    for (file, chart) in [
        (
            "bump_right_body.png",
            time_chart("body heave", "body heave x_s [mm]", &|r| 1e3 * r.heave[0]),
        ),
        (
            "bump_right_roll.png",
            time_chart("roll", "roll θ [deg]", &|r| r.heave[1].to_degrees()),
        ),
        (
            "bump_right_wheel.png",
            time_chart("right wheel", "right wheel heave x_ur [mm]", &|r| {
                1e3 * r.heave[3]
            }),
        ),
    ] {
        let path = args.out.join(file);
        line_chart(&path, &chart)?;
        written.push(path);
    }
    // PSD of body acceleration on the first held-out road
    let mut series = Vec::new();
    for (l, rec) in labels.iter().zip(first) {
        let acc: Vec<f64> = rec.rows.iter().map(|r| r.signals.acc_body).collect();
        let dt = rec.rows.get(1).map_or(0.005, |r| r.t - rec.rows[0].t);
        let seg = (acc.len() / 4).next_power_of_two().min(acc.len()).max(4);
        let seg = if seg > acc.len() { seg / 2 } else { seg };
        let s = welch(&acc, &acc, dt, seg);
        series.push(Series::solid(
            l.clone(),
            s.freq
                .iter()
                .zip(&s.pxx)
                .filter(|(f, _)| **f >= 0.3)
                .map(|(f, p)| (*f, *p))
                .collect(),
        ));
    }
    let path = args.out.join("psd_body_acc.png");
    line_chart(
        &path,
        &Chart {
            title: format!(
                "{id} — body heave acceleration PSD, held-out road {}",
                args.seed
            ),
            x_label: "frequency [Hz]".into(),
            y_label: "PSD of ẍ_s [(m/s²)²/Hz]".into(),
            series,
            log_x: true,
            log_y: true,
        },
    )?;
    written.push(path);
    // bars: mean relative to passive per key metric
    let cats: Vec<String> = KEY_METRICS[..6].iter().map(|s| s.to_string()).collect();
    let passive = &stats[&labels[0]];
    let bars: Vec<(String, Vec<f64>)> = labels
        .iter()
        .map(|l| {
            (
                l.clone(),
                cats.iter()
                    .map(|k| stats[l][k].mean / passive[k].mean)
                    .collect(),
            )
        })
        .collect();
    let path = args.out.join("bars.png");
    bar_chart(
        &path,
        &format!("{id}: held-out road means relative to passive"),
        "mean / passive mean [–]",
        &cats,
        &bars,
    )?;
    written.push(path);
    Ok(())
}
