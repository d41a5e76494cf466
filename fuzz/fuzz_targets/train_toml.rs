//! A training config from arbitrary text: parse and validate it (which builds the env it
//! names); errors are fine, panics are not.
#![no_main]
use hisrl_train::config::TrainConfig;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(cfg) = TrainConfig::parse(text, "fuzz", &[]) {
        // what a checkpoint stores must parse back to the same config
        let again = TrainConfig::parse(&cfg.to_toml(), "round trip", &[]).expect("round trip");
        assert_eq!(again.to_toml(), cfg.to_toml());
    }
});
