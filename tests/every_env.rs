//! Every documented env-taking command on every registered env, run as a new user would: from a
//! directory outside the checkout, at its smallest sizes, each command's `--json` parsed and
//! checked for the env it ran (its id echoed, its corners, finite figures for every controller
//! asked for). Shipped checkpoints and configs are named by their documented relative paths and
//! must be found from there too.
use std::path::Path;
use std::process::{Command, Output};

use hisrl::envs::env::{env_ids, make, Env};
use hisrl::envs::policy::{initial_layers, InitScheme, PolicyFile};
use serde_json::Value;

/// `hisrl args…` run in `cwd`, whatever its exit.
fn hisrl_run(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hisrl"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the hisrl binary runs")
}

/// `hisrl args…` run in `cwd`; panics with its stderr when it fails.
fn hisrl_in(cwd: &Path, args: &[&str]) -> Output {
    let o = hisrl_run(cwd, args);
    assert!(
        o.status.success(),
        "hisrl {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// `hisrl args…` (with `--json`) run in `cwd`; its stdout parsed, panics when it fails.
fn json_in(cwd: &Path, args: &[&str]) -> Value {
    let o = hisrl_in(cwd, args);
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("hisrl {}: stdout is not JSON: {e}", args.join(" ")))
}

/// `v[key]` as a string; panics naming `what` and the key when it is not one.
fn text<'a>(v: &'a Value, key: &str, what: &str) -> &'a str {
    v[key]
        .as_str()
        .unwrap_or_else(|| panic!("{what}: `{key}` is not a string in {v}"))
}

/// `v[key]` as a finite number; panics naming `what` and the key otherwise.
fn finite(v: &Value, key: &str, what: &str) -> f64 {
    let x = v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{what}: `{key}` is not a number in {v}"));
    assert!(x.is_finite(), "{what}: `{key}` = {x}");
    x
}

/// The mean of metric `key` in a `{metric: {mean, ci95}}` map, finite, inside its interval.
fn mean(stats: &Value, key: &str, what: &str) -> f64 {
    let m = finite(&stats[key], "mean", &format!("{what} {key}"));
    let ci = &stats[key]["ci95"];
    let (lo, hi) = (ci[0].as_f64(), ci[1].as_f64());
    assert!(
        lo.is_some_and(|lo| lo <= m) && hi.is_some_and(|hi| m <= hi),
        "{what} {key}: {m} outside {ci}"
    );
    m
}

/// The arguments of `simulate` of the right-wheel bump for half a second under `controller`,
/// into `out`.
fn simulate_args<'a>(controller: &'a str, out: &'a str) -> [&'a str; 10] {
    [
        "simulate",
        "--scenario",
        "bump-right",
        "--duration",
        "0.5",
        "--controller",
        controller,
        "--out",
        out,
        "--json",
    ]
}

/// `simulate_args` run in `cwd`; panics when it fails.
fn simulate_in(cwd: &Path, controller: &str, out: &str) -> Output {
    hisrl_in(cwd, &simulate_args(controller, out))
}

/// An untrained policy pinned to env `id` (64 → 64 hidden), written to `path`.
fn policy_for(id: &str, path: &Path) {
    let env = make(id, &[]).unwrap();
    let (d, a) = (env.observation_space().dim(), env.action_space().dim());
    let mut f = PolicyFile::zeros(id, &env.config_hash(), d, a, &[]);
    f.layers = initial_layers(&[d, 64, 64, a.div_ceil(4) * 4], 1, InitScheme::Glorot, 0.1);
    f.observation = env.observation_names().to_vec();
    f.env = Some(env.pinned(&[]));
    f.save(path).unwrap();
}

