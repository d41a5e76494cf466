"""The SB3 adapter (skipped without stable-baselines3; `scripts/python_sb3.sh` runs it)."""

import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")

from hisrl.sb3 import VecEnv  # noqa: E402


def test_same_step_reset_fills_terminal_observation_and_truncation() -> None:
    venv = VecEnv("Passive-Active-v0", num_envs=2, overrides=["episode.seconds=0.05"])
    venv.seed(3)
    venv.reset()
    for k in range(10):
        obs, rewards, dones, infos = venv.step(np.zeros((2, 2), dtype=np.float32))
    assert dones.all()
    for info in infos:
        assert info["TimeLimit.truncated"] is True
        assert info["terminal_observation"].shape == obs[0].shape
        assert info["episode"]["l"] == 10
