//! The command line as a user sees it: files written, JSON shapes, exit codes and messages.
use std::path::Path;
use std::process::{Command, Output};

fn hisrl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hisrl"))
        .args(args)
        .output()
        .expect("the hisrl binary runs")
}

fn is_png(path: &Path) -> bool {
    let bytes = std::fs::read(path).unwrap_or_default();
    bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG\r\n\x1a\n")
}

/// Writes an untrained policy for env `id` (hidden widths, init seed) to `path`.
fn untrained_policy(id: &str, hidden: &[usize], seed: u64, path: &Path) -> std::path::PathBuf {
    use hisrl::envs::env::make;
    use hisrl::train::quaternion::QuaternionMlpConfig;
    let env = make(id, &[]).unwrap();
    let mut f = QuaternionMlpConfig::new(12, hidden.to_vec(), 2)
        .with_seed(seed)
        .init(&burn::tensor::Device::flex())
        .to_policy_file(id, &env.config_hash(), 2);
    f.observation = env.observation_names().to_vec();
    f.save(path).unwrap();
    path.to_path_buf()
}

const SUMMARY_KEYS: [&str; 14] = [
    "peak_body",
    "peak_wheel_l",
    "peak_wheel_r",
    "peak_acc",
    "rms_acc",
    "peak_roll",
    "rms_roll",
    "max_travel",
    "rms_travel_l",
    "rms_travel_r",
    "contact_loss_frac",
    "cavitation_frac",
    "peak_pressure",
    "min_pressure",
];

