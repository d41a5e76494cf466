"""Evaluation on held-out roads from Python, as ``hisrl compare`` runs it.

``evaluate`` runs any Python policy (``act(obs[1, d]) -> action``; an SB3 model's
``predict``, a :class:`hisrl.Policy`) over the held-out roads ``first_seed, first_seed + 1,
…`` (classes cycled, speeds spread over the env's range), by default the test roads.
``paired_change`` gives the change of a metric against a baseline on the same roads with a
paired bootstrap 95 % interval.
"""

from collections.abc import Callable, Iterable, Mapping
from typing import Any

import numpy as np

from hisrl._native import TEST_SEEDS
from hisrl.env import HalfCarEnv

TEST_FIRST_SEED = TEST_SEEDS[0]
"""The first test road seed (10⁹): roads never used for training or tuning."""


def evaluate(
    env_id: str,
    act: Callable[[np.ndarray], Any],
    episodes: int = 10,
    first_seed: int = TEST_FIRST_SEED,
    overrides: Iterable[str] | Mapping[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """One summary per held-out episode: ``{"r", "l", "metrics"}`` (``metrics`` as in
    ``hisrl compare``), with ``act`` called on each observation (shape ``[1, obs_dim]``)."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    env = HalfCarEnv(env_id, overrides)
    out = []
    for k in range(episodes):
        obs, _ = env.reset(options={"held_out": {"first_seed": first_seed, "episodes": episodes, "index": k}})
        while True:
            action = np.asarray(act(obs[None, :]), dtype=np.float32).reshape(env.action_space.shape)
            obs, _, terminated, truncated, info = env.step(np.clip(action, -1.0, 1.0))
            if terminated or truncated:
                out.append(info["episode_metrics"])
                break
    return out


def paired_change(
    values: Iterable[float], baseline: Iterable[float], resamples: int = 10_000, seed: int = 0
) -> dict[str, float]:
    """Relative change of the mean of ``values`` against ``baseline`` (paired by road), with a
    paired bootstrap 95 % interval: ``{"change", "low", "high"}`` (fractions, −0.3 = −30 %)."""
    a, b = np.asarray(list(values), dtype=float), np.asarray(list(baseline), dtype=float)
    if a.shape != b.shape or a.size == 0:
        raise ValueError("values and baseline must be non-empty and of the same length")
    if not np.all(b > 0):
        raise ValueError("the baseline must be positive on every road for a relative change")
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, a.size, size=(resamples, a.size))
    ratios = a[idx].mean(axis=1) / b[idx].mean(axis=1) - 1.0
    low, high = np.quantile(ratios, [0.025, 0.975])
    return {"change": float(a.mean() / b.mean() - 1.0), "low": float(low), "high": float(high)}
