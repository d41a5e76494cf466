"""Held-out evaluation from Python runs the roads of `hisrl compare`."""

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
        ours = np.mean([e["metrics"][name] for e in episodes])
        theirs = report["controllers"]["policy:ppo-default"][name]["mean"]
        # the same roads, policy and env: equal but for the order of the float sums
        assert ours == pytest.approx(theirs, rel=1e-12), name


def test_a_held_out_reset_leaves_the_random_streams_alone() -> None:
    env = hisrl.HalfCarEnv("Passive-Active-v0")
    env.reset(seed=4)
    env.reset(options={"held_out": {"first_seed": hisrl.TEST_SEEDS[0], "episodes": 3, "index": 1}})
    a, _ = env.reset()
    other = hisrl.HalfCarEnv("Passive-Active-v0")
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
