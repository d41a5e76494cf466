//! Trainer 1 (`docs/learning.md`): clipped PPO with GAE(λ), a QNN actor and critic, observation
//! normalisation, reward scaling, Adam with global-norm clipping and LR annealing — one small
//! module per step of the loop.
pub use loss::{ppo_loss, LossCoefficients, LossStats, LossTerms};
pub use minibatch::Minibatch;
pub use profile::PhaseTimes;
pub use rollout::Rollout;
pub use trainer::{MinibatchRecord, PpoTrainer, RunOutcome, RunPaths, UpdateReport};

mod acting;
mod episodes;
mod gae;
mod gaussian;
mod loss;
mod minibatch;
mod normalize;
mod profile;
mod rollout;
mod trainer;
