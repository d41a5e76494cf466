"""Held-out evaluation from Python runs the roads, the runner and the bootstrap of
`hisrl compare`: the same policy on the same roads gets the same means and intervals."""

import json
from pathlib import Path

import numpy as np
import pytest

import hisrl

SHIPPED = Path(__file__).resolve().parents[2] / "checkpoints" / "ppo-default"


def test_the_shipped_policy_scores_on_test_roads_what_compare_json_says() -> None:
    report = json.loads((SHIPPED / "compare" / "compare.json").read_text())
    assert report["seeds"][0] == hisrl.TEST_SEEDS[0] and report["episodes"] == 10
    policy = hisrl.Policy.load(SHIPPED)
    episodes = hisrl.evaluate(policy.env_id, policy.act, 10, overrides=policy.env_overrides)
    for name in ["rms_acc_w", "rms_roll_acc_w", "max_travel"]:
        values = [e["metrics"][name] for e in episodes]
        theirs = report["controllers"]["policy:ppo-default"][name]
        # the same roads, policy, runner and bootstrap: the same bits
        ours = hisrl.bootstrap(values)
        assert (ours["mean"], [ours["low"], ours["high"]]) == (theirs["mean"], theirs["ci95"]), name


def test_evaluate_and_paired_change_give_compare_s_means_and_intervals() -> None:
    policy = hisrl.Policy.load(SHIPPED)
    report = hisrl.compare(policies=[str(SHIPPED)], baselines="uncontrolled", episodes=3, scenarios=False)
    ours = hisrl.evaluate(policy.env_id, policy.act, 3, overrides=policy.env_overrides)
    base = hisrl.evaluate(policy.env_id, None, 3, overrides=policy.env_overrides)
    for name in ["rms_acc_w", "rms_travel_l", "rms_tyre_dyn"]:
        a = [e["metrics"][name] for e in ours]
        b = [e["metrics"][name] for e in base]
        change = report["change_vs_uncontrolled"]["policy:ppo-default"][name]
        got = hisrl.paired_change(a, b)
        assert [got["change"], [got["low"], got["high"]]] == [change["mean"], change["ci95"]], name
        mean = report["controllers"]["uncontrolled"][name]
        got = hisrl.bootstrap(b)
        assert [got["mean"], [got["low"], got["high"]]] == [mean["mean"], mean["ci95"]], name


def test_a_python_policy_that_raises_raises_from_evaluate() -> None:
    def broken(obs: np.ndarray) -> np.ndarray:
        raise RuntimeError("no policy here")

    with pytest.raises(RuntimeError, match="no policy here"):
        hisrl.evaluate("Passive-Active-v0", broken, 1, overrides=["episode.seconds=0.1"])
    with pytest.raises(ValueError, match="takes 2"):
        hisrl.evaluate("Passive-Active-v0", lambda obs: np.zeros(3), 1, overrides=["episode.seconds=0.1"])
    with pytest.raises(ValueError, match="first_seed"):
        hisrl.evaluate("Passive-Active-v0", None, 1, first_seed=2**63)


def test_a_held_out_reset_leaves_the_random_streams_alone() -> None:
    env = hisrl.SuspensionEnv("Passive-Active-v0")
    env.reset(seed=4)
    env.reset(options={"held_out": {"first_seed": hisrl.TEST_SEEDS[0], "episodes": 3, "index": 1}})
    a, _ = env.reset()
    other = hisrl.SuspensionEnv("Passive-Active-v0")
    other.reset(seed=4)
    b, _ = other.reset()
    assert np.array_equal(a, b)
    with pytest.raises(ValueError, match="index 3 is not below episodes 3"):
        env.reset(options={"held_out": {"first_seed": 0, "episodes": 3, "index": 3}})


def test_paired_change_removes_the_road_to_road_spread() -> None:
    rng = np.random.default_rng(0)
    roads = rng.uniform(0.5, 1.5, size=20)
    change = hisrl.paired_change(0.7 * roads, roads)
    assert change["change"] == pytest.approx(-0.3)
    assert change["low"] == pytest.approx(-0.3) and change["high"] == pytest.approx(-0.3)
    with pytest.raises(ValueError, match="sums to 0"):
        hisrl.paired_change([1.0, 2.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="finite"):
        hisrl.paired_change([1.0, float("nan")], [1.0, 2.0])
    with pytest.raises(ValueError, match="seed must be an integer"):
        hisrl.paired_change([1.0], [1.0], seed=-1)


def test_a_shipped_policy_loads_from_any_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    policy = hisrl.Policy.load("checkpoints/ppo-default")
    assert policy.env_id == "HisClassic-Realistic-v0"


def test_any_policy_gets_the_score_compare_gives() -> None:
    # a Python policy (here: zero force) against the reward's LQ optimum on the env's sensors
    env_id, n = "Passive-Active-v0", 3
    overrides = ["episode.seconds=2.0"]
    zero = hisrl.evaluate(env_id, lambda obs: np.zeros(2, np.float32), n, overrides=overrides)
    uncontrolled = hisrl.evaluate(env_id, None, n, overrides=overrides)
    lqg = hisrl.evaluate(env_id, "lqg", n, overrides=overrides)
    cost = lambda rows: [r["metrics"]["episode_cost"] for r in rows]  # noqa: E731
    assert all(r["metrics"]["episode_cost"] == pytest.approx(-r["r"]) for r in lqg)
    s = hisrl.score(cost(zero), cost(uncontrolled), cost(lqg))
    assert s["score"] == pytest.approx(0.0, abs=1e-12)
    at = hisrl.score(cost(lqg), cost(uncontrolled), cost(lqg))
    assert at["score"] == 1.0 and at["low"] == 1.0
    report = hisrl.compare(env_id, baselines="lqg", episodes=n, overrides=overrides, scenarios=False)
    assert report["score"]["lqg"]["lqg"]["mean"] == 1.0
    assert report["returns"]["lqg"]["mean"] == pytest.approx(np.mean([r["r"] for r in lqg]))
    with pytest.raises(ValueError, match="not defined"):
        hisrl.score(cost(lqg), cost(uncontrolled), cost(uncontrolled))
    with pytest.raises(ValueError, match="controller"):
        hisrl.evaluate(env_id, "no-such-controller", n)
