//! The impedance method (`docs/physics.md`, an independent check of the hydraulics): the frequency
//! responses of the state-space linearisation match those of the frequency-domain impedance
//! assembly within 2 % below 20 Hz for every HIS preset, and a wrong area sign is caught.
use hisrl_envs::physics::{impedance_response, HalfCarModel, SuspensionConfig};
use hisrl_envs::presets;

/// Worst deviation of `[x_s, θ]` over 0.2–20 Hz for in-phase and anti-phase road input,
/// relative to each channel's largest response (channels that are zero by symmetry skipped).
fn worst_deviation(reference: &SuspensionConfig, impedance: &SuspensionConfig) -> f64 {
    let lin = HalfCarModel::new(reference).unwrap().linear_model();
    let freqs: Vec<f64> = (1..=200).map(|i| 0.1 * f64::from(i)).collect();
    let mut worst: f64 = 0.0;
    for excitation in [[1.0, 1.0], [1.0, -1.0]] {
        let a = lin.frequency_response(&freqs, excitation);
        let b = impedance_response(impedance, &freqs, excitation).unwrap();
        for ch in 0..2 {
            let peak = a.iter().map(|h| h.unwrap()[ch].norm()).fold(0.0, f64::max);
            if peak < 1e-9 {
                continue; // roll under in-phase input, heave under anti-phase input
            }
            for (ha, hb) in a.iter().zip(&b) {
                let (ha, hb) = (ha.unwrap()[ch], hb.unwrap()[ch]);
                worst = worst.max((ha - hb).norm() / peak);
            }
        }
    }
    worst
}

#[test]
fn the_linear_model_matches_the_impedance_method_below_20_hz_for_every_preset() {
    for name in presets::suspension_names() {
        let cfg = presets::suspension(name).unwrap();
        let dev = worst_deviation(&cfg, &cfg);
        // two assemblies of the same linear physics: agreement to solver rounding is expected,
        // 2 % is the bound the literature's validations use
        assert!(dev < 0.02, "{name}: {:.3} % off", 100.0 * dev);
    }
}

#[test]
fn a_wrong_area_sign_fails_the_impedance_check() {
    // swapping a main cylinder's chambers in the impedance input flips the sign of its areas
    // against the network it is checked against: the check must catch it
    for name in ["his-paper", "his-classic"] {
        let cfg = presets::suspension(name).unwrap();
        let mut wrong = cfg.clone();
        let c = &mut wrong.hydraulics.as_mut().unwrap().cylinders[0];
        std::mem::swap(&mut c.lower, &mut c.upper);
        let dev = worst_deviation(&cfg, &wrong);
        assert!(
            dev > 0.02,
            "{name}: a swapped cylinder went unnoticed ({dev})"
        );
    }
}