#[test]
fn every_env_taking_command_runs_on_every_env_from_outside_the_checkout() {
    let cwd = tempfile::tempdir().unwrap();
    let dir = cwd.path();
    for id in env_ids() {
        let out = |what: &str| dir.join(what).join(id).display().to_string();
        let env = make(id, &[]).unwrap();
        let (d, a) = (env.observation_space().dim(), env.action_space().dim());
        let describe = json_in(dir, &["envs", "--describe", id, "--json"]);
        assert_eq!(text(&describe, "id", id), id);
        // the full car acts at its four corners, the half car on its two sides
        let actions: Vec<&str> = describe["action"]
            .as_array()
            .unwrap_or_else(|| panic!("{id}: no action names"))
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        let corners = ["front left", "front right", "rear left", "rear right"];
        if id.starts_with("FullCar") {
            assert_eq!(actions.len(), 4, "{id}: {actions:?}");
            for (name, corner) in actions.iter().zip(corners) {
                assert!(name.starts_with(corner), "{id}: {actions:?}");
            }
        } else {
            assert!(
                actions
                    .iter()
                    .all(|n| !n.contains("front") && !n.contains("rear")),
                "{id}: {actions:?}"
            );
        }
        for (names, space, dim) in [
            ("observation", "observation_space", d),
            ("action", "action_space", a),
        ] {
            let n = describe[names].as_array().map(Vec::len);
            assert_eq!(n, Some(dim), "{id}: {names}");
            for bound in ["low", "high"] {
                let b = describe[space][bound].as_array().map(Vec::len);
                assert_eq!(b, Some(dim), "{id}: {space}.{bound}");
            }
        }
        let c = [
            "compare",
            "--env",
            id,
            "--episodes",
            "1",
            "--out",
            &out("compare"),
            "--json",
        ];
        let compare = json_in(dir, &c);
        let what = format!("compare {id}");
        assert_eq!(text(&compare, "env", &what), id);
        assert_eq!(compare["seeds"].as_array().map(Vec::len), Some(1), "{what}");
        let order: Vec<&str> = compare["order"]
            .as_array()
            .unwrap_or_else(|| panic!("{what}: no order"))
            .iter()
            .map(|l| l.as_str().unwrap())
            .collect();
        // the reference first, then at least one controller against it
        assert_eq!(order.first(), Some(&"uncontrolled"), "{what}: {order:?}");
        assert!(order.len() >= 2, "{what}: {order:?}");
        let controllers = compare["controllers"].as_object().unwrap();
        assert_eq!(controllers.len(), order.len(), "{what}");
        for label in &order {
            let acc = mean(&compare["controllers"][label], "rms_acc_w", &what);
            assert!(acc > 0.0, "{what} {label}: rms_acc_w {acc}");
            if *label != "uncontrolled" {
                mean(
                    &compare["change_vs_uncontrolled"][label],
                    "rms_acc_w",
                    &what,
                );
            }
        }
        let policy = dir.join(format!("{id}.json"));
        policy_for(id, &policy);
        let p = policy.display().to_string();
        let e = [
            "eval",
            "--checkpoint",
            &p,
            "--episodes",
            "1",
            "--out",
            &out("eval"),
            "--json",
        ];
        let eval = json_in(dir, &e);
        let what = format!("eval {id}");
        assert_eq!(text(&eval, "env", &what), id);
        assert_eq!(eval["episodes"].as_u64(), Some(1), "{what}");
        assert!(mean(&eval["metrics"], "rms_acc_w", &what) > 0.0);
        assert!(mean(&eval["uncontrolled"], "rms_acc_w", &what) > 0.0);
        mean(&eval["change_vs_uncontrolled"], "rms_acc_w", &what);
        let g = [
            "grid",
            "--policy",
            &p,
            "--controllers",
            "uncontrolled,lqr",
            "--episodes",
            "1",
            "--speeds",
            "15",
            "--classes",
            "C",
            "--out",
            &out("grid"),
            "--json",
        ];
        let (policy, simulated) = (format!("policy:{p}"), out("simulate"));
        let simulate = json_in(dir, &simulate_args(&policy, &simulated));
        let what = format!("simulate {id}");
        assert_eq!(text(&simulate, "controller", &what), policy);
        assert_eq!(text(&simulate, "scenario", &what), "bump-right");
        assert_eq!(finite(&simulate, "duration", &what), 0.5);
        for key in [
            "rms_acc_w",
            "rms_travel_l",
            "rms_travel_r",
            "peak_acc",
            "max_travel",
        ] {
            assert!(finite(&simulate, key, &what) >= 0.0, "{what}: {key}");
        }
        if id.starts_with("FullCar") {
            // the full car's own files: its corners in the CSV, roll and pitch in one chart
            let run = Path::new(&simulated);
            let csv = std::fs::read_to_string(run.join("trajectory.csv")).unwrap();
            assert!(csv.starts_with("t,z,roll,pitch,wheel_fl"), "{id}");
            assert!(run.join("roll_pitch.png").is_file(), "{id}");
            finite(&simulate, "rms_pitch_acc_w", &what);
        }
        // on a full car the grid runs the full car's own lqr
        let grid = json_in(dir, &g);
        let what = format!("grid {id}");
        assert_eq!(text(&grid, "env", &what), id);
        let order: Vec<&str> = grid["order"]
            .as_array()
            .unwrap_or_else(|| panic!("{what}: no order"))
            .iter()
            .map(|l| l.as_str().unwrap())
            .collect();
        let label = format!("policy:{id}");
        // the lqr runs where state feedback can (active forces), else a note says it skipped
        let skipped = grid["notes"].as_array().is_some_and(|notes| {
            notes
                .iter()
                .any(|n| n.as_str().is_some_and(|n| n.starts_with("skipping lqr")))
        });
        let lqr = order.get(1).is_some_and(|l| l.starts_with("lqr"));
        assert!(
            order.first() == Some(&"uncontrolled")
                && order.last() == Some(&label.as_str())
                && order.len() == if skipped { 2 } else { 3 }
                && lqr != skipped,
            "{what}: {order:?}"
        );
        let cells = grid["cells"].as_array().unwrap();
        let first = &cells[0];
        assert_eq!(text(first, "class", &what), "C");
        assert_eq!(finite(first, "speed", &what), 15.0);
        for cell in cells {
            for l in &order {
                assert!(mean(&cell["controllers"][l], "rms_acc_w", &what) > 0.0);
            }
        }
        let bench = json_in(dir, &["bench", "--env", id, "--seconds", "0.01", "--json"]);
        let what = format!("bench {id}");
        assert_eq!(text(&bench, "env", &what), id);
        assert!(finite(&bench, "env_nonlinear_steps_per_s", &what) > 0.0);
        let soak = json_in(dir, &["soak", "--env", id, "--steps", "50", "--json"]);
        let what = format!("soak {id}");
        assert_eq!(
            soak["envs"][id]["steps"].as_u64(),
            Some(50),
            "{what}: {soak}"
        );
        assert_eq!(soak["failures"].as_u64(), Some(0), "{what}: {soak}");
    }
}

