//! Trainer 1 (`learning.md`): clipped PPO with GAE(λ), a QNN actor and critic, observation
//! normalisation, reward scaling, Adam with global-norm clipping and LR annealing.
pub use loss::{ppo_loss, LossCoefficients, LossStats, Minibatch};
pub use rollout::Rollout;
pub use trainer::{PpoTrainer, RunOutcome, RunPaths};

mod loss;
mod rollout;
mod trainer;
