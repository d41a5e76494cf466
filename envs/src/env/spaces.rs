//! Box spaces: per-dimension `[low, high]` bounds of observations and actions, like
//! Gymnasium's `Box`.
use rand::Rng;
use serde::{Deserialize, Serialize};

/// A box `Π [low_i, high_i]` of f32 vectors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoxSpace {
    /// Lower bounds.
    pub low: Vec<f32>,
    /// Upper bounds.
    pub high: Vec<f32>,
}

impl BoxSpace {
    /// The box `[low, high]^n`.
    pub fn uniform(n: usize, low: f32, high: f32) -> Self {
        Self {
            low: vec![low; n],
            high: vec![high; n],
        }
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.low.len()
    }

    /// The shape, Gymnasium style.
    pub fn shape(&self) -> [usize; 1] {
        [self.dim()]
    }

    /// Whether `x` has the right length and lies inside (NaN is never inside).
    pub fn contains(&self, x: &[f32]) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.low.iter().zip(&self.high))
                .all(|(v, (lo, hi))| *v >= *lo && *v <= *hi)
    }

    /// A uniform sample (bounds must be finite).
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> Vec<f32> {
        self.low
            .iter()
            .zip(&self.high)
            .map(|(lo, hi)| rng.random_range(*lo..=*hi))
            .collect()
    }

    /// Whether the bounds are well formed (equal lengths, finite, low ≤ high).
    pub fn is_well_formed(&self) -> bool {
        self.low.len() == self.high.len()
            && self
                .low
                .iter()
                .zip(&self.high)
                .all(|(lo, hi)| lo.is_finite() && hi.is_finite() && lo <= hi)
    }
}
