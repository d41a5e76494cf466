"""``hisrl.sb3.VecEnv``: a Stable-Baselines3 ``VecEnv`` over the native vector env.

SB3 resets on the same step: when an episode ends, the step returns the next episode's first
observation, with the final one in ``info["terminal_observation"]`` and
``info["TimeLimit.truncated"]`` set when the time limit (not a physical end) ended it, so
that SB3's PPO bootstraps truncated episodes from their final value. The end-of-episode
summary is ``info["episode_metrics"]``; ``info["episode"]`` is SB3's own, filled by its
``VecMonitor`` (wrap the env in it for SB3's ``ep_rew_mean`` and ``evaluate_policy``). Needs
``stable-baselines3`` (``pip install "./python[sb3]"``).
"""

from collections.abc import Sequence
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv as Sb3VecEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnvIndices

from hisrl.infos import unbatch
from hisrl.vector import SuspensionVectorEnv


class VecEnv(Sb3VecEnv):
    """``num_envs`` hisrl environments of ``env_id`` for SB3; ``options`` as
    :class:`hisrl.SuspensionVectorEnv` takes them (``threads``, overrides)."""

    def __init__(self, env_id: str = "HisClassic-Active-v0", num_envs: int = 8, **options: Any):
        self.venv = SuspensionVectorEnv(env_id, num_envs, **options)
        super().__init__(num_envs, self.venv.single_observation_space, self.venv.single_action_space)
        self.metadata = self.venv.metadata
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        """Resets every environment with the seeds of ``seed()`` (once), else continuing."""
        seeds = self._seeds
        if all(s is None for s in seeds):
            obs, infos = self.venv.reset()
        elif all(s is not None and s == seeds[0] + i for i, s in enumerate(seeds)):
            obs, infos = self.venv.reset(seed=seeds[0])
        else:
            obs, infos = self.venv.reset(seed=list(seeds))
        self.reset_infos = unbatch(infos, self.num_envs)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        """Stores the actions ``[num_envs, act_dim]`` of the next ``step_wait``."""
        self._actions = np.asarray(actions, dtype=np.float32).reshape(self.venv.action_space.shape)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        """Steps, then resets the environments whose episode ended (same-step reset)."""
        if self._actions is None:
            raise RuntimeError("step_wait called before step_async")
        obs, rewards, terminated, truncated, batched = self.venv.step(self._actions)
        self._actions = None
        dones = terminated | truncated
        infos = unbatch(batched, self.num_envs)
        for i, info in enumerate(infos):
            info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        if dones.any():
            for k in np.flatnonzero(dones):
                infos[k]["terminal_observation"] = obs[k].copy()
            obs, reset_infos = self.venv.reset(options={"reset_mask": dones})
            for j, info in enumerate(unbatch(reset_infos, self.num_envs)):
                if dones[j]:
                    self.reset_infos[j] = info
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Nothing to release beyond the native env (its threads stop when it is dropped)."""

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """An attribute of the (identical) environments, once per index."""
        value = getattr(self.venv, attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Not supported: the environments live in Rust."""
        raise AttributeError(f"cannot set {attr_name!r}: hisrl's environments live in Rust")

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any
    ) -> list[Any]:
        """Not supported: the environments live in Rust."""
        raise AttributeError(f"cannot call {method_name!r}: hisrl's environments live in Rust")

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        """Never wrapped: no SB3 ``Monitor`` inside (``VecMonitor`` goes outside)."""
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        """No rendering."""
        return [None for _ in range(self.num_envs)]
