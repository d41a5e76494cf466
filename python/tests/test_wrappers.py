"""Every registered hisrl id, single and native vector, under the Gymnasium wrappers training
scripts stack on an env (CleanRL's chain and more), through several autoresets: the wrappers'
episode statistics come in `info["episode"]`, ours in `info["episode_metrics"]`.

Warnings are errors here (pyproject's `filterwarnings`), so a wrapper's complaint fails too.
"""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.wrappers import vector as vw

import hisrl

IDS = sorted(name for name, spec in gym.registry.items() if spec.namespace == "hisrl")
"""The ids `import hisrl` registered."""

SHORT = ["episode.seconds=0.1", "road.bump_time=0.05"]
"""20 control steps per episode (the bump envs' bump halfway: it must fall inside)."""

EPISODE_STEPS = 20
ENDS = 3
"""Episode ends each (sub-)environment must see."""

TWO = np.float32(2.0)
"""The rescaled action bound, float32 as the action space (a Python float makes Gymnasium's
`RescaleAction` warn of float64 bounds cast to float32, on any float32 env)."""

STEPS = ENDS * (EPISODE_STEPS + 1) + 5
"""Enough for `ENDS` whole episodes (+1: the vector env's autoreset step) and a few more."""


def clip(x: np.ndarray) -> np.ndarray:
    """CleanRL's clip of normalised observations and rewards."""
    return np.clip(x, -10.0, 10.0)


def wrapped(env_id: str, time_limit: int) -> gym.Env:
    """`env_id` in the wrappers of CleanRL's `ppo_continuous_action.py`, with a `TimeLimit`
    and a `RescaleAction` to `[-2, 2]` (inside `ClipAction`, whose action space is unbounded)."""
    env: gym.Env = gym.make(env_id, overrides=SHORT)
    env = gym.wrappers.TimeLimit(env, max_episode_steps=time_limit)
    env = gym.wrappers.FlattenObservation(env)
    env = gym.wrappers.RecordEpisodeStatistics(env)
    env = gym.wrappers.RescaleAction(env, min_action=-TWO, max_action=TWO)
    env = gym.wrappers.ClipAction(env)
    env = gym.wrappers.NormalizeObservation(env)
    env = gym.wrappers.TransformObservation(env, clip, env.observation_space)
    env = gym.wrappers.NormalizeReward(env, gamma=0.99)
    env = gym.wrappers.TransformReward(env, lambda r: float(clip(np.asarray(r))))
    return env


def wrapped_vec(env_id: str, num_envs: int) -> gym.vector.VectorEnv:
    """The native vector env of `env_id` in the vector versions of the same wrappers."""
    venv = gym.make_vec(
        env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", overrides=SHORT
    )
    assert isinstance(venv.unwrapped, hisrl.SuspensionVectorEnv)
    venv = vw.FlattenObservation(venv)
    venv = vw.RecordEpisodeStatistics(venv)
    venv = vw.RescaleAction(venv, min_action=-TWO, max_action=TWO)
    venv = vw.ClipAction(venv)
    venv = vw.NormalizeObservation(venv)
    venv = vw.TransformObservation(venv, clip, venv.observation_space)
    venv = vw.NormalizeReward(venv, gamma=0.99)
    venv = vw.TransformReward(venv, clip)
    return venv


def test_every_id_is_covered() -> None:
    assert IDS == sorted(f"hisrl/{i}" for i in hisrl.env_ids())


@pytest.mark.parametrize("env_id", IDS)
def test_the_wrapped_env_reports_both_episode_summaries(env_id: str) -> None:
    env = wrapped(env_id, time_limit=10 * EPISODE_STEPS)
    env.action_space.seed(0)
    env.reset(seed=0)
    ends = 0
    for _ in range(STEPS):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
        assert np.isfinite(reward)
        if terminated or truncated:
            ends += 1
            stats, ours = info["episode"], info["episode_metrics"]
            assert stats["l"] == ours["l"]
            # the wrapper and the env each sum the same float64 rewards
            assert stats["r"] == pytest.approx(ours["r"], rel=1e-9, abs=1e-12)
            assert "rms_acc_w" in ours["metrics"]
            env.reset()
        else:
            assert "episode" not in info and "episode_metrics" not in info
    assert ends >= ENDS


def test_a_shorter_time_limit_gives_the_wrappers_statistics_without_ours() -> None:
    env = wrapped("hisrl/Passive-Active-v0", time_limit=7)
    env.reset(seed=0)
    for _ in range(7):
        *_, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
    assert truncated and not terminated
    assert info["episode"]["l"] == 7
    assert "episode_metrics" not in info, "the env's own episode did not end"


@pytest.mark.parametrize("env_id", IDS)
def test_the_wrapped_vector_env_reports_both_episode_summaries(env_id: str) -> None:
    n = 3
    venv = wrapped_vec(env_id, n)
    venv.action_space.seed(0)
    venv.reset(seed=0)
    ends = np.zeros(n, dtype=int)
    for _ in range(STEPS):
        obs, rewards, terminated, truncated, infos = venv.step(venv.action_space.sample())
        assert venv.observation_space.contains(obs)
        assert np.isfinite(rewards).all()
        done = terminated | truncated
        ends += done
        if not done.any():
            assert "episode" not in infos and "episode_metrics" not in infos
            continue
        assert np.array_equal(infos["_episode"], done)
        assert np.array_equal(infos["_episode_metrics"], done)
        stats, ours = infos["episode"], infos["episode_metrics"]
        assert np.array_equal(stats["l"][done], ours["l"][done])
        # the wrapper and the env each sum the same float64 rewards
        np.testing.assert_allclose(stats["r"][done], ours["r"][done], rtol=1e-9, atol=1e-12)
        assert ours["metrics"]["_rms_acc_w"][done].all()
    assert (ends >= ENDS).all()
