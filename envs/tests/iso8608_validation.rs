//! The validation list of `docs/road.md` for ISO 8608 profiles, for every class A–H.
//!
//! How the classic generator mistakes fail here:
//! - angular-form constants (`G_d(Ω₀)` used as `G_d(n₀)`, a factor ≈ 1/16 = −12 dB): every band
//!   misses the ±1 dB window and the class comes out two letters low;
//! - class limits instead of geometric means (a factor 2 = ±3 dB): the ±1 dB window fails;
//! - half or double variance from white-noise scaling (e.g. `σ² dx` for `σ² (1 − φ²)/2a`, or a
//!   one-/two-sided PSD mix-up): ±3 dB per band and the band variance off by 2×;
//! - aliasing (white or sample-and-hold noise at the grid, no low-pass): the spectrum above the
//!   low-pass corner lies flat above the model instead of falling with it.
use hisrl_envs::roads::spectrum::{band_estimates, fit_tracks, validation_bands, welch};
use hisrl_envs::roads::{Coherence, Iso8608Class, Iso8608Config, Iso8608Road, Road};

/// 20 km of both tracks on the generator's grid.
fn profile(cfg: &Iso8608Config) -> (Vec<f64>, Vec<f64>) {
    let mut road = Iso8608Road::new(cfg.clone()).unwrap();
    let n = (20_000.0 / cfg.dx) as usize;
    let (mut l, mut r) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let s = road.sample(k as f64 * cfg.dx);
        l.push(s.height[0]);
        r.push(s.height[1]);
    }
    (l, r)
}

/// Welch segments of 2^15 points: 655 m ≥ 4/n_min = 200 m.
const SEGMENT: usize = 1 << 15;

fn db(x: f64) -> f64 {
    10.0 * x.log10()
}

fn config(class: Iso8608Class, seed: u64) -> Iso8608Config {
    Iso8608Config {
        class,
        seed,
        ..Iso8608Config::default()
    }
}

#[test]
fn every_class_is_within_one_db_per_band_recovered_and_of_waviness_two() {
    for class in Iso8608Class::ALL {
        let cfg = config(class, 100 + class.index() as u64);
        let (l, r) = profile(&cfg);
        let s = welch(&l, &r, cfg.dx, SEGMENT);
        let bands = band_estimates(&s, &validation_bands());
        assert_eq!(bands.len(), 7);
        for b in &bands {
            for g in [b.g_d_n0_left, b.g_d_n0_right] {
                let err = db(g / class.g_d_n0());
                assert!(
                    err.abs() < 1.0,
                    "class {}: band {:.3}-{:.3} is {err:+.2} dB off the class mean",
                    class.letter(),
                    b.lo,
                    b.hi
                );
            }
        }
        for fit in fit_tracks(&bands) {
            assert_eq!(fit.class, class, "fitted {:?}", fit);
            assert!(
                (fit.waviness - 2.0).abs() < 0.1,
                "class {}: w = {}",
                class.letter(),
                fit.waviness
            );
        }
    }
}

#[test]
fn band_variance_matches_the_analytic_integral() {
    for class in Iso8608Class::ALL {
        let cfg = config(class, 7 + class.index() as u64);
        let (l, r) = profile(&cfg);
        let s = welch(&l, &r, cfg.dx, SEGMENT);
        let df = s.freq[1] - s.freq[0];
        let (lo, hi) = (0.02, 2.0);
        let mut est = [0.0; 2];
        let mut model = 0.0;
        for (i, &n) in s.freq.iter().enumerate() {
            if n >= lo && n < hi {
                est[0] += s.pxx[i] * df;
                est[1] += s.pyy[i] * df;
                model += cfg.track_psd(n) * cfg.lowpass_gain2(n) * df;
            }
        }
        for e in est {
            // ~60 Welch segments: the band variance estimate scatters by a few per cent
            assert!(
                (e / model - 1.0).abs() < 0.1,
                "class {}: {e} vs {model}",
                class.letter()
            );
        }
        // and the analytic band integral of the ISO law itself, G₀ n₀² (1/lo − 1/hi)
        let law = class.g_d_n0() * 0.01 * (1.0 / lo - 1.0 / hi);
        assert!((model / law - 1.0).abs() < 0.05);
    }
}

#[test]
fn coherency_per_band_follows_the_model() {
    let cfg = config(Iso8608Class::D, 3);
    let (l, r) = profile(&cfg);
    let s = welch(&l, &r, cfg.dx, SEGMENT);
    for (lo, hi) in validation_bands() {
        let mut num = 0.0;
        let mut den = 0.0;
        for &n in s.freq.iter().filter(|&&n| n >= lo && n < hi) {
            let g = cfg.track_psd(n);
            num += cfg.coherency(n) * g;
            den += g;
        }
        let model = num / den;
        let est = band_estimates(&s, &[(lo, hi)])[0].coherency;
        // Welch coherency of ~60 segments: ±0.08 holds in every band with this seed
        assert!(
            (est - model).abs() < 0.08,
            "band {lo}-{hi}: {est:.3} vs {model:.3}"
        );
    }
    // the model really falls with frequency: strongly coherent long waves, weak short ones
    assert!(cfg.coherency(0.02) > 0.9 && cfg.coherency(1.0) < 0.02);
}

