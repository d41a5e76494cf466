"""hisrl: suspension control of the roll-plane half car and the full car, passive, with anti-roll
bars or a hydraulically interconnected suspension (HIS).

``import hisrl`` registers every environment as ``hisrl/<Id>`` with Gymnasium, so
``gymnasium.make("hisrl/HisClassic-Active-v0")`` gives a :class:`SuspensionEnv` and
``gymnasium.make_vec("hisrl/HisClassic-Active-v0", num_envs=8,
vectorization_mode="vector_entry_point")`` the native :class:`SuspensionVectorEnv`.
``HalfCarEnv`` and ``HalfCarVectorEnv`` are their deprecated old names.
"""

from hisrl._native import TEST_SEEDS, VALIDATION_SEEDS, __version__, env_ids
from hisrl.env import HalfCarEnv, SuspensionEnv
from hisrl.evaluate import bootstrap, compare, evaluate, paired_change, score
from hisrl.policy import Policy
from hisrl.registration import register_envs
from hisrl.vector import HalfCarVectorEnv, SuspensionVectorEnv

__all__ = [
    "HalfCarEnv",
    "HalfCarVectorEnv",
    "Policy",
    "SuspensionEnv",
    "SuspensionVectorEnv",
    "TEST_SEEDS",
    "VALIDATION_SEEDS",
    "__version__",
    "bootstrap",
    "compare",
    "env_ids",
    "evaluate",
    "paired_change",
    "score",
    "register_envs",
]

register_envs()
