//! Helpers shared by the env's integration tests.
use hisrl_envs::env::{Env, SuspensionEnv};

/// The observations of `episodes` episodes from road seeds `seed, seed + 1, …` under a fixed
/// pattern of forces (a 13-step ramp on the left strut, a constant on the right).
pub fn rollout(env: &mut SuspensionEnv, seed: u64, episodes: usize) -> Vec<Vec<f32>> {
    let mut rows = Vec::new();
    for e in 0..episodes {
        let (obs, _) = env.reset(Some(seed + e as u64));
        rows.push(obs);
        for k in 0.. {
            let a = [((k % 13) as f32 / 6.0 - 1.0) * 0.3, 0.1];
            let s = env.step(&a).unwrap();
            rows.push(s.obs);
            if s.terminated || s.truncated {
                break;
            }
        }
    }
    rows
}
