"""``SuspensionEnv``: one hisrl environment (half car or full car) as a ``gymnasium.Env``;
``HalfCarEnv`` is its deprecated old name."""

from collections.abc import Iterable, Mapping
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from hisrl._native import NativeEnv
from hisrl._renamed import RenamedClass, warn_renamed
from hisrl.overrides import native_id, to_overrides

SEED_LIMIT = 2**64
"""Seeds are unsigned 64-bit integers."""


def check_seed(seed: int | None) -> int | None:
    """``seed`` if it is ``None`` or an integer in ``[0, 2**64)``; ``ValueError`` otherwise."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an int or None, got {type(seed).__name__}")
    if not 0 <= int(seed) < SEED_LIMIT:
        raise ValueError(f"seed must be in [0, 2**64), got {seed}")
    return int(seed)


def entropy_seed(rng: np.random.Generator) -> int:
    """A 64-bit seed drawn from ``rng`` (the Gymnasium env's ``np_random``)."""
    return int(rng.integers(0, SEED_LIMIT, dtype=np.uint64))


class SuspensionEnv(gymnasium.Env):
    """A registered hisrl environment (``hisrl.env_ids()``) with optional overrides.

    Observations are float32 in finite bounds, actions float32 in ``[-1, 1]`` (scaled to
    forces or valve openings inside). ``info`` carries the step's physical signals (weighted
    accelerations, travel, tyre loads, contact, cavitation, chamber pressures, forces) and, at
    an episode's end, ``episode_metrics = {"r", "l", "metrics"}`` (``episode`` is left to
    Gymnasium's ``RecordEpisodeStatistics``).

    Overrides are ``key=value`` strings (``["road.classes=['D']"]``), a mapping, or keyword
    options with ``__`` for the dots (``reward__w_acc=2.0``).
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        env_id: str = "HisClassic-Active-v0",
        overrides: Iterable[str] | Mapping[str, Any] | None = None,
        render_mode: str | None = None,
        **options: Any,
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: hisrl environments do not render")
        self.env_id = native_id(env_id)
        self.overrides = to_overrides(overrides, options)
        self._native = NativeEnv(self.env_id, self.overrides)
        self.observation_space = spaces.Box(
            low=self._native.obs_low,
            high=self._native.obs_high,
            dtype=np.float32,
        )
        self.action_space = spaces.Box(
            low=-1.0, high=1.0, shape=(self._native.act_dim,), dtype=np.float32
        )
        self.observation_names: list[str] = self._native.observation_names
        self.metadata = {"render_modes": [], "render_fps": round(1.0 / self._native.control_dt)}
        self._seeded = False

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts an episode. ``seed`` reseeds the road, speed and manoeuvre streams; without
        one the streams continue (the first reset of an unseeded env draws a seed from
        ``np_random``, as Gymnasium does).

        ``options={"held_out": {"first_seed": S, "episodes": N, "index": k}}`` starts instead
        the k-th of the N held-out roads from seed S, the roads of ``hisrl compare --episodes N
        --seed S`` (test roads: ``hisrl.TEST_SEEDS``), leaving the random streams alone."""
        seed = check_seed(seed)
        options = dict(options or {})
        held_out = options.pop("held_out", None)
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}: only 'held_out' is accepted")
        super().reset(seed=seed)
        if held_out is not None:
            try:
                first, episodes, index = (held_out[k] for k in ("first_seed", "episodes", "index"))
            except (KeyError, TypeError) as e:
                raise ValueError(
                    "options['held_out'] must be a dict with first_seed, episodes and index"
                ) from e
            first_seed = check_seed(first)
            if first_seed is None:
                raise ValueError("options['held_out']['first_seed'] must be an int")
            return self._native.reset_held_out(first_seed, int(episodes), int(index))
        if seed is None and not self._seeded:
            seed = entropy_seed(self.np_random)
        self._seeded = True
        return self._native.reset(seed)

    def step(
        self, action: Any
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One control step; ``ValueError`` for a NaN/inf entry or a wrong shape."""
        a = np.asarray(action, dtype=np.float32)
        if a.shape != self.action_space.shape:
            raise ValueError(
                f"action has shape {a.shape}, the action space has {self.action_space.shape}"
            )
        obs, reward, terminated, truncated, info = self._native.step(np.ascontiguousarray(a))
        return obs, float(reward), bool(terminated), bool(truncated), info

    @property
    def config(self) -> dict[str, Any]:
        """The resolved environment configuration (the preset with the overrides applied)."""
        import json

        return json.loads(self._native.config_json)


class HalfCarEnv(SuspensionEnv, metaclass=RenamedClass):
    """Deprecated: the old name of :class:`SuspensionEnv` (a ``DeprecationWarning`` when
    built; ``isinstance(env, HalfCarEnv)`` holds for every ``SuspensionEnv``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        warn_renamed("HalfCarEnv", "SuspensionEnv")
        super().__init__(*args, **kwargs)