#[test]
fn identical_tracks_are_exact_and_independent_tracks_are_incoherent() {
    let mut cfg = config(Iso8608Class::C, 11);
    cfg.coherence = Coherence::Identical;
    let (l, r) = profile(&cfg);
    assert!(l.iter().zip(&r).all(|(a, b)| a.to_bits() == b.to_bits()));
    cfg.coherence = Coherence::Independent;
    let (l, r) = profile(&cfg);
    let s = welch(&l, &r, cfg.dx, SEGMENT);
    for b in band_estimates(&s, &validation_bands()) {
        assert!(b.coherency.abs() < 0.1, "band {}: {}", b.lo, b.coherency);
        assert!(db(b.g_d_n0_right / cfg.class.g_d_n0()).abs() < 1.0);
    }
}

#[test]
fn the_same_seed_gives_the_same_road_at_any_speed_and_step() {
    let cfg = config(Iso8608Class::E, 42);
    let at = |xs: &mut dyn Iterator<Item = f64>| {
        let mut road = Iso8608Road::new(cfg.clone()).unwrap();
        xs.map(|x| road.sample(x)).collect::<Vec<_>>()
    };
    let probe: Vec<f64> = (0..2000).map(|i| 0.731 * i as f64).collect();
    let direct = at(&mut probe.iter().copied());
    // a fine time step at low speed visits many more points in between
    let mut fine = Iso8608Road::new(cfg.clone()).unwrap();
    let mut slow = Vec::new();
    let mut x = 0.0;
    for &target in &probe {
        while x < target {
            fine.sample(x);
            x += 0.0013;
        }
        slow.push(fine.sample(target));
    }
    // a preview sensor reading far ahead, then the wheels coming back
    let mut ahead = Iso8608Road::new(cfg.clone()).unwrap();
    ahead.sample(2000.0);
    let back: Vec<_> = probe.iter().map(|&x| ahead.sample(x)).collect();
    for (i, (a, (b, c))) in direct.iter().zip(slow.iter().zip(&back)).enumerate() {
        for t in 0..2 {
            assert_eq!(a.height[t].to_bits(), b.height[t].to_bits(), "point {i}");
            assert_eq!(a.height[t].to_bits(), c.height[t].to_bits(), "point {i}");
        }
    }
    // another seed, another road: at the same 2000 points, uncorrelated with this one
    let mut other = Iso8608Road::new(config(Iso8608Class::E, 43)).unwrap();
    let (a, b): (Vec<f64>, Vec<f64>) = probe
        .iter()
        .zip(&direct)
        .map(|(&x, d)| (d.height[0], other.sample(x).height[0]))
        .unzip();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (ma, mb) = (mean(&a), mean(&b));
    let cov: f64 = a.iter().zip(&b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let var = |v: &[f64], m: f64| v.iter().map(|x| (x - m).powi(2)).sum::<f64>();
    let rho = cov / (var(&a, ma) * var(&b, mb)).sqrt();
    // points 0.73 m apart on a 1.46 km stretch: the long waves give ~35 independent lengths, so
    // |ρ| of two independent roads stays well under 0.5; the same seed gives 1
    assert!(rho.abs() < 0.5, "another seed, ρ = {rho}");
}

#[test]
fn no_aliasing_above_the_low_pass() {
    let cfg = config(Iso8608Class::C, 5);
    let (l, r) = profile(&cfg);
    let s = welch(&l, &r, cfg.dx, SEGMENT);
    // (band, tolerance): the sampled AR(1) spectrum folds back near the grid Nyquist frequency
    // (25 cycles/m) by ≈ 2 dB in the top band; a white or held generator would sit 10+ dB high
    for ((lo, hi), tol) in [((4.0, 8.0), 1.0), ((8.0, 16.0), 1.5), ((16.0, 24.0), 3.0)] {
        let (mut est, mut model, mut law) = (0.0, 0.0, 0.0);
        for (i, &n) in s.freq.iter().enumerate() {
            if n >= lo && n < hi {
                est += s.pxx[i];
                model += cfg.track_psd(n) * cfg.lowpass_gain2(n);
                law += cfg.track_psd(n);
            }
        }
        assert!(
            db(est / model).abs() < tol,
            "band {lo}-{hi}: {:+.2} dB",
            db(est / model)
        );
        assert!(est < law, "band {lo}-{hi}: the low-pass must attenuate");
    }
}

#[test]
fn between_grid_points_the_road_is_c1_and_its_slope_is_the_derivative_of_its_height() {
    let cfg = config(Iso8608Class::E, 3);
    let mut road = Iso8608Road::new(cfg.clone()).unwrap();
    let dx = cfg.dx;
    for k in 1..400 {
        let at = k as f64 * dx;
        // continuity of the slope across the grid point (a linear interpolation jumps here by
        // the change of the grid difference, ~1e-2 on class E)
        let eps = 1e-9 * dx;
        let (before, after) = (road.sample(at - eps), road.sample(at + eps));
        for i in 0..2 {
            assert!(
                (before.slope[i] - after.slope[i]).abs() < 1e-6,
                "slope jumps at grid point {k}: {} vs {}",
                before.slope[i],
                after.slope[i]
            );
        }
        // central difference over ±1 % of a cell: its own error h² z'''/6 is up to ~2e-4 of
        // the grid slopes (z''' ≲ 12 |m| / dx²); a wrong slope formula is off by ~1e-2
        let x = at + 0.37 * dx;
        let h = 0.01 * dx;
        let (lo, mid, hi) = (road.sample(x - h), road.sample(x), road.sample(x + h));
        for i in 0..2 {
            let d = (hi.height[i] - lo.height[i]) / (2.0 * h);
            assert!(
                (d - mid.slope[i]).abs() < 5e-5 + 1e-3 * mid.slope[i].abs(),
                "slope {} vs derivative {d} at {x}",
                mid.slope[i]
            );
        }
    }
}
