//! Regression: serde_json's default float parser is not always correctly rounded, so saved
//! normaliser statistics (and policy weights) came back one ulp off after a JSON round trip;
//! the workspace enables `float_roundtrip`. Random f64s must come back bit for bit.
use rand::{Rng, SeedableRng};

#[test]
fn f64_values_round_trip_through_json_bit_for_bit() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let values: Vec<f64> = (0..20_000)
        .map(|_| rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-12..12)))
        .collect();
    let back: Vec<f64> = serde_json::from_str(&serde_json::to_string(&values).unwrap()).unwrap();
    for (a, b) in values.iter().zip(&back) {
        assert_eq!(a.to_bits(), b.to_bits(), "{a} came back as {b}");
    }
}
