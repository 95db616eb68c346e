"""Configuration files: TOML with units, validated into immutable SI values.

``build_model`` (:mod:`~hiirs.config.physical`, which needs the time-domain system) is
imported on first use, as the top-level names of :mod:`hiirs` are.
"""

import importlib

from hiirs.config.circuit import leakage_branch_name
from hiirs.config.loader import (PRESETS, apply_override, build_system, build_traditional,
                                 load_config, load_preset, parse_config, read_preset, read_toml,
                                 with_overrides)
from hiirs.config.schema import chamber_ports
from hiirs.config.model import (AnalysisSettings, Assumption, Config, CylinderSpec, RoadSettings,
                                TraditionalSuspension)

__all__ = [
    "PRESETS", "AnalysisSettings", "Assumption", "Config", "CylinderSpec", "RoadSettings",
    "TraditionalSuspension", "apply_override", "build_model", "build_system", "build_traditional",
    "chamber_ports", "leakage_branch_name", "load_config", "load_preset", "parse_config", "read_preset", "read_toml",
    "with_overrides",
]

#: name -> module that defines it (imported on first use)
_LAZY = {"build_model": "hiirs.config.physical"}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hiirs.config' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
