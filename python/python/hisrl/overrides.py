"""Environment ids and options as the Rust side takes them: the registered id (also given as
its Gymnasium name ``hisrl/<Id>``) and ``key=value`` overrides (TOML values)."""

from collections.abc import Iterable, Mapping
from typing import Any


NAMESPACE = "hisrl/"
"""The Gymnasium namespace every hisrl id is registered under."""


def native_id(env_id: str) -> str:
    """The registered id of ``env_id``, which may be given as its Gymnasium name
    (``hisrl/HisClassic-Active-v0`` → ``HisClassic-Active-v0``)."""
    return env_id[len(NAMESPACE) :] if env_id.startswith(NAMESPACE) else env_id


def toml_value(value: Any) -> str:
    """The TOML literal of a Python value: bool, int, float, str or a list of them."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value) if isinstance(value, int) else repr(float(value))
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        return f'"{escaped}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(
        f"option value {value!r} of type {type(value).__name__} is not a bool, number, "
        "string or list of them"
    )


def to_overrides(
    overrides: Iterable[str] | Mapping[str, Any] | None, options: Mapping[str, Any]
) -> list[str]:
    """``key=value`` strings from ``overrides`` (strings, or a mapping) and keyword options.

    A keyword option spells the dots of a key as double underscores:
    ``reward__w_acc=2.0`` is ``reward.w_acc=2.0``.
    """
    out: list[str] = []
    if isinstance(overrides, Mapping):
        out += [f"{k}={toml_value(v)}" for k, v in overrides.items()]
    elif overrides is not None:
        if isinstance(overrides, str):
            raise TypeError("overrides must be a list of 'key=value' strings, not one string")
        out += [str(o) for o in overrides]
    out += [f"{k.replace('__', '.')}={toml_value(v)}" for k, v in options.items()]
    return out
