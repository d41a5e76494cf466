"""Ray RLlib: an env creator for hisrl environments.

``register()`` registers ``"hisrl"`` with Ray Tune; an RLlib config then names it with
``config.environment("hisrl", env_config={"env_id": "Passive-Active-v0", ...})``. Without
``num_envs`` in the env config the creator returns one :class:`hisrl.SuspensionEnv` (RLlib's
env runners vectorise it themselves); with ``num_envs`` it returns the native
:class:`hisrl.SuspensionVectorEnv`. Other entries are environment options (overrides).
See ``python/examples/rllib_ppo.py``. Needs ``ray[rllib]``.
"""

from typing import Any

import gymnasium

from hisrl.env import SuspensionEnv
from hisrl.vector import SuspensionVectorEnv

DEFAULT_ENV_ID = "HisClassic-Active-v0"


def env_creator(config: dict[str, Any] | None = None) -> gymnasium.Env | gymnasium.vector.VectorEnv:
    """A hisrl env from an RLlib env config (an ``EnvContext`` or a plain dict)."""
    options = dict(config or {})
    env_id = options.pop("env_id", DEFAULT_ENV_ID)
    num_envs = options.pop("num_envs", None)
    if num_envs is not None:
        return SuspensionVectorEnv(env_id, int(num_envs), **options)
    return SuspensionEnv(env_id, **options)


def register(name: str = "hisrl") -> str:
    """Registers :func:`env_creator` with Ray Tune under ``name``; returns the name."""
    from ray.tune.registry import register_env

    register_env(name, env_creator)
    return name
