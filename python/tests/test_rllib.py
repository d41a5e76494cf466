"""The RLlib env creator (no Ray needed to build envs; `scripts/python-rllib` trains)."""

import hisrl
from hisrl.rllib import env_creator


def test_the_creator_gives_a_single_env_or_the_native_vector_env() -> None:
    single = env_creator({"env_id": "Passive-Active-v0", "reward__w_acc": 2.0})
    assert isinstance(single, hisrl.SuspensionEnv)
    assert single.config["reward"]["w_acc"] == 2.0
    vector = env_creator({"env_id": "Passive-Active-v0", "num_envs": 3})
    assert isinstance(vector, hisrl.SuspensionVectorEnv) and vector.num_envs == 3
    assert isinstance(env_creator(None), hisrl.SuspensionEnv)
