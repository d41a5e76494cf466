//! Bad input: NaN/inf/wrong-length actions are errors with the state untouched; out-of-range
//! actions are clipped and flagged; invalid ids and overrides name the field; random actions,
//! classes and speeds never panic or yield NaN.
use hisrl_envs::env::{make, Env, EnvError};
use proptest::prelude::*;

#[test]
fn non_finite_and_wrong_length_actions_are_refused_and_change_nothing() {
    let mut env = make("HisPaper-Active-v0", &[]).unwrap();
    env.reset(Some(1));
    env.step(&[0.3, -0.2]).unwrap();
    let state = env.plant().state().to_vec();
    for bad in [
        [f32::NAN, 0.0],
        [0.0, f32::INFINITY],
        [f32::NEG_INFINITY, 1.0],
    ] {
        assert!(matches!(
            env.step(&bad),
            Err(EnvError::InvalidAction { .. })
        ));
    }
    assert_eq!(
        env.step(&[0.0]),
        Err(EnvError::ActionLength {
            got: 1,
            expected: 2
        })
    );
    assert_eq!(env.plant().state(), &state[..]);
}

#[test]
fn out_of_range_actions_are_clipped_and_flagged() {
    let mut env = make("Passive-Active-v0", &[]).unwrap();
    env.reset(Some(1));
    let s = env.step(&[3.0, -0.5]).unwrap();
    assert!(s.info.action_clipped);
    assert_eq!(s.info.force, [2000.0, -1000.0]);
    let s = env.step(&[0.5, -0.5]).unwrap();
    assert!(!s.info.action_clipped);
}

#[test]
fn invalid_ids_and_overrides_name_the_field() {
    let e = make("HisPaper-Activ-v0", &[]).unwrap_err().to_string();
    assert!(
        e.contains("env id") && e.contains("HisPaper-Active-v0"),
        "{e}"
    );
    // the cause, not the top line (which echoes the overrides given): it names the bad key,
    // where it is, and what is accepted there
    let cause = |e: &hisrl_envs::ConfigError| {
        std::error::Error::source(e).map_or(String::new(), |s| s.to_string())
    };
    let e = make("HisPaper-Active-v0", &["reward.w_ac=2".into()]).unwrap_err();
    let why = cause(&e);
    assert!(
        why.contains("unknown field `w_ac`") && why.contains("`w_acc`") && why.contains("reward"),
        "{why}"
    );
    let e = make("HisPaper-Active-v0", &["reward.w_acc=-1".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("reward.w_acc"), "{e}");
    let e = make("HisPaper-Active-v0", &["road.classes=['Q']".into()]).unwrap_err();
    let why = cause(&e);
    assert!(
        why.contains("unknown variant `Q`")
            && why.contains("`A`")
            && why.contains("`H`")
            && why.contains("road.classes"),
        "{why}"
    );
    let e = make("HisPaper-Active-v0", &["noequals".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("key=value"), "{e}");
    let e = make("HisPaper-SemiActive-v0", &["suspension=his-paper".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("action.mode") && e.contains("valves"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn random_actions_roads_and_speeds_never_panic_or_give_nan(
        id in prop::sample::select(vec!["HisPaper-Active-v0", "HisClassic-Active-v0", "Passive-Active-v0", "HisPaper-SemiActive-v0"]),
        class in 0usize..8,
        speed in 0.0f64..40.0,
        seed in any::<u64>(),
        actions in prop::collection::vec(-3.0f32..3.0, 200),
    ) {
        let class = ["A", "B", "C", "D", "E", "F", "G", "H"][class];
        let overrides = [
            format!("road.classes=['{class}']"),
            format!("road.speed=[{speed}, {speed}]"),
            "episode.seconds=0.5".to_string(),
        ];
        let mut env = make(id, &overrides).unwrap();
        let n = env.action_space().dim();
        let (obs, _) = env.reset(Some(seed));
        prop_assert!(obs.iter().all(|v| v.is_finite()));
        for chunk in actions.chunks(n) {
            if chunk.len() < n { break; }
            let s = env.step(chunk).unwrap();
            prop_assert!(s.reward.is_finite());
            prop_assert!(s.obs.iter().all(|v| v.is_finite()));
            if s.terminated || s.truncated {
                env.reset(None);
            }
        }
    }
}
