"""hisrl: the roll-plane half car with a hydraulically interconnected suspension (HIS).

``import hisrl`` registers every environment as ``hisrl/<Id>`` with Gymnasium, so
``gymnasium.make("hisrl/HisClassic-Active-v0")`` gives a :class:`HalfCarEnv` and
``gymnasium.make_vec("hisrl/HisClassic-Active-v0", num_envs=8,
vectorization_mode="vector_entry_point")`` the native :class:`HalfCarVectorEnv`.
"""

from hisrl._native import TEST_SEEDS, VALIDATION_SEEDS, __version__, env_ids
from hisrl.env import HalfCarEnv
from hisrl.evaluate import bootstrap, compare, evaluate, paired_change
from hisrl.policy import Policy
from hisrl.registration import register_envs
from hisrl.vector import HalfCarVectorEnv

__all__ = [
    "HalfCarEnv",
    "HalfCarVectorEnv",
    "Policy",
    "TEST_SEEDS",
    "VALIDATION_SEEDS",
    "__version__",
    "bootstrap",
    "compare",
    "env_ids",
    "evaluate",
    "paired_change",
    "register_envs",
]

register_envs()
