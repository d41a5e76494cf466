"""The frozen policy in batch: shapes, bounds, determinism, one row at a time = the batch."""

from pathlib import Path

import numpy as np

import hisrl

SHIPPED = Path(__file__).resolve().parents[2] / "checkpoints" / "ppo-default"


def test_the_shipped_policy_acts_in_batch_within_bounds() -> None:
    policy = hisrl.Policy.load(SHIPPED)
    env = hisrl.SuspensionEnv(policy.env_id, policy.env_overrides)
    assert policy.obs_dim == env.observation_space.shape[0]
    venv = hisrl.SuspensionVectorEnv(policy.env_id, 5, policy.env_overrides)
    obs, _ = venv.reset(seed=0)
    for _ in range(50):
        act = policy.act(obs)
        assert act.shape == (5, policy.act_dim) and act.dtype == np.float32
        assert np.all(np.abs(act) <= 1.0)
        obs, *_ = venv.step(act)
    rows = np.stack([policy.act(o) for o in obs])
    assert np.array_equal(rows, policy.act(obs))
