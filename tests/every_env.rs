//! Every documented env-taking command on every registered env, run as a new user would: from a
//! directory outside the checkout, at its smallest sizes. Shipped checkpoints and configs are
//! named by their documented relative paths and must be found from there too.
use std::path::Path;
use std::process::{Command, Output};

use hisrl::envs::env::{env_ids, make, Env};
use hisrl::envs::policy::{initial_layers, InitScheme, PolicyFile};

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
        hisrl_in(dir, &["envs", "--describe", id, "--json"]);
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
        hisrl_in(dir, &c);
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
        hisrl_in(dir, &e);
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
        let simulate = simulate_args(&policy, &simulated);
        hisrl_in(dir, &simulate);
        if id.starts_with("FullCar") {
            // the full car's own files: its corners in the CSV, roll and pitch in one chart
            let run = Path::new(&simulated);
            let csv = std::fs::read_to_string(run.join("trajectory.csv")).unwrap();
            assert!(csv.starts_with("t,z,roll,pitch,wheel_fl"), "{id}");
            assert!(run.join("roll_pitch.png").is_file(), "{id}");
        }
        // on a full car the grid runs the full car's own lqr
        hisrl_in(dir, &g);
        hisrl_in(dir, &["bench", "--env", id, "--seconds", "0.01", "--json"]);
        hisrl_in(dir, &["soak", "--env", id, "--steps", "50", "--json"]);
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
