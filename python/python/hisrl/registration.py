"""Registers every hisrl environment id with Gymnasium as ``hisrl/<Id>``."""

import gymnasium

from hisrl._native import env_ids


def register_envs() -> None:
    """Registers ``hisrl/<Id>`` for every id (entry point and vector entry point); idempotent."""
    for env_id in env_ids():
        name = f"hisrl/{env_id}"
        if name in gymnasium.registry:
            continue
        gymnasium.register(
            id=name,
            entry_point="hisrl.env:SuspensionEnv",
            vector_entry_point="hisrl.vector:SuspensionVectorEnv",
            kwargs={"env_id": env_id},
        )
