"""The native vector env against Gymnasium's SyncVectorEnv of single envs, bit for bit."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import hisrl

STEPS = 600
"""Six episodes of 100 steps each: autoresets included."""


def actions(rng: np.random.Generator, n: int, a: int) -> np.ndarray:
    return rng.uniform(-1.2, 1.2, size=(n, a)).astype(np.float32)


def assert_infos_equal(a: dict, b: dict, where: str) -> None:
    assert sorted(a) == sorted(b), where
    for key in a:
        if isinstance(a[key], dict):
            assert_infos_equal(a[key], b[key], f"{where}.{key}")
        else:
            assert a[key].dtype == b[key].dtype, f"{where}.{key}"
            assert np.array_equal(a[key], b[key]), f"{where}.{key}"


def test_make_vec_gives_the_native_vector_env() -> None:
    venv = gym.make_vec(
        "hisrl/Passive-Active-v0", num_envs=4, vectorization_mode="vector_entry_point"
    )
    assert isinstance(venv.unwrapped, hisrl.SuspensionVectorEnv)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert venv.observation_space.shape == (4, venv.single_observation_space.shape[0])


@pytest.mark.parametrize("env_id", ["HisClassic-Active-v0", "Passive-Active-v0"])
def test_it_matches_sync_vector_env_bit_for_bit_with_autoresets(env_id: str, short) -> None:
    n = 3
    native = hisrl.SuspensionVectorEnv(env_id, n, short, threads=2)
    sync = SyncVectorEnv([lambda: hisrl.SuspensionEnv(env_id, short) for _ in range(n)])
    assert sync.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    o1, i1 = native.reset(seed=42)
    o2, i2 = sync.reset(seed=42)
    assert np.array_equal(o1, o2)
    assert_infos_equal(i1, i2, "reset")
    rng = np.random.default_rng(0)
    ends = 0
    for k in range(STEPS):
        a = actions(rng, n, native.single_action_space.shape[0])
        r1 = native.step(a)
        r2 = sync.step(a)
        for x, y, name in zip(r1[:4], r2[:4], ["obs", "reward", "terminated", "truncated"]):
            assert x.dtype == y.dtype, f"step {k} {name}"
            assert np.array_equal(x, y), f"step {k} {name}"
        assert_infos_equal(r1[4], r2[4], f"step {k}")
        ends += int(np.sum(r1[2] | r1[3]))
    assert ends >= 3 * 5, "episodes ended and were reset along the way"


def test_next_step_autoreset_ignores_the_action_and_pays_zero(short) -> None:
    venv = hisrl.SuspensionVectorEnv("Passive-Active-v0", 2, short)
    venv.reset(seed=1)
    zero = np.zeros((2, 2), dtype=np.float32)
    for _ in range(100):
        _, _, terminated, truncated, infos = venv.step(zero)
    assert truncated.all() and not terminated.any()
    assert infos["_episode_metrics"].all()
    obs_a, rew, terminated, truncated, _ = venv.step(np.ones((2, 2), dtype=np.float32))
    assert np.array_equal(rew, np.zeros(2)) and not (terminated | truncated).any()
    # the same reset with another (ignored) action gives the same first observation
    other = hisrl.SuspensionVectorEnv("Passive-Active-v0", 2, short)
    other.reset(seed=1)
    for _ in range(100):
        other.step(zero)
    obs_b, *_ = other.step(-np.ones((2, 2), dtype=np.float32))
    assert np.array_equal(obs_a, obs_b)


def test_reset_mask_resets_only_the_masked_envs() -> None:
    venv = hisrl.SuspensionVectorEnv("Passive-Active-v0", 3)
    venv.reset(seed=5)
    obs, *_ = venv.step(np.full((3, 2), 0.5, dtype=np.float32))
    mask = np.array([False, True, False])
    new, infos = venv.reset(options={"reset_mask": mask})
    assert np.array_equal(new[0], obs[0]) and np.array_equal(new[2], obs[2])
    assert not np.array_equal(new[1], obs[1])
    assert list(infos["_acc_w"]) == [False, True, False]


def test_results_do_not_depend_on_the_thread_count(short) -> None:
    runs = []
    for threads in [1, 2]:
        venv = hisrl.SuspensionVectorEnv("HisClassic-Active-v0", 4, short, threads=threads)
        obs, _ = venv.reset(seed=9)
        rng = np.random.default_rng(1)
        for _ in range(150):
            obs, *_ = venv.step(actions(rng, 4, 2))
        runs.append(obs)
    assert np.array_equal(runs[0], runs[1])


def test_a_list_of_seeds_seeds_each_env() -> None:
    venv = hisrl.SuspensionVectorEnv("Passive-Active-v0", 2)
    by_list, _ = venv.reset(seed=[7, 3])
    single = [hisrl.SuspensionEnv("Passive-Active-v0").reset(seed=s)[0] for s in (7, 3)]
    assert np.array_equal(by_list, np.stack(single))


@pytest.mark.parametrize("threads", [1, 2])
def test_a_rejected_batch_steps_no_env(threads: int) -> None:
    def make() -> hisrl.SuspensionVectorEnv:
        venv = hisrl.SuspensionVectorEnv("HisPaper-Active-v0", 4, threads=threads)
        venv.reset(seed=5)
        return venv

    tried, clean = make(), make()
    actions = np.linspace(-0.8, 0.8, 8, dtype=np.float32).reshape(4, 2)
    before = [np.copy(x) for x in tried.step(actions)[:4]]
    clean.step(actions)
    bad = actions.copy()
    # the last env's: on either thread count an env before it shares its block
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="env 3"):
        tried.step(bad)
    # no env advanced: the next step is the one of a batch that never saw the rejected one
    after = tried.step(-actions)
    again = clean.step(-actions)
    for a, b in zip(after[:4], again[:4]):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(after[0], before[0]), "the valid step moved the envs"


def test_the_old_names_warn_and_still_hold_as_types() -> None:
    with pytest.warns(DeprecationWarning, match="SuspensionEnv"):
        old = hisrl.HalfCarEnv("Passive-Active-v0")
    with pytest.warns(DeprecationWarning, match="SuspensionVectorEnv"):
        old_vec = hisrl.HalfCarVectorEnv("Passive-Active-v0", 2)
    assert isinstance(old, hisrl.SuspensionEnv) and isinstance(old_vec, hisrl.SuspensionVectorEnv)
    new = hisrl.SuspensionEnv("Passive-Active-v0")
    assert isinstance(new, hisrl.HalfCarEnv) and issubclass(hisrl.SuspensionEnv, hisrl.HalfCarEnv)
    assert isinstance(hisrl.SuspensionVectorEnv("Passive-Active-v0", 2), hisrl.HalfCarVectorEnv)
    np.testing.assert_array_equal(old.reset(seed=3)[0], new.reset(seed=3)[0])
