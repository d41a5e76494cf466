"""The SB3 adapter (skipped without stable-baselines3; `scripts/python-sb3` runs it)."""

from typing import Any

import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")

from stable_baselines3.common.vec_env import VecEnv as Sb3VecEnv  # noqa: E402
from stable_baselines3.common.vec_env import VecMonitor  # noqa: E402

from hisrl.sb3 import VecEnv  # noqa: E402


def short_venv() -> VecEnv:
    """Two `Passive-Active-v0` envs of 10 control steps per episode."""
    return VecEnv("Passive-Active-v0", num_envs=2, overrides=["episode.seconds=0.05"])


def ten_steps(venv: Sb3VecEnv) -> tuple[Any, ...]:
    """The last of ten zero-action steps after a seeded reset: one whole episode."""
    venv.seed(3)
    venv.reset()
    for _ in range(10):
        out = venv.step(np.zeros((2, 2), dtype=np.float32))
    return out


def test_same_step_reset_fills_terminal_observation_and_truncation() -> None:
    obs, rewards, dones, infos = ten_steps(short_venv())
    assert dones.all()
    for info in infos:
        assert info["TimeLimit.truncated"] is True
        assert info["terminal_observation"].shape == obs[0].shape
        assert info["episode_metrics"]["l"] == 10
        assert "episode" not in info, "`episode` is left to SB3's Monitor"


def test_vec_monitor_adds_its_episode_beside_ours() -> None:
    _, _, dones, infos = ten_steps(VecMonitor(short_venv()))
    assert dones.all()
    for info in infos:
        assert info["episode"]["l"] == 10
        # VecMonitor sums the float32 rewards and rounds to 6 places; ours is a float64 sum
        assert info["episode"]["r"] == pytest.approx(info["episode_metrics"]["r"], rel=1e-4, abs=1e-6)
        assert "rms_acc_w" in info["episode_metrics"]["metrics"]
