//! Where a PPO run's wall time goes: the seconds each phase of the loop took, summed over the
//! updates of this process (`hisrl bench` prints them per environment step). Timing reads the
//! clock only; it changes no bit of the run.
use std::time::Instant;

use serde::Serialize;

/// A phase of the PPO loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The vector env's steps (physics, sensors, rewards, resets).
    EnvStep,
    /// The frozen actor on each observation: normalisation, the mean, the sampled action.
    Inference,
    /// The critic's values of the rollout (batched, no autodiff graph).
    Values,
    /// Advantages and returns.
    Gae,
    /// Minibatches gathered from the rollout (and CAPS's next and perturbed rows).
    Gather,
    /// The loss's forward pass on autodiff (the mirror's second pass and CAPS's terms in it).
    Forward,
    /// Its backward pass.
    Backward,
    /// Adam with global-norm clipping.
    Optimizer,
    /// Scalars to TensorBoard and CSV.
    Logging,
    /// Validation roads.
    Evaluation,
    /// Checkpoints.
    Checkpoint,
}

/// Seconds per phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PhaseTimes {
    /// [`Phase::EnvStep`] [s].
    pub env_step: f64,
    /// [`Phase::Inference`] [s].
    pub inference: f64,
    /// [`Phase::Values`] [s].
    pub values: f64,
    /// [`Phase::Gae`] [s].
    pub gae: f64,
    /// [`Phase::Gather`] [s].
    pub gather: f64,
    /// [`Phase::Forward`] [s].
    pub forward: f64,
    /// [`Phase::Backward`] [s].
    pub backward: f64,
    /// [`Phase::Optimizer`] [s].
    pub optimizer: f64,
    /// [`Phase::Logging`] [s].
    pub logging: f64,
    /// [`Phase::Evaluation`] [s].
    pub evaluation: f64,
    /// [`Phase::Checkpoint`] [s].
    pub checkpoint: f64,
}

impl PhaseTimes {
    /// Adds the time since `start` to `phase`, and returns now (the next phase's start).
    pub(super) fn lap(&mut self, phase: Phase, start: Instant) -> Instant {
        let now = Instant::now();
        *self.slot(phase) += (now - start).as_secs_f64();
        now
    }

    fn slot(&mut self, phase: Phase) -> &mut f64 {
        match phase {
            Phase::EnvStep => &mut self.env_step,
            Phase::Inference => &mut self.inference,
            Phase::Values => &mut self.values,
            Phase::Gae => &mut self.gae,
            Phase::Gather => &mut self.gather,
            Phase::Forward => &mut self.forward,
            Phase::Backward => &mut self.backward,
            Phase::Optimizer => &mut self.optimizer,
            Phase::Logging => &mut self.logging,
            Phase::Evaluation => &mut self.evaluation,
            Phase::Checkpoint => &mut self.checkpoint,
        }
    }

    /// Each phase by name with its seconds, in loop order.
    pub fn named(&self) -> [(&'static str, f64); 11] {
        [
            ("env step", self.env_step),
            ("rollout inference", self.inference),
            ("values", self.values),
            ("GAE", self.gae),
            ("minibatch gather", self.gather),
            ("loss forward", self.forward),
            ("loss backward", self.backward),
            ("optimizer", self.optimizer),
            ("logging", self.logging),
            ("evaluation", self.evaluation),
            ("checkpoints", self.checkpoint),
        ]
    }

    /// The time from `before` (an earlier reading of the same run) to `self`, per phase [s].
    pub fn since(&self, before: &PhaseTimes) -> PhaseTimes {
        let (a, b) = (self.named(), before.named());
        let d = |i: usize| a[i].1 - b[i].1;
        PhaseTimes {
            env_step: d(0),
            inference: d(1),
            values: d(2),
            gae: d(3),
            gather: d(4),
            forward: d(5),
            backward: d(6),
            optimizer: d(7),
            logging: d(8),
            evaluation: d(9),
            checkpoint: d(10),
        }
    }

    /// Their sum [s].
    pub fn total(&self) -> f64 {
        self.named().iter().map(|(_, s)| s).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lap_adds_to_its_phase_alone() {
        let mut t = PhaseTimes::default();
        let start = Instant::now() - std::time::Duration::from_millis(5);
        t.lap(Phase::Backward, start);
        assert!(t.backward >= 0.005, "{t:?}");
        assert_eq!(t.total(), t.backward);
        assert_eq!(t.named()[6], ("loss backward", t.backward));
        let before = t;
        t.lap(Phase::Gae, start);
        let d = t.since(&before);
        assert_eq!((d.backward, d.gae), (0.0, t.gae));
    }
}
