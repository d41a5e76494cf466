//! The frozen quaternion policy: Hamilton-product layers, parameter count, file round trip,
//! pinned environments, and bad files as errors (not panics).
use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::env::{make, PlantConfig, SuspensionEnv};
use hisrl_envs::policy::{PolicyError, PolicyFile, QnnPolicy};
use hisrl_envs::runner::run_episode;

/// A 4 → 4 policy with one quaternion weight `w` and zero bias.
fn single(w: [f32; 4]) -> QnnPolicy {
    let mut f = PolicyFile::zeros("test", "0", 4, 4, &[]);
    let l = &mut f.layers[0];
    l.r = vec![vec![w[0]]];
    l.i = vec![vec![w[1]]];
    l.j = vec![vec![w[2]]];
    l.k = vec![vec![w[3]]];
    QnnPolicy::from_file(f, "test")
}

/// `(a,b,c,d) ⊗ (e,f,g,h)` as written in `docs/learning.md`.
fn hamilton(w: [f32; 4], x: [f32; 4]) -> [f32; 4] {
    let ([a, b, c, d], [e, f, g, h]) = (w, x);
    [
        a * e - b * f - c * g - d * h,
        a * f + b * e + c * h - d * g,
        a * g - b * h + c * e + d * f,
        a * h + b * g - c * f + d * e,
    ]
}

/// Pre-activation of the single layer (undo the output tanh).
fn pre(p: &mut QnnPolicy, x: [f32; 4]) -> [f32; 4] {
    let y = p.forward_blocked(&x);
    std::array::from_fn(|i| y[i].atanh())
}

fn close(a: [f32; 4], b: [f32; 4]) -> bool {
    // atanh of an f32 near ±0.5 loses ~1e-6: 1e-5 is the rounding budget
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-5)
}

#[test]
fn a_one_to_one_layer_is_the_hamilton_product() {
    let (w, x) = ([0.3, -0.2, 0.1, 0.25], [0.5, 0.4, -0.3, 0.2]);
    assert!(close(pre(&mut single(w), x), hamilton(w, x)));
}

#[test]
fn unit_real_weight_is_the_identity_and_unit_i_multiplies_by_i() {
    let x = [0.5, 0.4, -0.3, 0.2];
    assert!(close(pre(&mut single([1.0, 0.0, 0.0, 0.0]), x), x));
    // i ⊗ (e + f i + g j + h k) = −f + e i − h j + g k
    assert!(close(
        pre(&mut single([0.0, 1.0, 0.0, 0.0]), x),
        [-0.4, 0.5, -0.2, -0.3]
    ));
}

#[test]
fn the_layer_preserves_norms_as_the_hamilton_product_does() {
    let (w, x) = ([0.3, -0.2, 0.1, 0.25], [0.5, 0.4, -0.3, 0.2]);
    let y = pre(&mut single(w), x);
    let n = |q: [f32; 4]| q.iter().map(|v| v * v).sum::<f32>().sqrt();
    assert!((n(y) - n(w) * n(x)).abs() < 1e-5);
}

#[test]
fn a_qnn_has_about_four_times_fewer_weights_than_the_real_mlp() {
    let f = PolicyFile::zeros("x", "0", 16, 4, &[64, 64]);
    assert_eq!(
        f.parameter_count(),
        16 * 64 / 4 + 64 + 64 * 64 / 4 + 64 + 64 * 4 / 4 + 4
    );
    let real: usize = 16 * 64 + 64 + 64 * 64 + 64 + 64 * 4 + 4;
    let ratio = real as f64 / f.parameter_count() as f64;
    assert!(
        (3.5..4.0).contains(&ratio),
        "{real} / {} = {ratio}",
        f.parameter_count()
    );
}

