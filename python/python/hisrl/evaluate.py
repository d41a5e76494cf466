"""Evaluation on held-out roads from Python, through the same Rust runner and bootstrap as
``hisrl compare`` and ``hisrl eval``: the same policy on the same roads gets the same means and
the same intervals here as there.

``evaluate`` runs any Python policy (``act(obs[1, d]) -> action``; an SB3 model's
``predict``, a :class:`hisrl.Policy`) over the held-out roads ``first_seed, first_seed + 1,
…`` (classes cycled, speeds spread over the env's range), by default the test roads; with
``act=None`` it runs the env's suspension uncontrolled, and with a controller's name (``"lqg"``,
``"h2"``, ``"skyhook"``, …) that controller. ``paired_change`` gives the change of a metric
against a baseline on the same roads with a paired bootstrap 95 % interval; ``score`` the score
of a policy's episode costs against an optimum's (docs/evaluation.md#the-score); ``bootstrap``
the mean with its interval; ``compare`` the whole report of ``hisrl compare``.
"""

import json
from collections.abc import Callable, Iterable, Mapping
from typing import Any

import numpy as np

from hisrl import _native
from hisrl._native import TEST_SEEDS
from hisrl.overrides import native_id, to_overrides

TEST_FIRST_SEED = TEST_SEEDS[0]
"""The first test road seed (10⁹): roads never used for training or tuning."""


def _seed(name: str, value: int) -> int:
    """``value`` as a road seed (an int in [0, 2⁶⁴)), or ``ValueError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value < 2**64:
        raise ValueError(f"{name} must be an integer in [0, 2**64), got {value!r}")
    return int(value)


def evaluate(
    env_id: str,
    act: Callable[[np.ndarray], Any] | str | None,
    episodes: int = 10,
    first_seed: int = TEST_FIRST_SEED,
    overrides: Iterable[str] | Mapping[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """One summary per held-out episode: ``{"r", "l", "metrics", "terminated_by"}``
    (``metrics`` as in ``hisrl compare``, ``episode_cost`` and the ``cost_*`` terms among them;
    ``terminated_by`` the reason of an early end, or ``None``), with ``act`` called on each
    observation (shape ``[1, obs_dim]``; its action is clipped to [−1, 1]); ``act`` a name runs
    that controller (``"lqg"``, the LQ optimum of the env's reward on its sensors), ``None`` the
    uncontrolled suspension."""
    name = act if isinstance(act, str) else None
    policy = None if isinstance(act, str) else act

    def flat(obs: np.ndarray) -> np.ndarray:
        assert policy is not None
        return np.ascontiguousarray(np.asarray(policy(obs), dtype=np.float32).reshape(-1))

    rows = _native.evaluate(
        native_id(env_id),
        None if policy is None else flat,
        episodes,
        _seed("first_seed", first_seed),
        to_overrides(overrides, {}),
        name,
    )
    return [{"r": r, "l": n, "metrics": m, "terminated_by": why} for r, n, m, why in rows]


def paired_change(
    values: Iterable[float], baseline: Iterable[float], seed: int = TEST_FIRST_SEED
) -> dict[str, float]:
    """Relative change ``Σ values / Σ baseline − 1`` over the same roads (paired by road), with
    its paired bootstrap 95 % interval: ``{"change", "low", "high"}`` (fractions, −0.3 = −30 %).
    ``seed`` is the first road seed of the roads (as every hisrl study seeds its bootstrap)."""
    a, b = [float(v) for v in values], [float(v) for v in baseline]
    if len(a) != len(b) or not a:
        raise ValueError("values and baseline must be non-empty and of the same length")
    if not all(np.isfinite(a + b)):
        raise ValueError("values and baseline must be finite")
    out = _native.paired_change(a, b, _seed("seed", seed))
    if out is None:
        raise ValueError(
            "the baseline sums to 0 on the roads or on a resample of them: a relative change is "
            "undefined"
        )
    change, low, high = out
    return {"change": change, "low": low, "high": high}


def score(
    costs: Iterable[float],
    uncontrolled: Iterable[float],
    reference: Iterable[float],
    seed: int = TEST_FIRST_SEED,
) -> dict[str, float]:
    """The score ``(Σ u − Σ c)/(Σ u − Σ ref)`` of episode costs ``costs`` (``metrics
    ["episode_cost"]`` of :func:`evaluate`) against a reference's (``evaluate(env, "lqg")``) over
    the same roads, both against the uncontrolled suspension's, with its paired bootstrap 95 %
    interval: ``{"score", "low", "high"}`` (1: level with the reference). ``ValueError`` when the
    reference does not lower the cost (the score is then not defined)."""
    c, u, r = ([float(v) for v in x] for x in (costs, uncontrolled, reference))
    if not (len(c) == len(u) == len(r)) or not c:
        raise ValueError("costs, uncontrolled and reference must be non-empty and of one length")
    if not all(np.isfinite(c + u + r)):
        raise ValueError("costs, uncontrolled and reference must be finite")
    out = _native.paired_score(c, u, r, _seed("seed", seed))
    if out is None:
        raise ValueError(
            "the reference does not lower the uncontrolled cost on the roads or on a resample of "
            "them: the score is not defined"
        )
    value, low, high = out
    return {"score": value, "low": low, "high": high}


def bootstrap(values: Iterable[float], seed: int = TEST_FIRST_SEED) -> dict[str, float]:
    """Mean of ``values`` with its 95 % bootstrap interval: ``{"mean", "low", "high"}``."""
    out = _native.bootstrap([float(x) for x in values], _seed("seed", seed))
    if out is None:
        raise ValueError("values must be non-empty and finite")
    mean, low, high = out
    return {"mean": mean, "low": low, "high": high}


def compare(
    env_id: str | None = None,
    policies: Iterable[str] = (),
    baselines: str = "uncontrolled,passive-car,skyhook,groundhook,lqr,h2,lqg",
    episodes: int = 10,
    first_seed: int = TEST_FIRST_SEED,
    overrides: Iterable[str] | Mapping[str, Any] | None = None,
    scenarios: bool = True,
) -> dict[str, Any]:
    """The report of ``hisrl compare`` (the object of its ``compare.json``): ``policies`` are
    policy files or checkpoint directories; with one, the env is the one pinned in it."""
    text = _native.compare(
        None if env_id is None else native_id(env_id),
        to_overrides(overrides, {}),
        baselines,
        [str(p) for p in policies],
        episodes,
        _seed("first_seed", first_seed),
        scenarios,
    )
    report: dict[str, Any] = json.loads(text)
    return report
