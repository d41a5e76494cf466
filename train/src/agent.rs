//! The PPO agent's parameters: a QNN actor (the action mean, tanh output), a state-independent
//! log-std vector and a QNN critic (value = real part of its single, linear output quaternion).
//!
//! The trainer keeps every parameter in one flat `f32` vector (actor layers, log-std, critic
//! layers; per layer `r, i, j, k` row-major, then `bias`) so that Adam, global-norm clipping
//! and checkpoints see one deterministic vector; [`Agent`] is the burn module built from it
//! for a forward/backward pass, and the frozen actor is a policy file built from it.
use burn::module::{Module, Param};
use burn::tensor::Gradients;
use burn::tensor::{Device, Tensor, TensorData};
use hisrl_envs::policy::{InitScheme, LayerFile, PolicyFile};

use crate::flat::{layers_len, push_grad, push_layers, push_mlp_grad, read_layers, values};
use crate::quaternion::QuaternionMlp;
use crate::seeds;

/// Layer widths of the agent's two networks.
#[derive(Clone, Debug, PartialEq)]
pub struct AgentShape {
    /// Observation size (a multiple of 4).
    pub obs_dim: usize,
    /// Action size.
    pub act_dim: usize,
    /// Actor hidden widths (multiples of 4).
    pub actor_hidden: Vec<usize>,
    /// Critic hidden widths (multiples of 4).
    pub critic_hidden: Vec<usize>,
}

/// The agent as a burn module (actor, log-std, critic).
#[derive(Module, Debug)]
pub struct Agent {
    /// Action mean network (tanh output, first `act_dim` outputs used).
    pub actor: QuaternionMlp,
    /// Log standard deviation of the Gaussian policy, per action.
    pub log_std: Param<Tensor<1>>,
    /// Value network (linear output; the real part of output quaternion 0 is the value).
    pub critic: QuaternionMlp,
}

/// The agent's parameters as plain values.
#[derive(Clone, Debug, PartialEq)]
pub struct AgentParams {
    /// Widths.
    pub shape: AgentShape,
    /// Actor layers.
    pub actor: Vec<LayerFile>,
    /// Log standard deviations.
    pub log_std: Vec<f32>,
    /// Critic layers.
    pub critic: Vec<LayerFile>,
}

impl AgentParams {
    /// The agent at its initialisation: actor from `PolicyFile::initialise_with(seed)` with
    /// its output layer scaled by `output_gain` (so the `untrained` baseline of the same seed
    /// and gain is this very actor), critic from the derived stream [`seeds::CRITIC`], log-std `init_log_std`.
    pub fn initialise(
        shape: AgentShape,
        seed: u64,
        scheme: InitScheme,
        output_gain: f32,
        init_log_std: f32,
    ) -> Self {
        let init = |hidden: &[usize], out: usize, seed: u64| {
            PolicyFile::initialise_with("", "", shape.obs_dim, out, hidden, seed, scheme)
        };
        let mut actor = init(&shape.actor_hidden, shape.act_dim, seed);
        actor.scale_output_layer(output_gain);
        Self {
            actor: actor.layers,
            log_std: vec![init_log_std; shape.act_dim],
            critic: init(&shape.critic_hidden, 1, seeds::derive(seed, seeds::CRITIC)).layers,
            shape,
        }
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        layers_len(&self.actor) + self.log_std.len() + layers_len(&self.critic)
    }

    /// Whether there are none (never for a built agent).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// All parameters in the flat order (actor layers, log-std, critic layers).
    pub fn to_flat(&self) -> Vec<f32> {
        let mut out = Vec::with_capacity(self.len());
        push_layers(&self.actor, &mut out);
        out.extend(&self.log_std);
        push_layers(&self.critic, &mut out);
        out
    }

    /// Overwrites every parameter from `flat` (length [`AgentParams::len`]).
    pub fn set_flat(&mut self, flat: &[f32]) {
        let mut at = read_layers(&mut self.actor, flat);
        let n = self.log_std.len();
        self.log_std.copy_from_slice(&flat[at..at + n]);
        at += n;
        read_layers(&mut self.critic, &flat[at..]);
    }

    /// The burn module holding these values on `device`.
    pub fn module(&self, device: &Device) -> Agent {
        Agent {
            actor: QuaternionMlp::from_layers(&self.actor, device),
            log_std: Param::from_tensor(Tensor::from_data(
                TensorData::new(self.log_std.clone(), [self.log_std.len()]),
                device,
            )),
            critic: QuaternionMlp::from_layers(&self.critic, device),
        }
    }

    /// The values of a module of this shape (e.g. one loaded from a `.bpk`).
    pub fn from_module(shape: AgentShape, agent: &Agent) -> Self {
        Self {
            actor: agent.actor.to_layers(),
            log_std: values(agent.log_std.val()),
            critic: agent.critic.to_layers(),
            shape,
        }
    }

    /// The gradient of every parameter in the flat order (zero where a parameter took no
    /// part in the loss).
    pub fn gradient(&self, agent: &Agent, grads: &Gradients) -> Vec<f32> {
        let mut out = Vec::with_capacity(self.len());
        push_mlp_grad(&agent.actor, grads, &mut out);
        push_grad(&agent.log_std, grads, &mut out);
        push_mlp_grad(&agent.critic, grads, &mut out);
        out
    }

    /// The frozen actor: a policy file for `env_id` (normaliser and metadata set by the caller).
    pub fn actor_file(&self, env_id: &str, env_config_hash: &str) -> PolicyFile {
        let mut f = PolicyFile::initialise(
            env_id,
            env_config_hash,
            self.shape.obs_dim,
            self.shape.act_dim,
            &[],
            0,
        );
        f.layers = self.actor.clone();
        f
    }
}
