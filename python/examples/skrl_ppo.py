"""skrl PPO on hisrl's native vector env, through skrl's own Gymnasium wrapper.

The env comes from ``gymnasium.make_vec`` (the native vector env), wrapped in Gymnasium's
``RecordEpisodeStatistics`` for the figures printed at the end, then in skrl's ``wrap_env``;
the models and the PPO configuration follow skrl's Pendulum example. Writes nothing but a
temporary directory. Opt-in: needs torch and skrl (``scripts/python-clients`` sets up a venv
and runs this).

    python python/examples/skrl_ppo.py --steps 4096 --num-envs 4
"""

import argparse
import tempfile
import time

import gymnasium as gym
import numpy as np
import torch
import torch.nn as nn
from skrl.agents.torch.ppo import PPO, PPO_CFG
from skrl.envs.wrappers.torch import wrap_env
from skrl.memories.torch import RandomMemory
from skrl.models.torch import DeterministicMixin, GaussianMixin, Model
from skrl.resources.preprocessors.torch import RunningStandardScaler
from skrl.trainers.torch import SequentialTrainer
from skrl.utils import set_seed

import hisrl  # noqa: F401 (registers the hisrl/ ids)


class Policy(GaussianMixin, Model):
    """A Gaussian MLP policy (64-64, tanh mean in the env's [-1, 1] actions)."""

    def __init__(self, observation_space, state_space, action_space, device):
        Model.__init__(
            self,
            observation_space=observation_space,
            state_space=state_space,
            action_space=action_space,
            device=device,
        )
        GaussianMixin.__init__(self, clip_actions=True)
        self.net = nn.Sequential(
            nn.Linear(self.num_observations, 64),
            nn.Tanh(),
            nn.Linear(64, 64),
            nn.Tanh(),
            nn.Linear(64, self.num_actions),
            nn.Tanh(),
        )
        self.log_std_parameter = nn.Parameter(-torch.ones(self.num_actions))

    def compute(self, inputs, role):
        return self.net(inputs["observations"]), {"log_std": self.log_std_parameter}


class Value(DeterministicMixin, Model):
    """An MLP state value (64-64)."""

    def __init__(self, observation_space, state_space, action_space, device):
        Model.__init__(
            self,
            observation_space=observation_space,
            state_space=state_space,
            action_space=action_space,
            device=device,
        )
        DeterministicMixin.__init__(self)
        self.net = nn.Sequential(
            nn.Linear(self.num_observations, 64),
            nn.Tanh(),
            nn.Linear(64, 64),
            nn.Tanh(),
            nn.Linear(64, 1),
        )

    def compute(self, inputs, role):
        return self.net(inputs["observations"]), {}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="hisrl/HisClassic-Active-v0")
    parser.add_argument("--steps", type=int, default=4096, help="vector steps (each num-envs env steps)")
    parser.add_argument("--num-envs", type=int, default=4)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    set_seed(args.seed)
    torch.set_num_threads(1)  # 64-unit MLPs: a second thread costs more than it gives
    raw = gym.make_vec(args.env, num_envs=args.num_envs, vectorization_mode="vector_entry_point")
    stats = gym.wrappers.vector.RecordEpisodeStatistics(raw)
    env = wrap_env(stats, wrapper="gymnasium")
    device = env.device

    cfg = PPO_CFG()
    cfg.rollouts = 512
    cfg.learning_epochs = 4
    cfg.mini_batches = 4
    cfg.discount_factor = 0.99
    cfg.gae_lambda = 0.95
    cfg.learning_rate = 3e-4
    cfg.observation_preprocessor = RunningStandardScaler
    cfg.observation_preprocessor_kwargs = {"size": env.observation_space, "device": device}
    cfg.value_preprocessor = RunningStandardScaler
    cfg.value_preprocessor_kwargs = {"size": 1, "device": device}
    cfg.value_loss_scale = 0.5
    cfg.experiment.write_interval = 0
    cfg.experiment.checkpoint_interval = 0
    with tempfile.TemporaryDirectory(prefix="hisrl-skrl-") as tmp:
        cfg.experiment.directory = tmp
        agent = PPO(
            models={
                "policy": Policy(env.observation_space, env.state_space, env.action_space, device),
                "value": Value(env.observation_space, env.state_space, env.action_space, device),
            },
            memory=RandomMemory(memory_size=cfg.rollouts, num_envs=env.num_envs, device=device),
            cfg=cfg,
            observation_space=env.observation_space,
            state_space=env.state_space,
            action_space=env.action_space,
            device=device,
        )
        # no progress bar off a terminal
        trainer_cfg = {"timesteps": args.steps, "headless": True, "disable_progressbar": None}
        trainer = SequentialTrainer(cfg=trainer_cfg, env=env, agents=agent)
        start = time.perf_counter()
        trainer.train()
        seconds = time.perf_counter() - start
    returns = np.asarray(stats.return_queue, dtype=float)
    lengths = np.asarray(stats.length_queue, dtype=int)
    env_steps = args.steps * args.num_envs
    print(f"skrl PPO: {env_steps} env steps in {seconds:.0f} s ({env_steps / seconds:.0f} steps/s)")
    if returns.size == 0:
        raise SystemExit("no episode ended: raise --steps")
    print(
        f"  {stats.episode_count} episodes (length {lengths.min()}..{lengths.max()}): return first "
        f"{returns[0]:.1f}, last {returns[-1]:.1f}, mean {returns.mean():.1f}"
    )


if __name__ == "__main__":
    main()
