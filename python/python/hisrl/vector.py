"""``SuspensionVectorEnv``: N hisrl environments stepped in Rust as a ``gymnasium.vector.VectorEnv``;
``HalfCarVectorEnv`` is its deprecated old name."""

from collections.abc import Iterable, Mapping
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from hisrl._native import NativeVecEnv
from hisrl.env import check_seed, entropy_seed
from hisrl._renamed import RenamedClass, warn_renamed
from hisrl.overrides import native_id, to_overrides


class SuspensionVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` copies of one environment stepped by the Rust vector env.

    Its persistent worker threads step the environments with the GIL released. Autoreset is
    Gymnasium's ``NEXT_STEP``: the step after an episode ends resets that environment and
    returns its first observation with reward 0, ignoring its action. Environment ``i`` is
    seeded ``seed + i``; results do not depend on ``threads``. ``reset(options={"reset_mask":
    mask})`` resets only the masked environments. Infos are batched as ``SyncVectorEnv``
    batches the single-env infos.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        env_id: str = "HisClassic-Active-v0",
        num_envs: int = 1,
        overrides: Iterable[str] | Mapping[str, Any] | None = None,
        threads: int | None = None,
        render_mode: str | None = None,
        **options: Any,
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: hisrl environments do not render")
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        self.env_id = native_id(env_id)
        self.overrides = to_overrides(overrides, options)
        self._native = NativeVecEnv(self.env_id, num_envs, self.overrides, threads)
        native = self._native
        self.num_envs = num_envs
        self.single_observation_space = spaces.Box(
            low=native.obs_low, high=native.obs_high, dtype=np.float32
        )
        self.single_action_space = spaces.Box(
            low=-1.0, high=1.0, shape=(native.act_dim,), dtype=np.float32
        )
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.metadata = {
            "autoreset_mode": AutoresetMode.NEXT_STEP,
            "render_modes": [],
            "render_fps": round(1.0 / native.control_dt),
        }
        self._seeded = False

    @property
    def threads(self) -> int:
        """Threads that step the environments."""
        return self._native.threads

    def reset(
        self,
        *,
        seed: int | list[int | None] | tuple[int | None, ...] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Resets all environments (or those of ``options["reset_mask"]``).

        ``seed``: an int (env ``i`` gets ``seed + i``), a list of per-env seeds (``None``
        entries continue their streams), or ``None`` (the streams continue; the first reset of
        an unseeded vector env draws a seed from ``np_random``)."""
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}: only 'reset_mask' is accepted")
        if mask is not None:
            if not isinstance(mask, np.ndarray) or mask.dtype != np.bool_:
                raise TypeError("options['reset_mask'] must be a numpy array of dtype bool")
            if mask.shape != (self.num_envs,):
                raise ValueError(
                    f"options['reset_mask'] must have shape ({self.num_envs},), got {mask.shape}"
                )
            if not mask.any():
                raise ValueError("options['reset_mask'] must contain at least one True value")
            mask = np.ascontiguousarray(mask)
        if isinstance(seed, (list, tuple)):
            return self._reset_each(list(seed), mask)
        seed = check_seed(seed)
        super().reset(seed=seed)
        if seed is None and not self._seeded:
            seed = entropy_seed(self.np_random)
        self._seeded = True
        return self._native.reset(seed, mask)

    def _reset_each(
        self, seeds: list[int | None], mask: np.ndarray | None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Resets env by env with its own seed (``seed=[...]``)."""
        if len(seeds) != self.num_envs:
            raise ValueError(
                f"a list of seeds must have num_envs={self.num_envs} entries, got {len(seeds)}"
            )
        chosen = np.ones(self.num_envs, dtype=np.bool_) if mask is None else mask
        infos: dict[str, Any] = {}
        obs = None
        for i, s in enumerate(seeds):
            if not chosen[i]:
                continue
            s = check_seed(s)
            one = np.zeros(self.num_envs, dtype=np.bool_)
            one[i] = True
            # the native reset gives env i the seed base + i
            base = None if s is None else (s - i) % (2**64)
            obs, info = self._native.reset(base, one)
            infos = _merge(infos, info, i)
        self._seeded = True
        assert obs is not None, "the mask chose at least one env"
        return obs, infos

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Steps all environments with ``actions`` ``[num_envs, act_dim]``: all or nothing, a
        ``ValueError`` (a wrong shape, or naming the first env with a NaN/inf action) leaves
        every environment as it was."""
        a = np.ascontiguousarray(actions, dtype=np.float32)
        if a.shape != self.action_space.shape:
            raise ValueError(
                f"actions have shape {a.shape}, the action space has {self.action_space.shape}"
            )
        return self._native.step(a)



class HalfCarVectorEnv(SuspensionVectorEnv, metaclass=RenamedClass):
    """Deprecated: the old name of :class:`SuspensionVectorEnv` (a ``DeprecationWarning`` when
    built; ``isinstance(venv, HalfCarVectorEnv)`` holds for every ``SuspensionVectorEnv``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        warn_renamed("HalfCarVectorEnv", "SuspensionVectorEnv")
        super().__init__(*args, **kwargs)


def _merge(into: dict[str, Any], info: dict[str, Any], i: int) -> dict[str, Any]:
    """Merges env ``i``'s entries of one batched info dict into another."""
    for key, value in info.items():
        if key.startswith("_"):
            continue
        mask = info[f"_{key}"]
        if not mask[i]:
            continue
        if isinstance(value, dict):
            into[key] = _merge(into.get(key, {}), value, i)
        else:
            if key not in into:
                into[key] = np.zeros_like(value) if value.dtype != object else np.full(value.shape, None, dtype=object)
            into[key][i] = value[i]
        into.setdefault(f"_{key}", np.zeros(len(mask), dtype=np.bool_))[i] = True
    return into
