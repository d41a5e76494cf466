//! Episode statistics of the training environments for the log: the returns and lengths of
//! the most recent finished episodes, as each env reports them (`Info::episode`).
use std::collections::VecDeque;

use hisrl_envs::env::EpisodeSummary;

/// Finished episodes remembered for the mean.
const WINDOW: usize = 20;

/// The recent finished training episodes.
#[derive(Clone, Debug, Default)]
pub struct EpisodeStats {
    recent: VecDeque<(f64, usize)>,
}

impl EpisodeStats {
    /// Records a finished episode.
    pub fn record(&mut self, e: &EpisodeSummary) {
        self.recent.push_back((e.episode_return, e.length));
        if self.recent.len() > WINDOW {
            self.recent.pop_front();
        }
    }

    /// Mean return and mean length of the recent episodes (`None` before the first).
    pub fn mean(&self) -> Option<(f64, f64)> {
        let n = self.recent.len() as f64;
        (!self.recent.is_empty()).then(|| {
            (
                self.recent.iter().map(|e| e.0).sum::<f64>() / n,
                self.recent.iter().map(|e| e.1 as f64).sum::<f64>() / n,
            )
        })
    }
}
