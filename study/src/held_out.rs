//! The held-out roads and the one runner every study evaluates on them: `compare`, `eval`, the
//! trainer's validation and Python's `hisrl.evaluate` all run a controller over
//! [`HeldOutRoads::specs`] with [`run_roads`] and summarise the result with [`RoadRuns`].
use std::collections::BTreeMap;

use hisrl_envs::controller::Controller;
use hisrl_envs::env::{EnvConfig, EpisodeSpec, SuspensionEnv};
use hisrl_envs::limits::{count, EPISODES_RANGE, MAX_EPISODES};
use hisrl_envs::metrics::Metric;
use hisrl_envs::runner::{run_episode, EpisodeRecord, EvaluateError};
use hisrl_envs::seed_sets::held_out_specs;
pub use hisrl_envs::seed_sets::{SeedSet, TEST_SEEDS, VALIDATION_SEEDS};
use hisrl_envs::ConfigError;
use serde::Serialize;

use crate::stats::{bootstrap, paired_change, Stat};

/// `episodes` road episodes from `first_seed`, all inside one seed set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HeldOutRoads {
    first_seed: u64,
    episodes: usize,
    set: SeedSet,
}

impl HeldOutRoads {
    /// The test roads `TEST_SEEDS.start..` (never used for training, validation or tuning).
    pub fn test(episodes: usize) -> Result<Self, ConfigError> {
        Self::new(episodes, TEST_SEEDS.start)
    }

    /// Checks `episodes` (1 to [`MAX_EPISODES`]) and that the roads lie in one seed set that is
    /// not the training roads; the errors name `--episodes` and `--seed`.
    pub fn new(episodes: usize, first_seed: u64) -> Result<Self, ConfigError> {
        Self::named(episodes, first_seed, ["--episodes", "--seed"])
    }

    /// [`Self::new`] with the caller's names of the two fields in its errors.
    pub fn named(episodes: usize, first_seed: u64, fields: [&str; 2]) -> Result<Self, ConfigError> {
        count(fields[0], episodes, MAX_EPISODES, EPISODES_RANGE)?;
        match SeedSet::of(first_seed, episodes as u64) {
            Some(set @ (SeedSet::Test | SeedSet::Validation | SeedSet::Unassigned)) => Ok(Self {
                first_seed,
                episodes,
                set,
            }),
            _ => Err(ConfigError::OutOfRange {
                field: fields[1].into(),
                value: first_seed as f64,
                accepted: "a start whose episodes' roads lie inside one seed set and below 2^63 \
                           (test 1e9…2e9, validation 2e9…3e9; the top bit marks training roads)",
            }),
        }
    }

    /// First road seed.
    pub fn first_seed(&self) -> u64 {
        self.first_seed
    }

    /// Number of road episodes.
    pub fn episodes(&self) -> usize {
        self.episodes
    }

    /// The seed set they lie in.
    pub fn set(&self) -> SeedSet {
        self.set
    }

    /// Last road seed.
    pub fn last_seed(&self) -> u64 {
        self.first_seed + self.episodes as u64 - 1
    }

    /// The seed of every bootstrap over these roads (the first road seed): one set of resampled
    /// roads for every metric and controller.
    pub fn bootstrap_seed(&self) -> u64 {
        self.first_seed
    }

    /// A warning for figures that are not test figures, `None` on the test roads.
    pub fn warning(&self) -> Option<String> {
        let which = match self.set {
            SeedSet::Test => return None,
            SeedSet::Validation => "validation",
            _ => "unassigned",
        };
        Some(format!(
            "seeds {}.. are {which} roads, not test roads: figures from them are not test \
             figures ({})",
            self.first_seed,
            SeedSet::LEGEND
        ))
    }

    /// The episodes on `cfg`: classes cycled through its list, speeds spread evenly over its
    /// range.
    pub fn specs(&self, cfg: &EnvConfig) -> Vec<EpisodeSpec> {
        held_out_specs(cfg, self.episodes, self.first_seed)
    }

    /// Their description in reports.
    pub fn report(&self) -> RoadsReport {
        RoadsReport {
            set: self.set,
            first_seed: self.first_seed,
            last_seed: self.last_seed(),
            legend: SeedSet::LEGEND,
        }
    }
}

/// Which roads a report is on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoadsReport {
    /// Their seed set.
    pub set: SeedSet,
    /// First road seed.
    pub first_seed: u64,
    /// Last road seed.
    pub last_seed: u64,
    /// The seed sets, in words.
    pub legend: &'static str,
}

