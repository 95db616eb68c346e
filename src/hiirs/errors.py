"""Exception hierarchy of hiirs.

Every error raised for bad input names the offending field, the value that was
given and what was expected, so that a one-line message is enough to fix it.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["HiirsError", "ConfigError", "NetworkError", "ModelError", "ArgumentError", "expect_type", "renamed"]


class HiirsError(Exception):
    """Base class of every error hiirs raises on purpose."""


class ConfigError(HiirsError, ValueError):
    """A configuration value is missing, unknown, of the wrong unit or out of range.

    Parameters
    ----------
    key : str
        Dotted key of the offending field (``"vehicle.sprung_mass"``).
    value : object
        The value that was given (``None`` when missing).
    expected : str
        What would have been accepted.
    """

    def __init__(self, key: str, value: object, expected: str) -> None:
        self.key = key
        self.value = value
        self.expected = expected
        super().__init__(f"{key}: got {value!r}, expected {expected}")

    def __reduce__(self):
        # raised in a worker process, it reaches the caller whole (the default would call
        # ``ConfigError(message)`` there, and a process pool would break on it)
        return type(self), (self.key, self.value, self.expected)


class NetworkError(HiirsError, ValueError):
    """A hydraulic network is ill-formed (dangling or unknown node, bad element)."""


class ModelError(HiirsError, ValueError):
    """Arrays or models of inconsistent shape or content were combined."""


class ArgumentError(HiirsError, TypeError):
    """An argument of the wrong type was passed to a hiirs function (a programming error,
    not bad configuration content): the message names the argument, what was given and
    what was expected."""


def expect_type(value: object, types: type | tuple[type, ...], name: str, expected: str) -> None:
    """An :class:`ArgumentError` naming ``name`` unless ``value`` is an instance of ``types``.

    Parameters
    ----------
    value : object
        The argument as given.
    types : type or tuple of type
    name : str
        The argument's name (``"model"``).
    expected : str
        What would have been accepted, in words (``"a PhysicalModel (hiirs.build_model(cfg))"``).
    """
    if isinstance(value, bool) and bool not in (types if isinstance(types, tuple) else (types,)):
        raise ArgumentError(f"{name}: got {value!r}, expected {expected}")
    if not isinstance(value, types):
        raise ArgumentError(f"{name}: got {type(value).__name__} {_short(value)}, expected {expected}")


#: ``renamed``'s default: the value the error names is kept
_KEPT = object()


@contextmanager
def renamed(key: str, new_key: str, value: object = _KEPT) -> Iterator[None]:
    """Re-raise a :class:`ConfigError` keyed ``key`` under ``new_key``: the name its caller's user wrote
    (a library's ``duration`` is the command's ``--duration``). Errors of other keys pass unchanged.

    Parameters
    ----------
    key : str
        The key the called code raises.
    new_key : str
        The option or entry to name instead.
    value : object, optional
        The value to show instead (default the error's own).
    """
    try:
        yield
    except ConfigError as exc:
        if exc.key != key:
            raise
        raise ConfigError(new_key, exc.value if value is _KEPT else value, exc.expected) from None


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."

