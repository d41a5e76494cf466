//! The disjoint road-seed sets (training, validation, test) and the held-out episodes drawn
//! from a range of seeds.
use crate::env::{EnvConfig, EpisodeSpec};

/// Road seeds of the validation set: evaluation during training and any tuning.
pub const VALIDATION_SEEDS: std::ops::Range<u64> = 2_000_000_000..3_000_000_000;
/// Road seeds of the test set: `compare` and `eval` by default; never used for training,
/// validation or tuning. (Training roads are the seeds with [`crate::env::TRAINING_SEED_BIT`]
/// set, drawn by the environments themselves.)
pub const TEST_SEEDS: std::ops::Range<u64> = 1_000_000_000..2_000_000_000;

/// Which of the disjoint road-seed sets a range of seeds lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SeedSet {
    /// Top bit set: the environments' own draws.
    Training,
    /// [`VALIDATION_SEEDS`].
    Validation,
    /// [`TEST_SEEDS`].
    Test,
    /// Below 10⁹ or between the sets: ad-hoc roads (examples, tuning of presets).
    Unassigned,
}

impl SeedSet {
    /// The set holding all of `first..first + count`, or `None` when the range straddles two.
    pub fn of(first: u64, count: u64) -> Option<Self> {
        let last = first.checked_add(count.max(1) - 1)?;
        let set = |s: u64| {
            if s & crate::env::TRAINING_SEED_BIT != 0 {
                Self::Training
            } else if VALIDATION_SEEDS.contains(&s) {
                Self::Validation
            } else if TEST_SEEDS.contains(&s) {
                Self::Test
            } else {
                Self::Unassigned
            }
        };
        let (a, b) = (set(first), set(last));
        // an unassigned range may not enclose a whole set either
        let encloses = first < TEST_SEEDS.start && last >= TEST_SEEDS.start
            || first < VALIDATION_SEEDS.start && last >= VALIDATION_SEEDS.start;
        (a == b && !encloses).then_some(a)
    }

    /// One line naming every set, for reports.
    pub const LEGEND: &'static str = "road seed sets: training = top bit set (2^63…), \
         validation = 2·10⁹…3·10⁹−1 (eval during training, tuning), test = 10⁹…2·10⁹−1";
}

/// The held-out road episodes `seed, seed + 1, …`: classes cycled through the config's list,
/// speeds spread evenly over its range (held out: training roads have the top seed bit set).
pub fn held_out_specs(cfg: &EnvConfig, episodes: usize, seed: u64) -> Vec<EpisodeSpec> {
    let (lo, hi) = (cfg.road.speed[0], cfg.road.speed[1]);
    (0..episodes)
        .map(|i| EpisodeSpec {
            class: cfg.road.classes[i % cfg.road.classes.len()],
            speed: lo + (hi - lo) * (i as f64 + 0.5) / episodes as f64,
            road_seed: seed + i as u64,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_sets_are_disjoint_and_ranges_may_not_straddle_them() {
        assert_eq!(SeedSet::of(1_000_000_000, 10), Some(SeedSet::Test));
        assert_eq!(SeedSet::of(2_000_000_000, 4), Some(SeedSet::Validation));
        assert_eq!(SeedSet::of(1, 6), Some(SeedSet::Unassigned));
        assert_eq!(SeedSet::of(1 << 63, 1), Some(SeedSet::Training));
        assert_eq!(SeedSet::of(1_999_999_999, 2), None);
        assert_eq!(SeedSet::of(999_999_999, 2), None);
        assert_eq!(SeedSet::of(0, 4_000_000_000), None);
        assert_eq!(SeedSet::of(u64::MAX, 2), None);
    }
}