#[test]
fn shipped_checkpoints_and_configs_are_found_from_outside_the_checkout() {
    let cwd = tempfile::tempdir().unwrap();
    let dir = cwd.path();
    // every shipped checkpoint directory, so a new one cannot be missed
    let mut runs: Vec<String> =
        std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/checkpoints"))
            .unwrap()
            .map(|e| e.unwrap())
            .filter(|e| e.path().is_dir())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
    runs.sort();
    assert!(runs.len() >= 6, "{runs:?}");
    for run in &runs {
        let shipped = format!("checkpoints/{run}");
        let out = dir.join("eval").join(run).display().to_string();
        hisrl_in(
            dir,
            &[
                "eval",
                "--checkpoint",
                &shipped,
                "--episodes",
                "1",
                "--out",
                &out,
            ],
        );
        // `simulate` runs a policy on its pinned env's observation, whatever the suspension
        let out = dir.join("simulate").join(run).display().to_string();
        simulate_in(dir, &format!("policy:{shipped}/policy.json"), &out);
    }
    let out = dir.join("paper").display().to_string();
    hisrl_in(dir, &["paper", "--out", &out, "--json"]);
    // a shipped config by its documented path: the emulator trainer, a few steps
    let out = dir.join("train").display().to_string();
    let t = [
        "train",
        "--config",
        "train/configs/emulator.toml",
        "--set",
        "emulator.rounds=1",
        "--set",
        "emulator.collect_steps=512",
        "--set",
        "emulator.emulator_epochs=1",
        "--set",
        "emulator.controller_steps=2",
        "--set",
        "emulator.minibatch_size=64",
        "--set",
        "eval.episodes=1",
        "--compare-episodes",
        "0",
        "--out",
        &out,
    ];
    hisrl_in(dir, &t);
}
