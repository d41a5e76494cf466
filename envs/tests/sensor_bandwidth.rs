//! The sensors' band limits (`observation.noise.*_bandwidth`): off, the noise-free sensors read
//! the plant as before, bit for bit; at a very wide band they converge on the unfiltered
//! reading; at the realistic env's defaults they take the HIS's high-frequency content out of
//! the accelerations and leave the slow motion; a bad bandwidth is refused by name.
mod common;
use hisrl_envs::env::make;

const ID: &str = "HisClassic-Active-v0";

/// A noise group without noise (no density, offset or rounding) and with `bands`.
fn noiseless(bands: &str) -> String {
    let sep = if bands.is_empty() { "" } else { ", " };
    format!(
        "observation.noise={{accel_density=0.0, accel_bias=0.0, gyro_density=0.0, \
         travel_resolution=0.0{sep}{bands}}}"
    )
}

/// Every band limit at `hz`.
fn all_at(hz: f64) -> String {
    noiseless(&format!(
        "accel_bandwidth={hz}, gyro_bandwidth={hz}, travel_bandwidth={hz}, pressure_bandwidth={hz}"
    ))
}

/// Observations of one episode from `seed` under a fixed action pattern (`set` on the env).
fn rollout(set: Option<&str>, seed: u64) -> Vec<Vec<f32>> {
    let set: Vec<String> = set.into_iter().map(str::to_string).collect();
    common::rollout(&mut make(ID, &set).unwrap(), seed, 1)
}

/// The rms of entry `i` over the rows, and the rms of its change from one step to the next.
fn rms_and_change(rows: &[Vec<f32>], i: usize) -> (f64, f64) {
    let n = rows.len() as f64;
    let rms = (rows.iter().map(|r| f64::from(r[i]).powi(2)).sum::<f64>() / n).sqrt();
    let change = (rows
        .windows(2)
        .map(|w| f64::from(w[1][i] - w[0][i]).powi(2))
        .sum::<f64>()
        / (n - 1.0))
        .sqrt();
    (rms, change)
}

#[test]
fn off_they_read_the_plant_bit_for_bit() {
    let (plain, off) = (rollout(None, 5), rollout(Some(&all_at(0.0)), 5));
    assert_eq!(plain.len(), off.len());
    for (x, y) in plain.iter().zip(&off) {
        for (i, (a, b)) in x.iter().zip(y).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "entry {i}");
        }
    }
}

#[test]
fn a_very_wide_band_converges_on_the_unfiltered_reading() {
    // τ = 1.6 µs at 100 kHz: the filtered value lags its signal by about τ times its rate of
    // change. Past the start's fluid transient (its first 50 ms, where the roll acceleration
    // rings by ~400 rad/s² a step) that is < 1e-3 of the entries' O(1) scale
    let (plain, wide) = (rollout(None, 6), rollout(Some(&all_at(1e5)), 6));
    let mut worst = 0.0f32;
    for (x, y) in plain.iter().zip(&wide).skip(10) {
        for (a, b) in x.iter().zip(y) {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst < 1e-3, "largest difference {worst}");
    assert!(worst > 0.0, "the filters run");
}

#[test]
fn the_defaults_take_the_high_frequencies_out_and_keep_the_slow_motion() {
    let (plain, filtered) = (rollout(None, 7), rollout(Some(&noiseless("")), 7));
    // entries 0, 1: heave and roll acceleration (100 Hz accelerometers); 3: roll rate (47 Hz
    // gyro); 4, 5: left travel and travel rate (50 Hz ride-height sensor)
    for (i, what) in [
        (0, "heave acceleration"),
        (1, "roll acceleration"),
        (3, "roll rate"),
        (5, "travel rate"),
    ] {
        let (rms0, change0) = rms_and_change(&plain, i);
        let (rms1, change1) = rms_and_change(&filtered, i);
        // the step-to-step change weighs the content near the control rate: a first-order
        // filter at 47–100 Hz takes a part of it (measured 5–11 %); the rms, carried by the
        // body and wheel modes at 1–15 Hz, keeps within 10 % (measured 0–6 %)
        assert!(
            change1 < 0.97 * change0,
            "{what}: change {change1} vs {change0}"
        );
        assert!(
            (rms1 / rms0 - 1.0).abs() < 0.1,
            "{what}: rms {rms1} vs {rms0}"
        );
    }
    // the travel itself, below 15 Hz, passes a 50 Hz filter nearly untouched
    let ((rms0, _), (rms1, _)) = (rms_and_change(&plain, 4), rms_and_change(&filtered, 4));
    assert!(
        (rms1 / rms0 - 1.0).abs() < 0.02,
        "travel rms {rms1} vs {rms0}"
    );
}

#[test]
fn a_bad_bandwidth_is_refused_by_name() {
    for (bands, field) in [
        ("accel_bandwidth=-1.0", "observation.noise.accel_bandwidth"),
        ("gyro_bandwidth=0.5", "observation.noise.gyro_bandwidth"),
        ("travel_bandwidth=1e6", "observation.noise.travel_bandwidth"),
        (
            "pressure_bandwidth=nan",
            "observation.noise.pressure_bandwidth",
        ),
    ] {
        let e = make(ID, &[noiseless(bands)]).unwrap_err().to_string();
        assert!(e.contains(field) && e.contains("Hz"), "{bands}: {e}");
    }
}