#[test]
fn simulate_writes_trajectory_summary_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = hisrl(&[
        "simulate",
        "--suspension",
        "his-paper",
        "--scenario",
        "bump-right",
        "--duration",
        "1.5",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON only");
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(stdout, file);
    for key in SUMMARY_KEYS {
        assert!(file[key].is_number(), "summary.json lacks {key}: {file}");
    }
    assert_eq!(file["suspension"], "his-paper");
    assert_eq!(file["scenario"], "bump-right");
    assert_eq!(file["controller"], "uncontrolled");

    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let expected = [
        "t",
        "x_s",
        "theta",
        "x_ul",
        "x_ur",
        "x_gl",
        "x_gr",
        "acc_s",
        "acc_theta",
        "s_l",
        "s_r",
        "tyre_l",
        "tyre_r",
        "u_l",
        "u_r",
        "a_y",
        "p_ml_lower",
    ];
    assert_eq!(&header[..expected.len()], &expected);
    assert_eq!(header.len(), 16 + 8, "one pressure column per node");
    assert_eq!(
        csv.lines().count(),
        1 + 301,
        "header + t = 0 .. 1.5 s at 5 ms"
    );
    for png in [
        "body_heave.png",
        "roll.png",
        "wheels.png",
        "travel.png",
        "tyre_loads.png",
        "pressures.png",
    ] {
        assert!(is_png(&out.join(png)), "{png} is not a drawn PNG");
    }
}

#[test]
fn passive_summary_has_no_pressures() {
    let dir = tempfile::tempdir().unwrap();
    let o = hisrl(&[
        "simulate",
        "--suspension",
        "passive",
        "--scenario",
        "bump-both",
        "--duration",
        "1",
        "--out",
        dir.path().to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["peak_pressure"].is_null());
    assert_eq!(v["peak_roll"], 0.0, "symmetric input, no roll");
    assert!(!dir.path().join("pressures.png").exists());
}

#[test]
fn an_unknown_suspension_is_exit_code_2_naming_the_field_and_choices() {
    let o = hisrl(&[
        "simulate",
        "--suspension",
        "his-papr",
        "--scenario",
        "bump-right",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("`suspension`") && err.contains("his-paper-precharged"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}

#[test]
fn a_bad_value_is_exit_code_2_naming_the_flag() {
    let o = hisrl(&["simulate", "--scenario", "bump-right", "--speed", "-3"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("speed"), "{err}");
    let o = hisrl(&["simulate", "--scenario", "bump-sideways"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bump-right"));
}

#[test]
fn cornering_reports_roll_metrics_and_refuses_an_impossible_turn() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let run = |suspension: &str| {
        let o = hisrl(&[
            "simulate",
            "--suspension",
            suspension,
            "--scenario",
            "cornering",
            "--out",
            out,
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["steady_roll"].as_f64().unwrap()
    };
    let (passive, his) = (run("passive"), run("his-classic"));
    assert!(passive > 0.01 && his < 0.67 * passive, "{passive} {his}");
    let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    // column a_y holds the held 0.4 g
    assert!((last[15] - 0.4 * 9.80665).abs() < 1e-9, "{}", last[15]);
    let o = hisrl(&[
        "simulate",
        "--scenario",
        "fishhook",
        "--lateral-g",
        "5",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("lateral_g") && err.contains("1.5 g"), "{err}");
}

#[test]
fn modes_json_lists_the_four_passive_modes() {
    let o = hisrl(&["modes", "--suspension", "passive", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    for m in modes {
        assert!(m["freq_hz"].is_number() && m["damping_ratio"].is_number());
        assert!(m["label"].is_string());
    }
}

#[test]
fn modes_of_the_full_car_his_show_warp_on_the_springs_and_roll_stiffened() {
    let o = hisrl(&["modes", "--suspension", "full-car-his", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let labels: Vec<&str> = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["label"].as_str().unwrap())
        .collect();
    for l in [
        "body bounce",
        "body pitch",
        "body roll",
        "wheel hop in warp",
    ] {
        assert!(labels.contains(&l), "{l} missing from {labels:?}");
    }
    let p = v["pattern_stiffness"].as_array().unwrap();
    let total = |name: &str| {
        p.iter().find(|x| x["pattern"] == name).unwrap()["total"]
            .as_f64()
            .unwrap()
    };
    let springs = |name: &str| {
        p.iter().find(|x| x["pattern"] == name).unwrap()["mechanical"]
            .as_f64()
            .unwrap()
    };
    assert!((total("warp") / springs("warp") - 1.0).abs() < 0.05);
    assert!(total("roll") >= 2.0 * springs("roll"));
    // and the text table, from any directory
    let o = Command::new(env!("CARGO_BIN_EXE_hisrl"))
        .args(["modes", "--suspension", "full-car-his"])
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && text.contains("warp"), "{text}");
}

#[test]
fn full_car_articulation_writes_its_files_and_lifts_only_the_bar_car() {
    let dir = tempfile::tempdir().unwrap();
    let o = hisrl(&[
        "full-car",
        "--scenario",
        "articulation",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let lifted: Vec<(String, bool)> = v["cars"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["suspension"].as_str().unwrap().to_string(),
                c["wheel_lifted"].as_bool().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        lifted,
        [
            ("full-car-passive".to_string(), false),
            ("full-car-arb".to_string(), true),
            ("full-car-his".to_string(), false)
        ]
    );
    for f in ["lightest_tyre.png", "roll.png", "pitch.png"] {
        assert!(is_png(&dir.path().join(f)), "{f}");
    }
    let csv = std::fs::read_to_string(dir.path().join("full-car-his.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains("tyre_load_rr"));
    let bad = hisrl(&[
        "full-car",
        "--scenario",
        "warp",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("articulation, bump-left"));
}

#[test]
fn frf_of_a_full_car_writes_heave_roll_and_pitch_beside_the_impedance_method() {
    let dir = tempfile::tempdir().unwrap();
    let o = hisrl(&[
        "frf",
        "--suspension",
        "full-car-his",
        "--points",
        "40",
        "--json",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // the finite-difference linearisation against the hand-assembled impedance method
    assert!(v["impedance_deviation_below_20hz"].as_f64().unwrap() < 0.02);
    let csv = std::fs::read_to_string(dir.path().join("frf.csv")).unwrap();
    assert_eq!(csv.lines().count(), 41);
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .contains("pitch_in_phase_gain_impedance"));
    for f in ["frf_body_heave.png", "frf_roll.png", "frf_pitch.png"] {
        assert!(is_png(&dir.path().join(f)), "{f}");
    }
}

#[test]
fn a_full_car_file_with_a_typo_is_its_own_error_and_an_unknown_preset_lists_the_full_cars() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/envs/presets/full_car/full-car-his.toml"
    ))
    .unwrap()
    .replace("anti_roll_bar = 0.0", "anti_roll_barr = 0.0");
    let path = dir.path().join("typo.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().to_str().unwrap();
    let file = path.to_str().unwrap();
    for args in [
        vec!["modes", "--suspension", file],
        vec!["frf", "--suspension", file, "--out", out],
    ] {
        let cmd = args[0];
        let o = hisrl(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains("anti_roll_barr"), "{cmd}: {err}");
    }
    let o = hisrl(&[
        "full-car",
        "--suspension",
        path.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = hisrl(&["modes", "--suspension", "full-car-hiss"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.contains("full-car-his") && err.contains("his-classic"),
        "{err}"
    );
}

#[test]
fn frf_writes_csv_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let o = hisrl(&[
        "frf",
        "--suspension",
        "passive",
        "--points",
        "50",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.path().join("frf.csv")).unwrap();
    assert_eq!(csv.lines().count(), 51);
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .contains("body_heave_in_phase_gain_impedance"));
    assert!(is_png(&dir.path().join("frf_body_heave.png")));
}

#[test]
fn road_writes_profile_psd_plots_and_recovers_the_class() {
    let dir = tempfile::tempdir().unwrap();
    let o = hisrl(&[
        "road",
        "--class",
        "E",
        "--seed",
        "3",
        "--out",
        dir.path().to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for track in ["left", "right"] {
        assert_eq!(v["tracks"][track]["fitted_class"], "E", "{v}");
        let g = v["tracks"][track]["g_d_n0"].as_f64().unwrap();
        assert!((10.0 * (g / 4096e-6).log10()).abs() < 1.0);
    }
    let profile = std::fs::read_to_string(dir.path().join("profile.csv")).unwrap();
    assert_eq!(profile.lines().next(), Some("x,z_l,z_r"));
    assert_eq!(profile.lines().count(), 1 + 250_001, "5 km at 2 cm");
    let psd = std::fs::read_to_string(dir.path().join("psd.csv")).unwrap();
    assert_eq!(
        psd.lines().count(),
        1 + 7,
        "seven octave bands 0.02-2 cycles/m"
    );
    assert!(is_png(&dir.path().join("profile.png")) && is_png(&dir.path().join("psd.png")));
}

#[test]
fn simulate_on_a_random_road_reports_the_iso_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let run = |seed: &str| {
        let o = hisrl(&[
            "simulate",
            "--suspension",
            "passive",
            "--scenario",
            "road",
            "--class",
            "C",
            "--speed",
            "15",
            "--duration",
            "4",
            "--seed",
            seed,
            "--out",
            dir.path().to_str().unwrap(),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let v = run("1");
    for key in [
        "rms_acc_w",
        "rms_roll_acc_w",
        "vdv_w",
        "rms_tyre_dyn",
        "energy_j",
    ] {
        assert!(v[key].is_number(), "{key} missing: {v}");
    }
    assert!(v["rms_acc_w"].as_f64().unwrap() > 0.1);
    assert_eq!(v["class"], "C");
    assert_eq!(run("1"), v, "same seed, same numbers");
    assert_ne!(run("2")["rms_acc_w"], v["rms_acc_w"]);
}

#[test]
fn a_bad_road_class_names_the_field_and_the_classes() {
    let o = hisrl(&["road", "--class", "Z"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("`class`") && err.contains("A, B, C"), "{err}");
}

#[test]
fn envs_lists_and_describes_with_quaternion_groups() {
    let o = hisrl(&["envs", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let ids: Vec<&str> = v["envs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["id"].as_str().unwrap())
        .collect();
    for id in [
        "HisPaper-Active-v0",
        "HisPaper-SemiActive-v0",
        "HisClassic-Active-v0",
        "Passive-Active-v0",
        "HisPaper-BumpRight-v0",
    ] {
        assert!(ids.contains(&id), "{id} missing from {ids:?}");
    }
    let o = hisrl(&["envs", "--describe", "HisPaper-Active-v0", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["quaternion_groups"].as_array().unwrap().len(), 3);
    assert_eq!(v["action_space"]["low"].as_array().unwrap().len(), 2);
    let o = hisrl(&["envs", "--describe", "Nope-v0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("HisPaper-Active-v0"));
}

#[test]
fn compare_writes_json_markdown_and_plots_with_cis() {
    let dir = tempfile::tempdir().unwrap();
    let o = hisrl(&[
        "compare",
        "--env",
        "Passive-Active-v0",
        "--baselines",
        "skyhook,lqr,h2,lqg",
        "--episodes",
        "3",
        "--set",
        "episode.seconds=2",
        "--out",
        dir.path().to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["episodes"], 3);
    assert_eq!(v["seeds"].as_array().unwrap().len(), 3);
    let lqr = &v["controllers"]["lqr (oracle)"]["rms_acc_w"];
    let (m, lo, hi) = (
        lqr["mean"].as_f64().unwrap(),
        lqr["ci95"][0].as_f64().unwrap(),
        lqr["ci95"][1].as_f64().unwrap(),
    );
    assert!(lo <= m && m <= hi);
    // the LQR oracle's change against the uncontrolled suspension, paired over the same roads, with its interval
    let d = &v["change_vs_uncontrolled"]["lqr (oracle)"]["rms_acc_w"];
    let (m, lo, hi) = (
        d["mean"].as_f64().unwrap(),
        d["ci95"][0].as_f64().unwrap(),
        d["ci95"][1].as_f64().unwrap(),
    );
    assert!(lo <= m && m <= hi && hi < -0.2, "{d}");
    assert!(v["change_vs_uncontrolled"].get("uncontrolled").is_none());
    assert_eq!(v["roads"]["set"], "test");
    assert_eq!(v["early_terminations"]["skyhook"], serde_json::json!({}));
    assert!(v["scenarios"]["bump-right"]["skyhook"]["peak_body"].is_number());
    // on the flat road nothing moves the passive car: whatever moves there is a controller's
    let flat = &v["scenarios"]["flat"]["uncontrolled"];
    assert!(flat["peak_roll"].as_f64().unwrap() < 1e-9, "{flat}");
    assert!(flat["rms_acc_w"].as_f64().unwrap() < 1e-6, "{flat}");
    // the manoeuvres: a held 0.4 g turn rolls the body, the fishhook ends back upright
    let corner = &v["scenarios"]["cornering"]["uncontrolled"];
    assert!(corner["steady_roll"].as_f64().unwrap() > 0.01, "{corner}");
    assert!(
        v["scenarios"]["fishhook"]["uncontrolled"]["peak_ltr"]
            .as_f64()
            .unwrap()
            > 0.1
    );
    assert!(dir.path().join("compare.md").exists());
    for png in [
        "bump_right_body.png",
        "psd_body_acc.png",
        "bars.png",
        "pareto.png",
    ] {
        assert!(is_png(&dir.path().join(png)), "{png}");
    }
    // the optimal references and their Pareto study beside the comparison
    for row in ["h2 (oracle)", "lqg"] {
        assert!(
            v["controllers"][row]["rms_acc_w"]["mean"].is_number(),
            "{row}"
        );
    }
    // every controller's return, its cost by term and its score against the reward's optima
    for row in [
        "uncontrolled",
        "skyhook",
        "lqr (oracle)",
        "h2 (oracle)",
        "lqg",
    ] {
        let ret = v["returns"][row]["mean"].as_f64().unwrap();
        let cost = v["controllers"][row]["episode_cost"]["mean"]
            .as_f64()
            .unwrap();
        assert!(
            (ret + cost).abs() < 1e-9 * cost.abs(),
            "{row}: {ret} vs {cost}"
        );
        assert!(
            v["controllers"][row]["cost_travel"]["mean"].is_number(),
            "{row}"
        );
        for reference in ["lqg", "h2 (oracle)"] {
            assert!(
                v["score"][row][reference]["mean"].is_number(),
                "{row} {reference}"
            );
        }
    }
    assert_eq!(v["score"]["lqg"]["lqg"]["mean"], 1.0);
    assert_eq!(v["score"]["uncontrolled"]["lqg"]["mean"], 0.0);
    let md = std::fs::read_to_string(dir.path().join("compare.md")).unwrap();
    assert!(
        md.contains("## The objective") && md.contains("score vs `lqg`"),
        "{md}"
    );
    assert!(is_png(&dir.path().join("cost_terms.png")));
    let front: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("pareto.json")).unwrap()).unwrap();
    // three h2 fronts over travel, skyhook's gain, h2's chatter penalty
    assert_eq!(front["fronts"].as_array().unwrap().len(), 5);
    assert!(front["matched"]["penalties"]["travel"].as_f64().unwrap() > 0.0);
}

#[test]
fn simulate_with_a_controller_records_its_forces() {
    let dir = tempfile::tempdir().unwrap();
    let run = |controller: &str| -> serde_json::Value {
        let out = dir.path().join(controller);
        let o = hisrl(&[
            "simulate",
            "--suspension",
            "passive",
            "--scenario",
            "bump-right",
            "--controller",
            controller,
            "--duration",
            "1",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let (none, sky) = (run("uncontrolled"), run("skyhook"));
    assert_eq!(sky["controller"], "skyhook");
    // the uncontrolled car does no actuator work; skyhook does, and damps the roll the
    // one-sided bump excites (measured −28 %: a controller that were dropped would fail this)
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    assert_eq!(f(&none, "energy_j"), 0.0);
    assert!(f(&sky, "energy_j") > 10.0, "{sky}");
    assert!(
        f(&sky, "peak_roll") < 0.8 * f(&none, "peak_roll"),
        "{} vs {}",
        f(&sky, "peak_roll"),
        f(&none, "peak_roll")
    );
}

#[test]
fn bench_json_has_the_figures() {
    let o = hisrl(&["bench", "--seconds", "0.05", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "env_nonlinear_steps_per_s",
        "env_linear_steps_per_s",
        "vec_env_steps_per_s",
        "vec_env_threads",
        "ppo_env_steps_per_s",
        "env_nonlinear_substeps_per_step",
        "env_recipe_steps_per_s",
        "ppo_vs_one_env",
    ] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    // the profile names every phase of the loop, and its rows add up to the wall time per
    // step: the environment and the learner both take time
    let profile = v["ppo_us_per_step"].as_object().unwrap();
    let us = |k: &str| profile[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    for k in [
        "env step",
        "rollout inference",
        "loss forward",
        "loss backward",
        "optimizer",
    ] {
        assert!(us(k) > 0.0, "{k}: {profile:?}");
    }
    let total: f64 = profile.values().filter_map(|u| u.as_f64()).sum();
    let end_to_end = 1e6 / v["ppo_env_steps_per_s"].as_f64().unwrap();
    // the rows are the wall time split: equal up to rounding (1e-9 relative)
    assert!(
        (total / end_to_end - 1.0).abs() < 1e-9,
        "{total} vs {end_to_end}"
    );
}

#[test]
fn bench_all_has_a_row_per_registered_env_with_its_integrator_work() {
    let o = hisrl(&["bench", "--env", "all", "--seconds", "0.02", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v["envs"].as_array().unwrap();
    let ids: Vec<&str> = rows.iter().map(|r| r["env"].as_str().unwrap()).collect();
    assert_eq!(ids, hisrl::envs::env::env_ids());
    for r in rows {
        for key in [
            "env_nonlinear_steps_per_s",
            "env_nonlinear_substeps_per_step",
        ] {
            assert!(r[key].as_f64().unwrap() > 0.0, "{key} of {}", r["env"]);
        }
        // the full car has no linear mode: its linear figure is null
        let full_car = r["env"].as_str().unwrap().starts_with("FullCar");
        let linear = r["env_linear_steps_per_s"].as_f64();
        assert_eq!(linear.is_none(), full_car, "{r}");
        assert!(linear.is_none_or(|l| l > 0.0), "{r}");
        // error control rejects a few trial steps, never most of them
        let (sub, rejected) = (
            r["env_nonlinear_substeps_per_step"].as_f64().unwrap(),
            r["env_nonlinear_rejected_per_step"].as_f64().unwrap(),
        );
        assert!(sub >= 1.0 && rejected < 0.5 * sub, "{r}");
        // the precharged HIS runs on the exponential step, the 1-atm networks on RK4, whose
        // stability cap (0.46 ms on his-paper) forces at least 5 ms / 0.46 ms sub-steps
        let (id, method) = (
            r["env"].as_str().unwrap(),
            r["env_nonlinear_integrator"].as_str().unwrap(),
        );
        if id.starts_with("HisClassic") || id == "FullCar-HisClassic-Active-v0" {
            assert_eq!(method, "exponential", "{r}");
        } else if id.starts_with("HisPaper") {
            assert!(method == "rk4" && sub >= 10.0, "{r}");
        }
    }
}

#[test]
fn compare_takes_untrained_and_a_policy_file_and_refuses_a_mismatched_one() {
    let dir = tempfile::tempdir().unwrap();
    let path = untrained_policy("Passive-Active-v0", &[16], 4, &dir.path().join("mine.json"));
    let out = dir.path().join("cmp");
    let o = hisrl(&[
        "compare",
        "--env",
        "Passive-Active-v0",
        "--baselines",
        "untrained",
        "--policy",
        path.to_str().unwrap(),
        "--episodes",
        "2",
        "--set",
        "episode.seconds=1",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["controllers"]["untrained"]["rms_acc_w"]["mean"].is_number());
    assert!(
        v["controllers"]["policy:mine"]["rms_acc_w"]["mean"].is_number(),
        "{}",
        v["controllers"]
    );
    let o = hisrl(&[
        "compare",
        "--env",
        "HisPaper-SemiActive-v0",
        "--baselines",
        "uncontrolled",
        "--policy",
        path.to_str().unwrap(),
        "--episodes",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("mine.json"));
}

/// A tiny PPO run on the passive car: 2 envs × 32 steps × 4 updates, quarter-second episodes.
const TINY: [&str; 22] = [
    "--set",
    "env.id=Passive-Active-v0",
    "--set",
    "env.set=['episode.seconds=0.25']",
    "--set",
    "env.num_envs=2",
    "--set",
    "ppo.rollout_steps=32",
    "--set",
    "ppo.minibatch_size=16",
    "--set",
    "ppo.total_steps=256",
    "--set",
    "network.actor_hidden=[8]",
    "--set",
    "eval.episodes=1",
    "--set",
    "ppo.checkpoint_every_steps=128",
    "--set",
    "ppo.eval_every_steps=128",
    "--set",
    "name=tiny",
];

#[test]
fn train_writes_logs_checkpoints_policy_and_comparison_then_eval_and_resume_read_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("train");
    let mut args = vec!["train"];
    args.extend(TINY);
    args.extend([
        "--compare-episodes",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let o = hisrl(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["steps"], 256);
    assert!(v["validation"]["change_vs_uncontrolled"].is_number());
    assert_eq!(v["validation"]["first_seed"], 2_000_000_000u64);
    assert_eq!(v["compare"]["roads"]["set"], "test");
    let cmp = &v["compare"]["controllers"];
    for name in ["uncontrolled", "lqr (oracle)", "untrained", "policy:tiny"] {
        assert!(cmp[name]["rms_acc_w"]["mean"].is_number(), "{name}: {cmp}");
    }
    let run = out.join("checkpoints/tiny");
    assert_eq!(
        std::fs::read_to_string(run.join("latest")).unwrap().trim(),
        "step_0000000256"
    );
    for f in [
        "agent.bpk",
        "optimizer.json",
        "state.json",
        "config.toml",
        "policy.json",
    ] {
        assert!(run.join("step_0000000256").join(f).exists(), "{f}");
    }
    assert!(run.join("policy.json").exists());
    let csv = std::fs::read_to_string(out.join("runs/tiny/scalars.csv")).unwrap();
    for tag in [
        "charts/SPS",
        "losses/approx_kl",
        "eval/rms_acc_w",
        "eval/change_vs_uncontrolled",
    ] {
        assert!(csv.contains(tag), "{tag}");
    }
    let events = std::fs::read_dir(out.join("runs/tiny"))
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            name.to_string_lossy().starts_with("events.out.tfevents.")
        })
        .count();
    assert_eq!(events, 1);
    assert!(out.join("compare/tiny/compare.json").exists());

    // eval of the run directory
    let eval_out = dir.path().join("eval");
    let o = hisrl(&[
        "eval",
        "--checkpoint",
        run.to_str().unwrap(),
        "--episodes",
        "2",
        "--out",
        eval_out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["env"], "Passive-Active-v0");
    assert!(v["metrics"]["rms_acc_w"]["ci95"][1].is_number());
    assert!(v["change_vs_uncontrolled"]["rms_acc_w"]["ci95"][0].is_number());
    assert_eq!(v["env_overrides"][0], "episode.seconds=0.25");
    assert!(eval_out.join("eval.json").exists());

    // the policy pins its env (overrides included): asking for another one is refused, naming
    // the first difference, unless --allow-env-mismatch
    let policy: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("policy.json")).unwrap()).unwrap();
    assert_eq!(policy["env"]["config"]["episode"]["seconds"], 0.25);
    assert_eq!(policy["env"]["suspension"]["name"], "passive");
    let mismatch = [
        "eval",
        "--checkpoint",
        run.to_str().unwrap(),
        "--episodes",
        "1",
        "--set",
        "action.max_force=3000",
        "--out",
        eval_out.to_str().unwrap(),
    ];
    let o = hisrl(&mismatch);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("action.max_force") && err.contains("--allow-env-mismatch"),
        "{err}"
    );
    let mut allowed = mismatch.to_vec();
    allowed.push("--allow-env-mismatch");
    let o = hisrl(&allowed);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // resuming a finished run with a longer budget continues from its last checkpoint
    let o = hisrl(&[
        "train",
        "--resume",
        run.to_str().unwrap(),
        "--set",
        "ppo.total_steps=384",
        "--compare-episodes",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("resuming tiny"));
    assert_eq!(
        std::fs::read_to_string(run.join("latest")).unwrap().trim(),
        "step_0000000384"
    );

    // resume refuses changes of the model or the rollout's shape, naming the field
    for (bad, field) in [
        ("network.actor_hidden=[12]", "network"),
        ("env.num_envs=4", "env.num_envs"),
        ("ppo.rollout_steps=8", "ppo.rollout_steps"),
    ] {
        let o = hisrl(&[
            "train",
            "--resume",
            run.to_str().unwrap(),
            "--set",
            bad,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("`{field}`")), "{bad}: {err}");
    }
    assert_eq!(
        std::fs::read_to_string(run.join("latest")).unwrap().trim(),
        "step_0000000384"
    );

    // the same run again is refused (exit 2, naming the ways on) and leaves the run intact;
    // with --force it is replaced
    let mut again = vec!["train"];
    again.extend(TINY);
    again.extend(["--compare-episodes", "0", "--out", out.to_str().unwrap()]);
    let o = hisrl(&again);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--force") && err.contains("--resume"), "{err}");
    assert!(run.join("step_0000000384/state.json").exists());
    again.push("--force");
    let o = hisrl(&again);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(run.join("latest")).unwrap().trim(),
        "step_0000000256"
    );
    assert!(!run.join("step_0000000384").exists());

    // a corrupt checkpoint is exit code 2 naming the file
    let state = run.join("step_0000000256/state.json");
    std::fs::write(&state, "{").unwrap();
    let o = hisrl(&[
        "train",
        "--resume",
        run.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("state.json"));
}

#[test]
fn train_refuses_bad_settings_with_exit_code_2_naming_the_field() {
    // a previous run of the default name must survive a refused command (it was deleted before
    // the env id was checked)
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let previous = dir.path().join("checkpoints/ppo-default/keep.txt");
    std::fs::create_dir_all(previous.parent().unwrap()).unwrap();
    std::fs::write(&previous, "a user's run").unwrap();
    let o = hisrl(&["train", "--out", out, "--set", "ppo.clip_coef=-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("ppo.clip_coef"));
    for bad in ["env.id=NoSuchEnv-v0", "env.set=['road.speed=[1e9, 1e9]']"] {
        let o = hisrl(&["train", "--out", out, "--set", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("NoSuchEnv-v0") || err.contains("road.speed"),
            "{err}"
        );
        assert!(!err.contains("replacing"), "{err}");
    }
    // evaluation during training may not use the test roads
    let o = hisrl(&["train", "--out", out, "--set", "eval.seed=1000000000"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("eval.seed"));
    // compare's roads lie inside one seed set
    let o = hisrl(&[
        "compare",
        "--seed",
        "1999999999",
        "--episodes",
        "3",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--seed"));
    assert!(previous.exists(), "the previous run was deleted");
    let o = hisrl(&["eval", "--checkpoint", "/nonexistent/policy.json"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn paper_writes_the_report_table_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let policy = untrained_policy("HisPaper-Active-v0", &[8], 3, &dir.path().join("his.json"));
    let out = dir.path().join("paper");
    let o = hisrl(&[
        "paper",
        "--policy",
        policy.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let peaks = v["paper_peaks"].as_array().unwrap();
    assert_eq!(peaks.len(), 5);
    // the table's columns are the simulated peaks: on one anchor, HIS minus passive in the
    // table is HIS minus passive in the results
    let col = |c: usize| peaks[0]["ours_absolute"][c].as_f64().unwrap();
    let peak = |cfg: &str| {
        v["results"]["bump-both"][cfg]["peak_body"]
            .as_f64()
            .unwrap()
    };
    assert!(
        ((col(1) - col(0)) - (peak("HIS") - peak("passive"))).abs() < 1e-9,
        "{peaks:?}"
    );
    // the paper's-method QNN (default: the shipped checkpoints/emulator-paper), PPO and the
    // references, on both suspensions
    for study in [&v, &v["his_classic"]] {
        for cfg in [
            "HIS + QNN (the paper's method)",
            "HIS + PPO",
            "HIS + skyhook",
            "HIS + H2",
        ] {
            assert!(
                study["results"]["road-C"][cfg]["rms_acc_w"]
                    .as_f64()
                    .unwrap()
                    > 0.0,
                "{cfg}"
            );
        }
    }
    assert_eq!(v["his_classic"]["suspension"], "his-classic");
    assert!(v["his_classic"]["paper_policy"]
        .as_str()
        .unwrap()
        .contains("emulator-classic"));
    // every claim names its suspension and controller and says whether it holds: claim 1 per
    // suspension, then peaks and road comfort per controller (4 each)
    let claims = v["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 2 * (1 + 2 * 4));
    for c in claims {
        assert!(c["holds"].is_boolean() && !c["evidence"].as_str().unwrap().is_empty());
    }
    assert!(claims.iter().any(|c| c["suspension"] == "his-classic"
        && c["controller"]
            .as_str()
            .unwrap()
            .contains("the paper's method")));
    assert!(v["paper_policy"]
        .as_str()
        .unwrap()
        .contains("emulator-paper"));
    let md = std::fs::read_to_string(out.join("paper.md")).unwrap();
    assert!(md.contains("Where we agree with the paper"));
    assert!(md.contains("which hold, with which controller, on which suspension"));
    for png in [
        "body_bump_both.png",
        "body_bump_right.png",
        "wheel_bump_both.png",
        "right_wheel_bump_right.png",
        "left_wheel_bump_right.png",
        "body_acc_road.png",
    ] {
        assert!(is_png(&out.join(png)), "{png}");
        assert!(is_png(&out.join(format!("his_classic_{png}"))), "{png}");
    }
    // a policy for another observation layout (16 observations, the lateral group on) is
    // refused, naming both sizes; so is a missing file
    let wide = dir.path().join("wide.json");
    hisrl::envs::policy::PolicyFile::zeros("HisPaper-Active-v0", "0", 16, 2, &[8])
        .save(&wide)
        .unwrap();
    for (policy, says) in [
        (wide.as_path(), "obs 16"),
        (Path::new("/nonexistent.json"), "nonexistent"),
    ] {
        let o = hisrl(&[
            "paper",
            "--policy",
            policy.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(says), "{err}");
    }
    // a paper-objective QNN of another suspension is refused, naming both
    let classic = untrained_policy("HisClassic-Active-v0", &[8], 3, &dir.path().join("c.json"));
    let o = hisrl(&[
        "paper",
        "--policy",
        policy.to_str().unwrap(),
        "--paper-policy",
        classic.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("his-classic") && err.contains("his-paper"),
        "{err}"
    );
}

#[test]
fn inputs_that_imply_huge_memory_or_time_are_refused_before_they_are_spent() {
    // each once aborted on an allocation (exit 134) or ran for minutes
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let cases: [(&[&str], &str); 9] = [
        (
            &[
                "simulate",
                "--suspension",
                "passive",
                "--scenario",
                "bump-left",
                "--duration",
                "1e12",
            ],
            "`duration` must be in (0, 3600] s",
        ),
        (
            &[
                "simulate",
                "--suspension",
                "passive",
                "--scenario",
                "bump-left",
                "--speed",
                "1e9",
            ],
            "`speed` must be in (0, 60] m/s",
        ),
        (
            &[
                "simulate",
                "--suspension",
                "passive",
                "--scenario",
                "bump-both",
                "--bump-height",
                "3000",
            ],
            "`bump_height` must be in [-0.25, 0.25] m",
        ),
        (
            &["road", "--length", "1e12"],
            "`--length` must be in [2000, 1 000 000] m",
        ),
        (
            &["road", "--dx", "1e-9"],
            "`--dx` must be in [0.001, 0.1] m",
        ),
        (
            &["frf", "--points", "1000000000"],
            "`--points` must be in 2 to 100 000",
        ),
        (
            &[
                "compare",
                "--episodes",
                "1000000000",
                "--baselines",
                "uncontrolled",
            ],
            "`--episodes` must be in 1 to 10000",
        ),
        (
            &[
                "train",
                "--set",
                "env.num_envs=100000000",
                "--set",
                "name=huge",
            ],
            "`env.num_envs` must be in 1 to 4096",
        ),
        (
            &[
                "train",
                "--set",
                "env.set=[\"action.max_force=1e9\"]",
                "--set",
                "name=huge",
            ],
            "`action.max_force` must be in (0, 20000] N",
        ),
    ];
    for (args, message) in cases {
        let mut all = args.to_vec();
        all.extend(["--out", out]);
        let o = hisrl(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(message), "{args:?}: {err}");
    }
}

#[test]
fn soak_steps_every_env_without_panics_or_non_finite_values() {
    let o = hisrl(&["soak", "--steps", "1500", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["failures"], 0);
    let envs = v["envs"].as_object().unwrap();
    assert_eq!(
        envs.len(),
        hisrl::envs::env::env_ids().len(),
        "every registered env"
    );
    for (id, r) in envs {
        assert_eq!(r["steps"], 1500, "{id}");
        assert_eq!(r["panics"], 0, "{id}");
        assert_eq!(r["non_finite"], 0, "{id}");
        // every termination carries its reason
        assert!(
            !r["terminated"]
                .as_object()
                .unwrap()
                .contains_key("unstated"),
            "{id}"
        );
    }
    let again = hisrl(&[
        "soak",
        "--steps",
        "1500",
        "--json",
        "--env",
        "HisPaper-Active-v0",
    ]);
    let w: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(
        w["envs"]["HisPaper-Active-v0"], v["envs"]["HisPaper-Active-v0"],
        "the same seed gives the same report, alone or beside the other envs"
    );
}

#[test]
fn grid_writes_json_and_heat_maps_and_refuses_bad_axes_by_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("grid");
    let o = hisrl(&[
        "grid",
        "--env",
        "HisClassic-Active-v0",
        "--controllers",
        "uncontrolled,skyhook",
        "--episodes",
        "2",
        "--speeds",
        "10,15",
        "--classes",
        "C",
        "--perturbations",
        "payload,lag-8ms",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cells = j["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 4, "two speeds, then two perturbations");
    for c in cells {
        assert_eq!(c["seeds"], j["seeds"]);
        let s = &c["change_vs_uncontrolled"]["skyhook"]["rms_acc_w"];
        assert!(s["mean"].is_f64() && s["ci95"].as_array().unwrap().len() == 2);
    }
    assert_eq!(
        j["perturbations"][1]["perturbation"]["kind"],
        "actuator_lag"
    );
    for f in ["grid_skyhook.png", "grid_one_at_a_time.png"] {
        assert!(is_png(&out.join(f)), "{f}");
    }
    assert!(std::fs::read_to_string(out.join("grid.md"))
        .unwrap()
        .contains("payload +2 passengers"));
    for (flag, value, named) in [
        ("--speeds", "15,fast", "--speeds"),
        ("--speeds", "90", "--speeds"),
        ("--classes", "C,Q", "--classes"),
        ("--perturbations", "payload,warp", "--perturbations"),
        ("--episodes", "0", "--episodes"),
        ("--controllers", "uncontrolled,passive", "controller"),
        ("--env", "NoSuch-v0", "NoSuch-v0"),
    ] {
        let o = hisrl(&["grid", flag, value, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(named), "{flag} {value}: {err}");
    }
}

#[test]
fn export_writes_the_onnx_graph_from_any_directory_and_refuses_bad_arguments_by_name() {
    use hisrl::envs::policy::{OnnxPolicy, QnnPolicy};
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_hisrl"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .expect("the hisrl binary runs")
    };
    // the shipped checkpoint by its relative path, from a directory outside the checkout
    let shipped = ["export", "--policy", "checkpoints/ppo-default"];
    let o = run(&[
        &shipped[..],
        &["--format", "onnx", "--out", "sub/policy.onnx"],
    ]
    .concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let step = Path::new(env!("CARGO_MANIFEST_DIR")).join("checkpoints/ppo-default");
    let step = step.join(std::fs::read_to_string(step.join("latest")).unwrap().trim());
    let policy = QnnPolicy::load(&step.join("policy.json")).unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let input = format!("obs    float32 [batch, {}]", policy.file().obs_dim);
    assert!(stdout.contains(&input), "{stdout}");
    assert!(stdout.contains("force  float32 [batch, 2] [N]"), "{stdout}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("wrote sub/policy.onnx"));
    let written = std::fs::read(dir.path().join("sub/policy.onnx")).unwrap();
    assert_eq!(written, OnnxPolicy::new(&policy).to_bytes());

    // bad arguments: exit 2, naming the flag or the file
    for (args, expected) in [
        (&["--format", "tflite", "--out", "x.onnx"][..], "--format"),
        (&["--format", "tflite", "--out", "x.onnx"][..], "onnx"),
        (&[][..], "--out"),
    ] {
        let o = run(&[&shipped[..], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expected), "{args:?}: {err}");
    }
    std::fs::write(
        dir.path().join("bad.json"),
        "{\"format\": \"hisrl-policy\"}",
    )
    .unwrap();
    for (policy, expected) in [("missing.json", "cannot read"), ("bad.json", "not a valid")] {
        let o = run(&["export", "--policy", policy, "--out", "x.onnx"]);
        assert_eq!(o.status.code(), Some(2), "{policy}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expected) && err.contains(policy), "{err}");
    }
    // an output that cannot be written is a runtime failure naming it
    let o = run(&[&shipped[..], &["--out", "sub"]].concat());
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot write \"sub\""), "{err}");
    assert!(!dir.path().join("x.onnx").exists());
}
