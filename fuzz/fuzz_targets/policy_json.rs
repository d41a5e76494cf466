//! A policy file from arbitrary bytes: parse and validate it, then run the frozen network on
//! an observation of its size; errors are fine, panics and non-finite actions are not.
#![no_main]
use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::policy::{PolicyFile, QnnPolicy};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(file) = serde_json::from_slice::<PolicyFile>(data) else {
        return;
    };
    if file.validate(std::path::Path::new("fuzz.json")).is_err() {
        return;
    }
    let (d, a) = (file.obs_dim, file.act_dim);
    let mut policy = QnnPolicy::from_file(file, "fuzz");
    let obs = vec![0.25f32; d];
    let mut action = vec![0.0f32; a];
    let plant = PlantView {
        state: &[],
        road: hisrl_envs::corners::PerCorner::default(),
    };
    policy.act(&obs, &plant, &mut action);
    assert!(action.iter().all(|v| v.is_finite() && v.abs() <= 1.0));
});
