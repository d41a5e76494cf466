"""Bad input raises a Python exception that names the problem; nothing crashes."""

import gymnasium as gym
import numpy as np
import pytest

import hisrl


def test_a_nan_action_is_refused_and_the_state_kept() -> None:
    env = hisrl.SuspensionEnv("Passive-Active-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action\[1\] is not finite"):
        env.step(np.array([0.0, np.nan], dtype=np.float32))
    obs, *_ = env.step(np.zeros(2, dtype=np.float32))
    assert np.all(np.isfinite(obs))


def test_a_wrong_action_shape_is_refused() -> None:
    env = hisrl.SuspensionEnv("Passive-Active-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action has shape"):
        env.step(np.zeros(3, dtype=np.float32))


def test_an_unknown_id_is_named() -> None:
    with pytest.raises(ValueError, match="NoSuchEnv-v0"):
        hisrl.SuspensionEnv("NoSuchEnv-v0")


def test_an_unknown_override_key_is_named() -> None:
    with pytest.raises(ValueError, match="w_nothing"):
        hisrl.SuspensionEnv("Passive-Active-v0", ["reward.w_nothing=1.0"])


def test_an_out_of_range_value_is_named() -> None:
    with pytest.raises(ValueError, match="episode.seconds"):
        hisrl.SuspensionEnv("Passive-Active-v0", ["episode.seconds=-1"])


def test_an_unsupported_option_value_is_named() -> None:
    with pytest.raises(TypeError, match="is not a bool, number, string or list"):
        hisrl.SuspensionEnv("Passive-Active-v0", reward__w_acc=object())


@pytest.mark.parametrize("seed", [-1, 2**64])
def test_a_seed_outside_u64_is_refused(seed: int) -> None:
    env = hisrl.SuspensionEnv("Passive-Active-v0")
    with pytest.raises(ValueError, match=r"seed must be in \[0, 2\*\*64\)"):
        env.reset(seed=seed)


def test_a_step_after_the_end_asks_for_a_reset() -> None:
    env = hisrl.SuspensionEnv("Passive-Active-v0", ["episode.seconds=0.01"])
    env.reset(seed=0)
    env.step(np.zeros(2, dtype=np.float32))
    env.step(np.zeros(2, dtype=np.float32))
    with pytest.raises(ValueError, match="call reset"):
        env.step(np.zeros(2, dtype=np.float32))


def test_vector_env_bad_input_is_named() -> None:
    venv = hisrl.SuspensionVectorEnv("Passive-Active-v0", 3)
    venv.reset(seed=0)
    bad = np.zeros((3, 2), dtype=np.float32)
    bad[2, 0] = np.inf
    with pytest.raises(ValueError, match=r"env 2: action\[0\] is not finite"):
        venv.step(bad)
    with pytest.raises(ValueError, match="actions have shape"):
        venv.step(np.zeros((2, 2), dtype=np.float32))
    with pytest.raises(ValueError, match="reset_mask"):
        venv.reset(options={"reset_mask": np.zeros(3, dtype=np.bool_)})
    with pytest.raises(ValueError, match=r"must have shape \(3,\)"):
        venv.reset(options={"reset_mask": np.ones(2, dtype=np.bool_)})
    with pytest.raises(ValueError, match="num_envs must be an int >= 1"):
        hisrl.SuspensionVectorEnv("Passive-Active-v0", 0)
    with pytest.raises(ValueError, match="unknown reset options"):
        venv.reset(options={"what": 1})


def test_an_unknown_gym_id_is_gymnasiums_error() -> None:
    with pytest.raises(gym.error.Error):
        gym.make("hisrl/NoSuchEnv-v0")


def test_a_missing_or_malformed_policy_file_is_named(tmp_path) -> None:
    with pytest.raises(OSError, match="cannot read policy"):
        hisrl.Policy.load(tmp_path / "missing.json")
    bad = tmp_path / "policy.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="not a valid policy file"):
        hisrl.Policy.load(tmp_path)
