//! Trainer 2 (`docs/learning.md`): the paper's specialized learning — a QNN plant emulator fitted to
//! exploratory transitions and a QNN controller trained by gradient through it (eq 21).
pub use dataset::{collect, Dataset, Segment};
pub use model::{
    emulator_loss_and_grad, emulator_rollout_at, grads_on_objective, ControllerObjective, Scales,
    Windows,
};
pub use trainer::{
    horizon_below_persistence, report_horizons, EmulatorAccuracy, EmulatorState, EmulatorTrainer,
    HorizonError,
};

mod dataset;
mod model;
mod trainer;
