//! One held-out evaluation, from the outside: a short `hisrl train` run as a process, then
//! `hisrl eval` and `hisrl compare` run as processes on its checkpoint. On the trainer's
//! validation roads, its log (`scalars.csv`), its `--json` and both commands report the same
//! `rms_acc_w` to the bit; on the test roads, the comparison `train` ends with, `eval` and
//! `compare` report the same means and intervals. (`python/tests/test_one_evaluation.py` adds
//! `hisrl.evaluate` from Python to the same run.)
use std::path::Path;
use std::process::Command;

use serde_json::Value;

/// `hisrl args…` run in `cwd` with `--json`: its stdout parsed; panics with its stderr when it
/// fails.
fn hisrl_json(cwd: &Path, args: &[&str]) -> Value {
    let o = Command::new(env!("CARGO_BIN_EXE_hisrl"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the hisrl binary runs");
    assert!(
        o.status.success(),
        "hisrl {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("--json prints JSON")
}

/// The short PPO run on the passive car: 2 envs × 32 steps, 2 updates of 1 s episodes, its
/// validation on 3 roads and its final comparison on 3 test roads.
const TRAIN: [&str; 23] = [
    "train",
    "--set",
    "name=tiny",
    "--set",
    "env.id='Passive-Active-v0'",
    "--set",
    "env.set=['episode.seconds=1']",
    "--set",
    "env.num_envs=2",
    "--set",
    "ppo.rollout_steps=32",
    "--set",
    "ppo.minibatch_size=32",
    "--set",
    "ppo.total_steps=128",
    "--set",
    "network.actor_hidden=[8]",
    "--set",
    "ppo.critic_hidden=[8]",
    "--set",
    "eval.episodes=3",
    "--compare-episodes",
    "3",
];

/// The last value of `tag` in the run's `scalars.csv` (`step,tag,value` rows).
fn last_scalar(csv: &str, tag: &str) -> f64 {
    csv.lines()
        .filter_map(|l| l.split_once(&format!(",{tag},")))
        .map(|(_, v)| v.parse::<f64>().unwrap())
        .next_back()
        .unwrap_or_else(|| panic!("no {tag} in scalars.csv"))
}

#[test]
fn the_trainer_s_log_eval_and_compare_give_one_figure_for_one_policy_on_one_set_of_roads() {
    let dir = tempfile::tempdir().unwrap();
    let cwd = dir.path();
    let mut args: Vec<&str> = TRAIN.to_vec();
    args.extend(["--out", "out", "--json"]);
    let trained = hisrl_json(cwd, &args);
    let checkpoint = "out/checkpoints/tiny";
    let label = "policy:tiny";

    // the validation roads: the trainer's log and its --json against eval and compare
    let validation = &trained["validation"];
    let seed = validation["first_seed"].as_u64().unwrap().to_string();
    assert_eq!(validation["episodes"].as_u64(), Some(3));
    let csv = std::fs::read_to_string(cwd.join("out/runs/tiny/scalars.csv")).unwrap();
    let logged = last_scalar(&csv, "eval/rms_acc_w");
    assert!(logged.is_finite() && logged > 0.0, "{logged}");
    assert_eq!(validation["rms_acc_w"].as_f64(), Some(logged));
    let on_validation = ["--episodes", "3", "--seed", &seed, "--json"];
    let mut e = vec![
        "eval",
        "--checkpoint",
        checkpoint,
        "--out",
        "eval-validation",
    ];
    e.extend(on_validation);
    let eval = hisrl_json(cwd, &e);
    assert_eq!(eval["metrics"]["rms_acc_w"]["mean"].as_f64(), Some(logged));
    let mut c = vec![
        "compare",
        "--policy",
        checkpoint,
        "--baselines",
        "uncontrolled",
    ];
    c.extend(["--out", "compare-validation"]);
    c.extend(on_validation);
    let compare = hisrl_json(cwd, &c);
    assert_eq!(
        compare["controllers"][label]["rms_acc_w"]["mean"].as_f64(),
        Some(logged)
    );
    // the change: the trainer divides the means, the study the sums (the same up to rounding)
    let change = eval["change_vs_uncontrolled"]["rms_acc_w"]["mean"]
        .as_f64()
        .unwrap();
    let logged_change = last_scalar(&csv, "eval/change_vs_uncontrolled");
    assert!(
        (change - logged_change).abs() < 1e-12,
        "{change} vs {logged_change}"
    );

    // the test roads: the comparison train ends with against eval and compare
    let final_compare = &trained["compare"];
    assert_eq!(final_compare["episodes"].as_u64(), Some(3));
    let on_test = ["--episodes", "3", "--json"];
    let mut e = vec!["eval", "--checkpoint", checkpoint, "--out", "eval-test"];
    e.extend(on_test);
    let eval = hisrl_json(cwd, &e);
    let mut c = vec![
        "compare",
        "--policy",
        checkpoint,
        "--baselines",
        "uncontrolled",
    ];
    c.extend(["--out", "compare-test"]);
    c.extend(on_test);
    let compare = hisrl_json(cwd, &c);
    assert_eq!(eval["seeds"], final_compare["seeds"]);
    for report in [final_compare, &compare] {
        assert_eq!(report["controllers"][label], eval["metrics"]);
        assert_eq!(report["controllers"]["uncontrolled"], eval["uncontrolled"]);
        assert_eq!(
            report["change_vs_uncontrolled"][label],
            eval["change_vs_uncontrolled"]
        );
    }
    // and these are figures: every metric's mean inside its interval
    let metrics = eval["metrics"].as_object().unwrap();
    assert!(metrics.len() > 10, "{metrics:?}");
    let acc = &eval["metrics"]["rms_acc_w"];
    let (m, lo, hi) = (
        acc["mean"].as_f64().unwrap(),
        acc["ci95"][0].as_f64().unwrap(),
        acc["ci95"][1].as_f64().unwrap(),
    );
    assert!(lo <= m && m <= hi && m > 0.0, "{acc}");
    // not the validation figure: other roads
    assert_ne!(acc["mean"].as_f64(), Some(logged));
}
