"""Batched (Gymnasium vector) infos back to one dict per environment."""

from typing import Any

import numpy as np


def unbatch(infos: dict[str, Any], num_envs: int) -> list[dict[str, Any]]:
    """One info dict per environment from a batched one (keys whose ``_key`` mask is set)."""
    out: list[dict[str, Any]] = [{} for _ in range(num_envs)]
    for key, value in infos.items():
        if key.startswith("_"):
            continue
        mask = infos[f"_{key}"]
        if isinstance(value, dict):
            inner = unbatch(value, num_envs)
            for i in np.flatnonzero(mask):
                out[i][key] = inner[i]
            continue
        for i in np.flatnonzero(mask):
            v = value[i]
            out[i][key] = v.item() if isinstance(v, np.generic) else v
    return out
