//! A suspension preset from arbitrary text: parse, validate, build the model and its
//! linearisation, step the simulator; errors are fine, panics and non-finite states are not.
#![no_main]
use hisrl_envs::physics::{
    HalfCarModel, Inputs, PhysicsMode, Simulator, StepSettings, SuspensionConfig,
};
use hisrl_envs::roads::EventRoad;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(cfg) = SuspensionConfig::from_toml(text, "fuzz") else {
        return;
    };
    let Ok(model) = HalfCarModel::new(&cfg) else {
        return;
    };
    let _ = model.modes();
    let Ok(mut sim) = Simulator::new(model, PhysicsMode::Nonlinear, StepSettings::default()) else {
        return;
    };
    let inputs = Inputs {
        force: [500.0, -500.0],
        ..Inputs::default()
    };
    for _ in 0..3 {
        match sim.step(&inputs, &mut EventRoad::default(), 15.0) {
            Ok(s) => assert!(s.acc_heave.is_finite() && s.acc_roll.is_finite()),
            Err(_) => break,
        }
    }
});
