//! An environment preset from arbitrary text: parse, validate, build, reset and step it;
//! errors are fine, panics and non-finite observations or rewards are not.
#![no_main]
use hisrl_envs::env::{Env, EnvConfig, SuspensionEnv};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(cfg) = toml::from_str::<EnvConfig>(text) else {
        return;
    };
    if cfg.validate().is_err() {
        return;
    }
    let Ok(mut env) = SuspensionEnv::new(cfg) else {
        return;
    };
    let (obs, _) = env.reset(Some(1));
    assert!(obs.iter().all(|v| v.is_finite()));
    let action = vec![0.5f32; env.action_space().dim()];
    for _ in 0..3 {
        match env.step(&action) {
            Ok(s) => {
                assert!(s.obs.iter().all(|v| v.is_finite()) && s.reward.is_finite());
                if s.terminated || s.truncated {
                    break;
                }
            }
            Err(_) => break,
        }
    }
});
