//! `key=value` overrides from arbitrary text on every registered environment: applied,
//! validated and built; errors are fine, panics are not.
#![no_main]
use hisrl_envs::env::{env_ids, make};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // one override per line, at most four
    let overrides: Vec<String> = text.lines().take(4).map(str::to_string).collect();
    let ids = env_ids();
    let id = ids[data.len() % ids.len()];
    let _ = make(id, &overrides);
});