/// One controller's episodes on a list of roads.
#[derive(Clone, Debug, Default)]
pub struct RoadRuns {
    /// Per road: metric → value (finite values only, [`hisrl_envs::metrics::Metrics::values`]).
    pub metrics: Vec<BTreeMap<Metric, f64>>,
    /// Per road: why it ended early, if it did.
    pub reasons: Vec<Option<&'static str>>,
    /// Per road: the return and length of the episode.
    pub returns: Vec<(f64, usize)>,
    /// The first road's recorded trajectory, when asked for.
    pub first: Option<EpisodeRecord>,
}

/// Runs `ctl` on `env` over every road of `specs`, in order; `record_first` keeps the first
/// road's trajectory.
pub fn run_roads(
    env: &mut SuspensionEnv,
    ctl: &mut dyn Controller,
    specs: &[EpisodeSpec],
    record_first: bool,
) -> Result<RoadRuns, EvaluateError> {
    let mut runs = RoadRuns::default();
    for (i, spec) in specs.iter().enumerate() {
        let rec = run_episode(env, ctl, *spec, record_first && i == 0)?;
        runs.metrics.push(rec.summary.metrics.values());
        runs.reasons.push(rec.reason);
        runs.returns
            .push((rec.summary.episode_return, rec.summary.length));
        if record_first && i == 0 {
            runs.first = Some(rec);
        }
    }
    Ok(runs)
}

impl RoadRuns {
    /// Per-road values of `metric` (NaN where a road has none: an optional metric this env
    /// lacks, or a non-finite value).
    pub fn column(&self, metric: Metric) -> Vec<f64> {
        self.metrics
            .iter()
            .map(|r| r.get(&metric).copied().unwrap_or(f64::NAN))
            .collect()
    }

    /// Mean of `metric` over the roads, summed in road order.
    pub fn mean(&self, metric: Metric) -> f64 {
        self.column(metric).iter().sum::<f64>() / self.metrics.len() as f64
    }

    /// The metrics of the first road, by name.
    pub fn keys(&self) -> Vec<Metric> {
        self.metrics
            .first()
            .map(|m| m.keys().copied().collect())
            .unwrap_or_default()
    }

    /// Number of episodes that ended early.
    pub fn early_terminations(&self) -> usize {
        self.reasons.iter().filter(|r| r.is_some()).count()
    }

    /// Why episodes ended early, counted (`{}` when none did).
    pub fn terminations(&self) -> BTreeMap<String, usize> {
        let mut m = BTreeMap::new();
        for r in self.reasons.iter().flatten() {
            *m.entry((*r).to_string()).or_insert(0) += 1;
        }
        m
    }

    /// Mean and bootstrap interval of every metric, resampling roads with `seed` (a metric
    /// with a non-finite value on some road is left out).
    pub fn stats(&self, seed: u64) -> BTreeMap<Metric, Stat> {
        self.keys()
            .into_iter()
            .filter_map(|k| bootstrap(&self.column(k), seed).map(|s| (k, s)))
            .collect()
    }

    /// The change of every metric against `reference` on the same roads with its paired
    /// bootstrap interval (resampling roads with `seed`); metrics whose change is undefined (the
    /// reference 0 on the resampled roads, or missing) are left out.
    pub fn change_against(&self, reference: &RoadRuns, seed: u64) -> BTreeMap<Metric, Stat> {
        self.keys()
            .into_iter()
            .filter_map(|k| {
                paired_change(&self.column(k), &reference.column(k), seed).map(|c| (k, c))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roads_must_lie_in_one_set_outside_training() {
        assert_eq!(HeldOutRoads::test(10).unwrap().set(), SeedSet::Test);
        assert!(HeldOutRoads::test(10).unwrap().warning().is_none());
        let v = HeldOutRoads::new(4, VALIDATION_SEEDS.start).unwrap();
        assert!(v.warning().unwrap().contains("validation roads"));
        // straddling the test and validation sets, and the training roads, are refused by name
        let e = HeldOutRoads::new(10, TEST_SEEDS.end - 5).unwrap_err();
        assert!(e.to_string().contains("--seed"), "{e}");
        let e = HeldOutRoads::named(1, 1 << 63, ["episodes", "first_seed"]).unwrap_err();
        assert!(e.to_string().contains("first_seed"), "{e}");
        let e = HeldOutRoads::new(0, TEST_SEEDS.start).unwrap_err();
        assert!(e.to_string().contains("--episodes"), "{e}");
    }
}
