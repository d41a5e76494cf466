//! Every registered environment passes `check_env`, bare and wrapped.
use hisrl_envs::env::{check_env, env_ids, make, ClipAction, TimeLimit};

#[test]
fn every_registered_env_passes_check_env() {
    for id in env_ids() {
        let mut env = make(id, &[]).unwrap();
        check_env(&mut env).unwrap_or_else(|e| panic!("{id}: {e}"));
    }
}

#[test]
fn wrapped_envs_pass_check_env_too() {
    let env = make("HisPaper-Active-v0", &[]).unwrap();
    let mut wrapped = ClipAction::new(TimeLimit::new(env, 500));
    check_env(&mut wrapped).unwrap();
}

#[test]
fn a_preview_and_full_state_layout_checks_out() {
    let overrides = [
        "observation.mode=\"full_state\"".to_string(),
        "observation.preview=[2.0, 5.0]".to_string(),
    ];
    let mut env = make("Passive-Active-v0", &overrides).unwrap();
    assert_eq!(hisrl_envs::env::Env::observation_space(&env).dim(), 20);
    check_env(&mut env).unwrap();
}
