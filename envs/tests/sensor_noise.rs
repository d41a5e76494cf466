//! `observation.noise`: off, the observations and the pinned config are those of before; on,
//! the body-acceleration entries carry white noise of `σ = density · √(f_s/2)` (heave: one
//! accelerometer; roll: two at the half tracks) and a per-episode offset, from a stream of the road seed
//! alone (same seed ⇒ same bits, the plant untouched). The sensors' band limits are off here
//! (`envs/tests/sensor_bandwidth.rs` tests them) but where said.
mod common;
use common::rollout;
use hisrl_envs::env::{make, SuspensionEnv};

const ID: &str = "HisClassic-Active-v0";

/// The noise group's band limits off.
const UNFILTERED: &str =
    "accel_bandwidth=0.0, gyro_bandwidth=0.0, travel_bandwidth=0.0, pressure_bandwidth=0.0";

fn env(set: &[&str]) -> SuspensionEnv {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    make(ID, &set).unwrap()
}

#[test]
fn noise_off_leaves_observations_and_the_pinned_config_unchanged() {
    let mut plain = env(&[]);
    let json = serde_json::to_string(&plain.pinned(&[])).unwrap();
    assert!(
        !json.contains("\"noise\""),
        "an absent noise table is not written"
    );
    let set = format!("observation.noise={{accel_density=1.47e-3, accel_bias=0.49, gyro_density=0.0, travel_resolution=0.0, {UNFILTERED}}}");
    let mut noisy = env(&[&set]);
    let (a, b) = (rollout(&mut plain, 5, 1), rollout(&mut noisy, 5, 1));
    assert_eq!(a.len(), b.len(), "the plant does not see the sensors");
    for (x, y) in a.iter().zip(&b) {
        // every entry but the two accelerations is bit-identical: the plant and the other
        // sensors are untouched by the noise stream
        for i in 2..x.len() {
            assert_eq!(x[i].to_bits(), y[i].to_bits(), "entry {i}");
        }
    }
    assert!(a.iter().zip(&b).any(|(x, y)| x[0] != y[0] && x[1] != y[1]));
}

#[test]
fn white_noise_has_the_stated_standard_deviation() {
    let density = 1.47e-3;
    let set = format!("observation.noise={{accel_density={density}, accel_bias=0.0, gyro_density=0.0, travel_resolution=0.0, {UNFILTERED}}}");
    let (a, b) = (
        rollout(&mut env(&[]), 9, 3),
        rollout(&mut env(&[&set]), 9, 3),
    );
    // σ per accelerometer at 200 Hz: heave σ, roll √2 σ / T with the track T = 2 m
    let sigma = density * (0.5f64 / 0.005).sqrt();
    let std = |i: usize| {
        let d: Vec<f64> = a
            .iter()
            .zip(&b)
            .map(|(x, y)| 10.0 * (f64::from(y[i]) - f64::from(x[i])))
            .collect();
        let m = d.iter().sum::<f64>() / d.len() as f64;
        (d.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (d.len() - 1) as f64).sqrt()
    };
    for (i, expected) in [(0, sigma), (1, 2f64.sqrt() * sigma / 2.0)] {
        // 6 000 samples: the sample std is within ±3 % of its σ, > 3 standard errors (0.9 %)
        let s = std(i);
        assert!(
            (s / expected - 1.0).abs() < 0.03,
            "entry {i}: {s} vs {expected}"
        );
    }
}

#[test]
fn the_offset_is_constant_within_an_episode_and_differs_between_episodes() {
    // no white noise: the difference to the clean sensors is the episode's offset alone
    let set = format!("observation.noise={{accel_density=0.0, accel_bias=0.49, gyro_density=0.0, travel_resolution=0.0, {UNFILTERED}}}");
    let mut offsets = Vec::new();
    for seed in [1u64, 2] {
        let (a, b) = (
            rollout(&mut env(&[]), seed, 1),
            rollout(&mut env(&[&set]), seed, 1),
        );
        let d: Vec<f64> = a
            .iter()
            .zip(&b)
            .map(|(x, y)| 10.0 * (f64::from(y[0]) - f64::from(x[0])))
            .collect();
        let spread = d.iter().fold(0.0f64, |m, v| m.max((v - d[0]).abs()));
        assert!(spread < 1e-5, "constant within the episode: {spread}");
        offsets.push(d[0]);
    }
    assert!((offsets[0] - offsets[1]).abs() > 1e-4, "{offsets:?}");
}

#[test]
fn same_seed_same_bits_another_seed_differs() {
    // the sensors' band limits on (the defaults)
    let set = "observation.noise={accel_density=1.47e-3, accel_bias=0.49}";
    let bits = |seed| -> Vec<u32> {
        rollout(&mut env(&[set]), seed, 1)
            .iter()
            .flat_map(|r| r.iter().map(|x| x.to_bits()))
            .collect()
    };
    assert_eq!(bits(3), bits(3));
    assert_ne!(bits(3), bits(4));
}

#[test]
fn bad_noise_fields_are_refused_by_name() {
    for (set, field) in [
        (
            "observation.noise={accel_density=-1.0}",
            "observation.noise.accel_density",
        ),
        (
            "observation.noise={accel_bias=50.0}",
            "observation.noise.accel_bias",
        ),
        (
            "observation.noise={accel_density=1e-3}",
            "observation.noise",
        ),
    ] {
        let mut overrides = vec![set.to_string()];
        if field == "observation.noise" {
            overrides.push("observation.mode=full_state".into());
        }
        let e = make(ID, &overrides).unwrap_err().to_string();
        assert!(e.contains(field), "{set}: {e}");
    }
    let e = make(ID, &["observation.noise={accel_densty=1e-3}".to_string()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("accel_densty"), "{e}");
}

#[test]
fn travels_are_rounded_to_the_sensor_resolution_and_the_gyro_is_white() {
    let q = 2.4e-4;
    let set = format!(
        "observation.noise={{accel_density=0.0, accel_bias=0.0, gyro_density=8.7e-4, travel_resolution={q}, {UNFILTERED}}}"
    );
    let (a, b) = (
        rollout(&mut env(&[]), 4, 2),
        rollout(&mut env(&[&set]), 4, 2),
    );
    let sigma_gyro = 8.7e-4 * (0.5f64 / 0.005).sqrt();
    let mut gyro = Vec::new();
    for (x, y) in a.iter().zip(&b) {
        for i in [4, 8] {
            // the travel entry is s/0.1, rounded to q: within half a step of the true travel
            let (s, r) = (0.1 * f64::from(x[i]), 0.1 * f64::from(y[i]));
            assert!((r - s).abs() <= 0.5 * q + 1e-7, "{s} vs {r}");
            assert!(
                ((r / q) - (r / q).round()).abs() < 1e-3,
                "{r} is not a multiple of {q}"
            );
        }
        gyro.push(f64::from(y[3]) - f64::from(x[3]));
    }
    let std = (gyro.iter().map(|v| v * v).sum::<f64>() / gyro.len() as f64).sqrt();
    // 4 000 samples: the sample std is within ±5 % of σ (about 4 standard errors of 1.1 %)
    assert!(
        (std / sigma_gyro - 1.0).abs() < 0.05,
        "{std} vs {sigma_gyro}"
    );
}
