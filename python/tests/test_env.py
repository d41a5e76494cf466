"""The single env against Gymnasium's contract: check_env, spaces, seeding, types."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hisrl


@pytest.mark.parametrize("env_id", hisrl.env_ids())
def test_check_env_passes_on_a_direct_instance(env_id: str) -> None:
    check_env(hisrl.SuspensionEnv(env_id), skip_render_check=True)


@pytest.mark.parametrize("env_id", hisrl.env_ids())
def test_check_env_passes_through_gym_make(env_id: str) -> None:
    env = gym.make(f"hisrl/{env_id}")
    assert isinstance(env.unwrapped, hisrl.SuspensionEnv)
    check_env(env.unwrapped, skip_render_check=True)


def test_spaces_are_finite_float32_and_actions_unit() -> None:
    env = hisrl.SuspensionEnv("HisClassic-Active-v0")
    obs_space, act_space = env.observation_space, env.action_space
    assert obs_space.dtype == np.float32 and act_space.dtype == np.float32
    assert np.all(np.isfinite(obs_space.low)) and np.all(np.isfinite(obs_space.high))
    assert np.all(act_space.low == -1.0) and np.all(act_space.high == 1.0)
    assert len(env.observation_names) == obs_space.shape[0]


def test_step_returns_python_scalars_and_physical_info() -> None:
    env = hisrl.SuspensionEnv("HisClassic-Active-v0")
    obs, info = env.reset(seed=3)
    assert obs.dtype == np.float32
    obs, reward, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
    assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
    for key in ["acc_w", "roll_acc_w", "travel", "tyre_load", "contact", "corner_pressure", "force"]:
        assert key in info
    assert info["travel"].shape == (2,) and info["corner_pressure"].shape == (4,)


def rollout(env: hisrl.SuspensionEnv, seed: int | None) -> np.ndarray:
    """Observations of 50 zero-action steps after a reset (the first one is equilibrium)."""
    env.reset(seed=seed)
    return np.stack([env.step(np.zeros(2, dtype=np.float32))[0] for _ in range(50)])


def test_same_seed_same_episode_and_none_continues() -> None:
    env = hisrl.SuspensionEnv("Passive-Active-v0")
    a = rollout(env, 11)
    assert np.array_equal(a, rollout(env, 11))
    assert not np.array_equal(a, rollout(env, None)), "no seed: the stream continues"
    assert not np.array_equal(a, rollout(env, 12))


def test_the_episode_ends_truncated_with_its_summary(short: list[str]) -> None:
    env = hisrl.SuspensionEnv("Passive-Active-v0", short)
    env.reset(seed=0)
    for k in range(100):
        _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
    assert truncated and not terminated
    assert info["episode_metrics"]["l"] == 100
    assert "rms_acc_w" in info["episode_metrics"]["metrics"]


def test_overrides_as_strings_mapping_and_keywords_agree() -> None:
    a = hisrl.SuspensionEnv("Passive-Active-v0", ["reward.w_acc=2.0", "road.classes=['D']"])
    b = hisrl.SuspensionEnv("Passive-Active-v0", {"reward.w_acc": 2.0, "road.classes": ["D"]})
    c = hisrl.SuspensionEnv("Passive-Active-v0", reward__w_acc=2.0, road__classes=["D"])
    assert a.config == b.config == c.config
    assert a.config["reward"]["w_acc"] == 2.0 and a.config["road"]["classes"] == ["D"]


def test_the_gymnasium_name_of_an_id_works_wherever_an_id_does() -> None:
    # `hisrl/<Id>` is how Gymnasium's registry (and rl_zoo3, and SB3 scripts) name the envs
    single = hisrl.SuspensionEnv("hisrl/Passive-Active-v0")
    vector = hisrl.SuspensionVectorEnv("hisrl/Passive-Active-v0", 2)
    assert single.env_id == vector.env_id == "Passive-Active-v0"
    a, _ = single.reset(seed=3)
    b, _ = hisrl.SuspensionEnv("Passive-Active-v0").reset(seed=3)
    assert np.array_equal(a, b)
    episodes = hisrl.evaluate("hisrl/Passive-Active-v0", None, 1, overrides=["episode.seconds=0.1"])
    assert episodes[0]["l"] == 20
    vector.close()


def test_observation_history_is_gymnasiums_frame_stack_most_recent_first() -> None:
    # Gymnasium's FrameStackObservation (padding with the reset frame) on the plain env gives
    # the frames oldest first; observation.history gives them most recent first, in one vector
    env_id, k = "HisClassic-Realistic-v0", 2
    stacked = hisrl.SuspensionEnv(env_id, [f"observation.history={k}"])
    framed = gym.wrappers.FrameStackObservation(hisrl.SuspensionEnv(env_id), k + 1, padding_type="reset")
    a, _ = stacked.reset(seed=5)
    b, _ = framed.reset(seed=5)
    for t in range(8):
        np.testing.assert_array_equal(a, np.asarray(b)[::-1].reshape(-1), err_msg=f"step {t}")
        action = np.full(2, 0.5 if t % 2 else -0.4, dtype=np.float32)
        a, *_ = stacked.step(action)
        b, *_ = framed.step(action)
    names = stacked.observation_names
    assert names[len(names) // (k + 1)].startswith("body (t-1): ")
