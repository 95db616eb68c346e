"""Configuration files: TOML with units, validated into immutable SI values."""

from hiirs.config.loader import (PRESETS, apply_override, build_system, build_traditional,
                                 load_config, parse_config, read_preset, with_overrides)
from hiirs.config.model import (AnalysisSettings, Assumption, Config, CylinderSpec, RoadSettings,
                                TraditionalSuspension)

__all__ = [
    "PRESETS", "AnalysisSettings", "Assumption", "Config", "CylinderSpec", "RoadSettings",
    "TraditionalSuspension", "apply_override", "build_system", "build_traditional",
    "load_config", "parse_config", "read_preset", "with_overrides",
]
