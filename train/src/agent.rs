//! The PPO agent as one burn module — the run's only parameter store: a QNN actor (the
//! action mean, tanh output), a state-independent log-std vector and a QNN critic (value = real
//! part of its single, linear output quaternion). Adam updates it in place between minibatches
//! (`adam.rs`), a checkpoint saves it as `agent.bpk`, and the step loop runs its actor frozen,
//! exported once per rollout ([`Agent::actor_layers`]).
use burn::config::Config;
use burn::module::{Module, Param};
use burn::tensor::{Device, Tensor, TensorData};
use hisrl_envs::policy::{InitScheme, LayerFile};

use crate::adam::values;
use crate::config::{PpoSection, TrainConfig};
use crate::quaternion::{QuaternionMlp, QuaternionMlpConfig};
use crate::stream_seeds;

/// Widths and initialisation of an [`Agent`].
#[derive(Config, Debug)]
pub struct AgentConfig {
    /// Observation size (a multiple of 4).
    pub obs_dim: usize,
    /// Action size.
    pub act_dim: usize,
    /// Actor hidden widths (multiples of 4).
    pub actor_hidden: Vec<usize>,
    /// Critic hidden widths (multiples of 4).
    pub critic_hidden: Vec<usize>,
    /// Master seed: the actor is drawn from it, the critic from its [`stream_seeds::CRITIC`] stream.
    pub seed: u64,
    /// Fan rule of both networks' initialisation.
    #[config(default = "InitScheme::Glorot")]
    pub scheme: InitScheme,
    /// Factor on the actor's initial output-layer weights.
    #[config(default = 1.0)]
    pub actor_output_gain: f32,
    /// Initial log standard deviation of every action.
    #[config(default = 0.0)]
    pub init_log_std: f32,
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

impl AgentConfig {
    /// The agent of the PPO run `cfg` (section `ppo`) on an env of `obs_dim` observations and
    /// `act_dim` actions.
    pub fn for_run(cfg: &TrainConfig, ppo: &PpoSection, obs_dim: usize, act_dim: usize) -> Self {
        Self::new(
            obs_dim,
            act_dim,
            cfg.network.actor_hidden.clone(),
            ppo.critic_hidden.clone(),
            cfg.seed,
        )
        .with_scheme(cfg.network.init_scheme())
        .with_actor_output_gain(cfg.network.actor_output_gain)
        .with_init_log_std(ppo.init_log_std)
    }

    /// The actor network's own config (the `untrained` baseline of a policy file rebuilds it
    /// from the metadata: seed, scheme, gain).
    pub fn actor(&self) -> QuaternionMlpConfig {
        QuaternionMlpConfig::new(self.obs_dim, self.actor_hidden.clone(), self.act_dim)
            .with_seed(self.seed)
            .with_scheme(self.scheme)
            .with_output_gain(self.actor_output_gain)
    }

    /// The agent at its initialisation on `device`.
    pub fn init(&self, device: &Device) -> Agent {
        let critic = QuaternionMlpConfig::new(self.obs_dim, self.critic_hidden.clone(), 1)
            .with_seed(stream_seeds::derive(self.seed, stream_seeds::CRITIC))
            .with_scheme(self.scheme);
        Agent {
            actor: self.actor().init(device),
            log_std: Param::from_tensor(Tensor::from_data(
                TensorData::new(vec![self.init_log_std; self.act_dim], [self.act_dim]),
                device,
            )),
            critic: critic.init(device),
        }
    }
}

impl Agent {
    /// The actor's layers: the frozen export the step loop and policy files run.
    pub fn actor_layers(&self) -> Vec<LayerFile> {
        self.actor.to_layers()
    }

    /// The log standard deviations.
    pub fn log_std_values(&self) -> Vec<f32> {
        values(self.log_std.val())
    }

    /// Critic values of `rows` normalised observations (row-major, `obs_dim` each), outside any
    /// gradient.
    pub fn values_of(&self, obs: &[f32], rows: usize) -> Vec<f32> {
        let device = self.log_std.val().device();
        let d = obs.len() / rows.max(1);
        let x = Tensor::<2>::from_data(TensorData::new(obs.to_vec(), [rows, d]), &device);
        values(
            self.critic
                .forward_linear_output(x)
                .slice([0..rows, 0..1])
                .reshape([rows])
                .detach(),
        )
    }

    /// Whether every parameter is finite.
    pub fn is_finite(&self) -> bool {
        let mut all = self.actor_layers();
        all.extend(self.critic.to_layers());
        self.log_std_values().iter().all(|v| v.is_finite())
            && all.iter().all(|l| {
                [&l.r, &l.i, &l.j, &l.k]
                    .iter()
                    .all(|m| m.iter().flatten().all(|v| v.is_finite()))
                    && l.bias.iter().all(|v| v.is_finite())
            })
    }
}
