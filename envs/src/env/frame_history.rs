//! The observation's past frames (`observation.history`): a ring of the last
//! `history · history_stride` current frames, from which each observation appends the frames
//! `k · stride` steps back, `k = 1..=history`, most recent first.

/// The frames an episode has observed, as far back as the observation reaches.
#[derive(Clone, Debug)]
pub(super) struct FrameHistory {
    /// Entries per frame.
    frame: usize,
    /// Past frames appended to each observation.
    history: usize,
    /// Control steps between them.
    stride: usize,
    /// The last `history · stride` frames, `frame` entries each, the oldest at `head`.
    ring: Vec<f32>,
    /// The ring's oldest frame.
    head: usize,
    /// No frame observed yet this episode.
    empty: bool,
}

impl FrameHistory {
    /// The history of `history` frames `stride` steps apart, of `frame` entries each; `None`
    /// without history.
    pub(super) fn new(frame: usize, history: usize, stride: usize) -> Option<Self> {
        (history > 0).then(|| Self {
            frame,
            history,
            stride,
            ring: vec![0.0; frame * history * stride],
            head: 0,
            empty: true,
        })
    }

    /// Forgets the episode: the next frame is its first.
    pub(super) fn clear(&mut self) {
        self.empty = true;
    }

    /// Appends the past frames to `obs`, whose first `frame` entries hold the current frame,
    /// and records that frame. An episode's first frame stands for every frame before it.
    pub(super) fn append(&mut self, obs: &mut [f32]) {
        let (n, depth) = (self.frame, self.history * self.stride);
        let (current, past) = obs.split_at_mut(n);
        if self.empty {
            for slot in self.ring.chunks_exact_mut(n) {
                slot.copy_from_slice(current);
            }
            self.head = 0;
            self.empty = false;
        }
        // the frame `lag` steps back sits `depth − lag` slots after the oldest
        for (k, out) in past.chunks_exact_mut(n).enumerate() {
            let slot = (self.head + depth - (k + 1) * self.stride) % depth;
            out.copy_from_slice(&self.ring[slot * n..(slot + 1) * n]);
        }
        // the current frame replaces the oldest
        self.ring[self.head * n..(self.head + 1) * n].copy_from_slice(current);
        self.head = (self.head + 1) % depth;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Observes frames `[t, −t]` at t = 1, 2, …, 6 and returns each observation.
    fn run(history: usize, stride: usize) -> Vec<Vec<f32>> {
        let mut h = FrameHistory::new(2, history, stride).unwrap();
        (1..=6)
            .map(|t| {
                let mut obs = vec![0.0; 2 * (1 + history)];
                obs[..2].copy_from_slice(&[t as f32, -(t as f32)]);
                h.append(&mut obs);
                obs
            })
            .collect()
    }

    #[test]
    fn each_past_frame_is_the_frame_its_lag_back_and_the_first_stands_before_it() {
        let obs = run(2, 1);
        assert_eq!(obs[0], [1.0, -1.0, 1.0, -1.0, 1.0, -1.0]);
        assert_eq!(obs[1], [2.0, -2.0, 1.0, -1.0, 1.0, -1.0]);
        assert_eq!(obs[5], [6.0, -6.0, 5.0, -5.0, 4.0, -4.0]);
        let obs = run(2, 2);
        assert_eq!(obs[2], [3.0, -3.0, 1.0, -1.0, 1.0, -1.0]);
        assert_eq!(obs[5], [6.0, -6.0, 4.0, -4.0, 2.0, -2.0]);
    }

    #[test]
    fn a_cleared_history_starts_again_from_its_next_frame() {
        let mut h = FrameHistory::new(1, 1, 3).unwrap();
        let mut obs = [5.0, 0.0];
        h.append(&mut obs);
        h.clear();
        let mut obs = [7.0, 0.0];
        h.append(&mut obs);
        assert_eq!(obs, [7.0, 7.0]);
    }
}