#[test]
fn a_policy_file_round_trips_and_drives_an_environment() {
    let mut env = make("HisPaper-Active-v0", &["episode.seconds=1".into()]).unwrap();
    let mut f = PolicyFile::zeros(&env.config().id, &env.config_hash(), 12, 2, &[16]);
    // distinct, non-round values, so the round trip checks every digit of every weight
    let mut x = 0.1f32;
    for l in &mut f.layers {
        for m in [&mut l.r, &mut l.i, &mut l.j, &mut l.k] {
            for w in m.iter_mut().flatten() {
                x = (x * 7.13).sin();
                *w = x / 3.0;
            }
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.json");
    f.save(&path).unwrap();
    assert_eq!(PolicyFile::load(&path).unwrap(), f);
    let mut p = QnnPolicy::load_for(&path, &env).unwrap();
    assert_eq!(p.name(), "policy:p");
    let spec = env.episode();
    let rec = run_episode(&mut env, &mut p, spec, false).unwrap();
    assert_eq!(rec.summary.length, 200);
    assert!(rec.summary.metrics.rms_acc_w.is_finite());
    let mut action = [0.0f32; 2];
    p.act(
        &[0.3; 12],
        &PlantView {
            state: &[],
            road: hisrl_envs::corners::PerCorner::default(),
        },
        &mut action,
    );
    assert!(action.iter().all(|a| a.abs() <= 1.0));
}

#[test]
fn corrupt_truncated_and_mismatched_files_are_errors_naming_the_file() {
    let env = make("HisPaper-Active-v0", &[]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let good = PolicyFile::zeros("HisPaper-Active-v0", "0", 12, 2, &[16]);
    let text = serde_json::to_string(&good).unwrap();
    let truncated = dir.path().join("truncated.json");
    std::fs::write(&truncated, &text[..text.len() / 2]).unwrap();
    let e = QnnPolicy::load(&truncated).unwrap_err();
    assert!(matches!(e, PolicyError::Parse { .. }) && e.to_string().contains("truncated.json"));
    let garbage = dir.path().join("garbage.json");
    std::fs::write(&garbage, b"\x00\xffnot json").unwrap();
    assert!(matches!(
        QnnPolicy::load(&garbage),
        Err(PolicyError::Parse { .. })
    ));
    let mut bad = good.clone();
    bad.layers[1].k.pop();
    let shape = dir.path().join("shape.json");
    bad.save(&shape).unwrap();
    let e = QnnPolicy::load(&shape).unwrap_err().to_string();
    assert!(e.contains("layer 1 tensor `k`"), "{e}");
    let mut nan = good.clone();
    nan.layers[0].bias[3] = f32::NAN;
    let nan_path = dir.path().join("nan.json");
    std::fs::write(&nan_path, serde_json::to_string(&nan).unwrap()).unwrap();
    assert!(QnnPolicy::load(&nan_path).is_err());
    let mut renamed = good.clone();
    renamed.observation = vec!["something else".into(); 12];
    let renamed_path = dir.path().join("renamed.json");
    renamed.save(&renamed_path).unwrap();
    let e = QnnPolicy::load_for(&renamed_path, &env).unwrap_err();
    assert!(matches!(e, PolicyError::EnvMismatch { .. }), "{e}");
    // same sizes: the message names the entry that differs
    assert!(
        e.to_string()
            .contains("observation entry 0 is \"something else\" in the policy"),
        "{e}"
    );
    let other = PolicyFile::zeros("Passive-Active-v0", "0", 20, 2, &[16]);
    let other_path = dir.path().join("other.json");
    other.save(&other_path).unwrap();
    let e = QnnPolicy::load_for(&other_path, &env).unwrap_err();
    assert!(matches!(e, PolicyError::EnvMismatch { .. }), "{e}");
    assert!(e.to_string().contains("Passive-Active-v0"));
    assert!(matches!(
        QnnPolicy::load(&dir.path().join("missing.json")),
        Err(PolicyError::Read { .. })
    ));
}

#[test]
fn a_pinned_env_rebuilds_exactly_and_names_what_differs() {
    let env = make("HisClassic-Active-v0", &[]).unwrap();
    let pinned = env.pinned(&[]);
    // rebuilt from the pinned contents even when no preset of that name exists any more
    let mut renamed = pinned.clone();
    renamed.config.suspension = "a-preset-removed-since".into();
    let rebuilt = SuspensionEnv::from_pinned(&renamed).unwrap();
    assert_eq!(rebuilt.suspension(), env.suspension());
    assert_eq!(pinned.first_difference(&pinned.clone()), None);
    // a change of the suspension's contents (same preset name) changes the hash and is named
    let mut stiffer = pinned.clone();
    let PlantConfig::Half(s) = &mut stiffer.suspension else {
        panic!("a half car's pinned env holds its suspension")
    };
    s.vehicle.body_mass *= 1.1;
    assert_ne!(stiffer.hash(), pinned.hash());
    let d = pinned.first_difference(&stiffer).unwrap();
    assert!(d.starts_with("suspension.vehicle.body_mass:"), "{d}");
    // so does an env override; the overrides themselves are a record, not hashed
    let other = make("HisClassic-Active-v0", &["action.max_force=3000".into()]).unwrap();
    let d = pinned.first_difference(&other.pinned(&[])).unwrap();
    assert!(d.starts_with("config.action.max_force: 2000"), "{d}");
    let mut recorded = pinned.clone();
    recorded.overrides = vec!["episode.seconds=10".into()];
    assert_eq!(recorded.hash(), pinned.hash());
}

#[test]
fn a_pinned_env_from_before_a_new_config_field_still_matches() {
    // a policy file written before `road.flat_probability` existed lacks the key: it reads as
    // the default, and the env is the same one
    let env = make("HisClassic-Active-v0", &[]).unwrap();
    let pinned = env.pinned(&[]);
    let mut v = serde_json::to_value(&pinned).unwrap();
    v["config"]["road"]
        .as_object_mut()
        .unwrap()
        .remove("flat_probability");
    let old: hisrl_envs::env::PinnedEnv = serde_json::from_value(v).unwrap();
    assert_eq!(old.first_difference(&pinned), None);
}

/// A 16 → 16 → 4 policy of distinct weights for `HisClassic-Active-v0` with the lateral group,
/// mirror-symmetric under its env's mirror, with a symmetrised normaliser.
fn mirrored_policy() -> (SuspensionEnv, PolicyFile) {
    let env = make("HisClassic-Active-v0", &["observation.lateral=true".into()]).unwrap();
    let mirror = env.mirror().unwrap();
    let mut f = PolicyFile::zeros(&env.config().id, &env.config_hash(), 16, 2, &[16]);
    let mut x = 0.2f32;
    for l in &mut f.layers {
        for m in [&mut l.r, &mut l.i, &mut l.j, &mut l.k] {
            for w in m.iter_mut().flatten() {
                x = (x * 5.71).sin();
                *w = x / 2.0;
            }
        }
        for b in &mut l.bias {
            x = (x * 5.71).sin();
            *b = x / 4.0;
        }
    }
    let mut mean: Vec<f64> = (0..16).map(|i| 0.01 * i as f64).collect();
    let mut var: Vec<f64> = (0..16).map(|i| 0.5 + 0.1 * i as f64).collect();
    mirror.observation.symmetrize(&mut mean, &mut var);
    f.obs_norm = Some(hisrl_envs::policy::NormalizerFile { mean, var });
    f.observation = env.observation_names().to_vec();
    f.mirror = Some(mirror);
    (env, f)
}

#[test]
fn a_mirror_symmetric_policy_gives_the_mirrored_car_the_mirrored_action() {
    let (_, f) = mirrored_policy();
    let m = f.mirror.clone().unwrap();
    let mut p = QnnPolicy::from_file(f.clone(), "mirrored");
    let plant = PlantView {
        state: &[],
        road: hisrl_envs::corners::PerCorner::default(),
    };
    let obs: Vec<f32> = (0..16).map(|i| (i as f32 * 0.77).cos() * 0.6).collect();
    let mut mirrored = vec![0.0; 16];
    m.observation.apply(&obs, &mut mirrored);
    let (mut a, mut b) = ([0.0f32; 2], [0.0f32; 2]);
    p.act(&obs, &plant, &mut a);
    p.act(&mirrored, &plant, &mut b);
    // exact: the two halves of the mean are the same two network passes in the other order
    // (f32 addition commutes)
    assert_eq!([b[1], b[0]], a);
    // a symmetric observation (the car at rest) gets equal forces: no roll moment
    let mut rest = [0.0f32; 16];
    rest[0] = 0.3;
    rest[4] = 0.2;
    rest[8] = 0.2;
    p.act(&rest, &plant, &mut a);
    assert_eq!(a[0], a[1]);
    // the same network without the symmetry does not do that: the test can fail
    let mut plain = f;
    plain.mirror = None;
    QnnPolicy::from_file(plain, "plain").act(&rest, &plant, &mut b);
    assert_ne!(b[0], b[1]);
}

#[test]
fn a_mirror_that_does_not_fit_the_file_is_an_error_naming_it() {
    let (env, f) = mirrored_policy();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.json");
    f.save(&path).unwrap();
    let loaded = QnnPolicy::load_for(&path, &env).unwrap();
    assert_eq!(loaded.file().mirror, f.mirror);
    let mut asym = f.clone();
    asym.obs_norm.as_mut().unwrap().mean[4] += 0.5;
    asym.save(&path).unwrap();
    let e = QnnPolicy::load(&path).unwrap_err().to_string();
    assert!(e.contains("obs_norm entries 4 and 8"), "{e}");
    let mut broken = f;
    broken.mirror.as_mut().unwrap().observation.source[4] = 9;
    broken.save(&path).unwrap();
    let e = QnnPolicy::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("mirror.observation") && e.contains("m.json"),
        "{e}"
    );
}

#[test]
fn a_policy_with_a_rest_observation_applies_no_force_at_rest_and_acts_elsewhere() {
    let (env, mut f) = mirrored_policy();
    let rest = env.rest_observation().unwrap();
    // the car at rest is its own mirror image
    let mut image = vec![0.0; rest.len()];
    f.mirror
        .as_ref()
        .unwrap()
        .observation
        .apply(&rest, &mut image);
    assert_eq!(image, rest);
    f.rest_observation = Some(rest.clone());
    let mut p = QnnPolicy::from_file(f, "rest");
    let plant = PlantView {
        state: &[],
        road: hisrl_envs::corners::PerCorner::default(),
    };
    let mut a = [1.0f32; 2];
    p.act(&rest, &plant, &mut a);
    // exact: the same passes on the same input, subtracted
    assert_eq!(a, [0.0, 0.0]);
    let mut moved = rest.clone();
    moved[0] += 0.5;
    p.act(&moved, &plant, &mut a);
    assert!(a[0] != 0.0 && a[0] == a[1], "{a:?}");
}
