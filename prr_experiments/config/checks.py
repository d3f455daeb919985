"""The words of the config layer's refusals: :class:`ConfigError`, values as the user typed
them, the unknown-key message. Each names the full key, the value and what is allowed
(``robot.side = 0.0 is not allowed: a number in (0, 10] (m)``); the specs that say what is
allowed are in :mod:`prr_experiments.allowed`.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence

from omegaconf import DictConfig, ListConfig, OmegaConf

from prr_experiments import allowed


class ConfigError(ValueError):
    """A config value that is not allowed; the message names key, value and what is allowed."""


def plain(value):
    """A composed config value as plain Python (lists, dicts, scalars)."""
    if isinstance(value, DictConfig | ListConfig):
        return OmegaConf.to_container(value, resolve=True)
    return value


def shown(value) -> str:
    """The value as the user would recognise it in a message."""
    return allowed.shown(plain(value))


def qualified(group: str, error: Exception) -> ConfigError:
    """A friendly object's error (``"<name> = <value> is not allowed..."``) with its group."""
    message = str(error)
    return ConfigError(message if message.startswith(f"{group}.") else f"{group}.{message}")


def unknown_key_message(
    key: str, valid: Sequence[str], where: str, owners: Sequence[str] = ()
) -> str:
    """``controller.Kr is not a key of controller 'as'. Did you mean controller.K_r? ...``;
    ``owners``: the other options that do have the key (then no guess is offered)."""
    group, _, leaf = key.rpartition(".")
    prefix = f"{group}." if group else ""
    if owners:
        return (
            f"{key} is not a key of {where} (it is one of {', '.join(map(repr, owners))}). "
            "Valid keys: " + ", ".join(f"{prefix}{name}" for name in valid)
        )
    close = difflib.get_close_matches(leaf, list(valid), n=1, cutoff=0.5)
    if not close:
        lowered = {name.lower().replace("_", ""): name for name in valid}
        match = lowered.get(leaf.lower().replace("_", ""))
        close = [match] if match else []
    hint = f" Did you mean {prefix}{close[0]}?" if close else ""
    return f"{key} is not a key of {where}.{hint} Valid keys: " + ", ".join(
        f"{prefix}{name}" for name in valid
    )
