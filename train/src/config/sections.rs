//! The sections both trainers share: the env, the actor network, evaluation and
//! checkpointing.
use hisrl_envs::policy::InitScheme;
use serde::{Deserialize, Serialize};

/// Which environment, how many copies, on how many threads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvSection {
    /// Registered environment id.
    pub id: String,
    /// Overrides of the environment preset, `key=value`.
    #[serde(default)]
    pub set: Vec<String>,
    /// Environments stepped together.
    pub num_envs: usize,
    /// Threads stepping them.
    pub threads: usize,
}

/// The actor's (controller's) widths and initialisation, shared by both trainers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkSection {
    /// Actor hidden widths (multiples of 4).
    pub actor_hidden: Vec<usize>,
    /// He instead of Glorot initialisation.
    pub he_init: bool,
    /// Factor on the actor's initial output-layer weights (small: start near zero force).
    pub actor_output_gain: f32,
    /// A mirror-symmetric actor (PPO): the mean action is `½ (μ(x) + P_a μ(P_o x))` with the
    /// env's left–right mirror `P` and a symmetric normaliser, so the mirrored car gets the
    /// mirrored action and a symmetric state (the car at rest) no roll moment.
    #[serde(default)]
    pub mirror: bool,
    /// An actor that applies no force at rest (PPO): its mean at the env's rest observation
    /// (static equilibrium, flat road) is subtracted from every action, so a car at rest
    /// stays at its passive equilibrium.
    #[serde(default)]
    pub zero_at_rest: bool,
}

impl NetworkSection {
    /// The initialisation scheme (`he_init`: He, else Glorot).
    pub fn init_scheme(&self) -> InitScheme {
        if self.he_init {
            InitScheme::He
        } else {
            InitScheme::Glorot
        }
    }
}

/// Evaluation of the deterministic policy on validation roads (PPO: every
/// `ppo.eval_every_steps`; the emulator trainer: after every round).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalSection {
    /// Validation episodes per evaluation.
    pub episodes: usize,
    /// First road seed: the validation set, 2·10⁹…3·10⁹ (`hisrl_envs::seed_sets::SeedSet`);
    /// the test set is kept for `compare`/`eval`.
    pub seed: u64,
}

/// Checkpointing (PPO: every `ppo.checkpoint_every_steps`; the emulator trainer: after every
/// round).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointSection {
    /// Checkpoints kept (older ones are deleted; ≥ 1).
    pub keep_last: usize,
}
