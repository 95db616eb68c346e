"""The coupled mechanical–hydraulic system and its frequency response.

:mod:`~hiirs.system.response` is imported on first use of its names (as the top-level
names of :mod:`hiirs` are), so that loading a configuration does not import it.
"""

import importlib

from hiirs.system.coupled import Chamber, CoupledSystem

__all__ = ["Chamber", "CoupledSystem", "FrequencyResponse", "frequency_response"]

#: name -> module that defines it (imported on first use)
_LAZY = {"FrequencyResponse": "hiirs.system.response", "frequency_response": "hiirs.system.response"}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hiirs.system' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
