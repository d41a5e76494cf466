//! Statistics of per-road results: the mean with a percentile bootstrap interval, and the
//! paired bootstraps of a controller's relative change against a reference on the same roads
//! and of its score against an optimum (resampling roads, not controllers: the road-to-road
//! spread cancels in the ratio).
//!
//! Every study seeds its bootstraps with the first road seed of its roads (see
//! [`crate::held_out::HeldOutRoads::bootstrap_seed`]): the resampled roads are the same for every
//! metric and controller, so the same values on the same roads get the same interval from
//! `compare`, `eval`, the trainer and Python alike.
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Bootstrap resamples.
pub const RESAMPLES: usize = 2000;

/// Resamples in each tail outside the 95 % interval.
const TAIL: usize = RESAMPLES / 40;

/// A mean (or relative change) and its 95 % percentile bootstrap interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stat {
    /// Mean.
    pub mean: f64,
    /// Percentile bootstrap interval.
    pub ci95: [f64; 2],
}

/// The 2.5 and 97.5 percentiles of `n`-road resamples of `statistic` (seeded), around the
/// statistic of all roads; `None` when the statistic is not finite on all roads or on any
/// resample (a relative change of a metric that is 0 on the resampled roads).
fn percentile_bootstrap(n: usize, seed: u64, statistic: impl Fn(&[usize]) -> f64) -> Option<Stat> {
    let all: Vec<usize> = (0..n).collect();
    let mean = statistic(&all);
    if !mean.is_finite() {
        return None;
    }
    if n < 2 {
        return Some(Stat {
            mean,
            ci95: [mean, mean],
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut idx = vec![0; n];
    let mut values: Vec<f64> = (0..RESAMPLES)
        .map(|_| {
            idx.iter_mut().for_each(|i| *i = rng.random_range(0..n));
            statistic(&idx)
        })
        .collect();
    if !values.iter().all(|v| v.is_finite()) {
        return None;
    }
    values.sort_by(f64::total_cmp);
    Some(Stat {
        mean,
        // the 50th smallest and the 50th largest of 2 000: 2.5 % in each tail
        ci95: [values[TAIL - 1], values[RESAMPLES - TAIL]],
    })
}

/// Mean of `values` with its bootstrap interval; `None` when a value is not finite or there
/// are none.
pub fn bootstrap(values: &[f64], seed: u64) -> Option<Stat> {
    percentile_bootstrap(values.len(), seed, |idx| {
        idx.iter().map(|&i| values[i]).sum::<f64>() / idx.len() as f64
    })
}

/// Relative change of the mean of `x` against the mean of `reference` over the same roads,
/// `Σ x / Σ ref − 1` (negative: lower than the reference), with the paired bootstrap interval;
/// `None` when the lengths differ, there are no roads, or the reference sums to 0 on all roads
/// or on any resample (the change is then undefined: a metric that is 0 on most roads).
pub fn paired_change(x: &[f64], reference: &[f64], seed: u64) -> Option<Stat> {
    if x.len() != reference.len() {
        return None;
    }
    percentile_bootstrap(x.len(), seed, |idx| {
        let den: f64 = idx.iter().map(|&i| reference[i]).sum();
        idx.iter().map(|&i| x[i]).sum::<f64>() / den - 1.0
    })
}

/// The share of `reference`'s cost reduction from `uncontrolled` that `x` achieves over the
/// same roads, `(Σ u − Σ x) / (Σ u − Σ ref)` (1: level with the reference; above 1: beyond
/// it), with the paired bootstrap interval of this ratio of means; `None` when the lengths
/// differ, there are no roads, or the reference does not lower the cost on all roads or on
/// some resample (the score is then not defined).
pub fn paired_score(x: &[f64], uncontrolled: &[f64], reference: &[f64], seed: u64) -> Option<Stat> {
    if x.len() != uncontrolled.len() || x.len() != reference.len() {
        return None;
    }
    percentile_bootstrap(x.len(), seed, |idx| {
        let sum = |v: &[f64]| idx.iter().map(|&i| v[i]).sum::<f64>();
        let (u, r) = (sum(uncontrolled), sum(reference));
        if u > r {
            (u - sum(x)) / (u - r)
        } else {
            f64::NAN
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairing_removes_the_road_to_road_spread() {
        // roads differ tenfold; the controller is 20 % lower on every road ± 1 %
        let reference: Vec<f64> = (0..10).map(|i| 1.0 + i as f64).collect();
        let x: Vec<f64> = reference
            .iter()
            .enumerate()
            .map(|(i, r)| r * (0.8 + if i % 2 == 0 { 0.01 } else { -0.01 }))
            .collect();
        let paired = paired_change(&x, &reference, 1).unwrap();
        assert!((paired.mean + 0.2).abs() < 0.01, "{paired:?}");
        assert!(
            paired.ci95[0] > -0.22 && paired.ci95[1] < -0.18,
            "{paired:?}"
        );
        // unpaired, the two means' intervals overlap: the difference would look uncertain
        let (a, b) = (bootstrap(&x, 1).unwrap(), bootstrap(&reference, 2).unwrap());
        assert!(a.ci95[1] > b.ci95[0], "{a:?} {b:?}");
    }

    #[test]
    fn the_score_is_one_at_the_reference_and_undefined_where_it_gains_nothing() {
        let u = [10.0, 20.0, 30.0, 40.0];
        let reference = [5.0, 10.0, 15.0, 20.0];
        let at = paired_score(&reference, &u, &reference, 1).unwrap();
        assert_eq!((at.mean, at.ci95), (1.0, [1.0, 1.0]));
        // half the reference's reduction on every road: 0.5 on every resample
        let half = [7.5, 15.0, 22.5, 30.0];
        let s = paired_score(&half, &u, &reference, 1).unwrap();
        assert!((s.mean - 0.5).abs() < 1e-12 && (s.ci95[1] - 0.5).abs() < 1e-12);
        // a reference no better than uncontrolled: no score
        assert!(paired_score(&half, &u, &u, 1).is_none());
        assert!(paired_score(&half, &u, &reference[..3], 1).is_none());
    }

    #[test]
    fn degenerate_inputs_give_none_or_a_point() {
        assert!(paired_change(&[1.0], &[0.0], 1).is_none());
        assert!(paired_change(&[1.0, 2.0], &[1.0], 1).is_none());
        let one = paired_change(&[2.0], &[1.0], 1).unwrap();
        assert_eq!((one.mean, one.ci95), (1.0, [1.0, 1.0]));
        // zero on nine roads of ten: most resamples divide by 0, so no interval, never a NaN
        let mut rare = vec![0.0; 10];
        rare[3] = 0.2;
        assert!(paired_change(&rare, &rare, 1).is_none());
        assert!(bootstrap(&[], 1).is_none());
        assert!(bootstrap(&[1.0, f64::NAN], 1).is_none());
    }
}
