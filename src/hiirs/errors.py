"""Exception hierarchy of hiirs.

Every error raised for bad input names the offending field, the value that was
given and what was expected, so that a one-line message is enough to fix it.
"""

from __future__ import annotations

__all__ = ["HiirsError", "ConfigError", "NetworkError", "ModelError", "ArgumentError"]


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
