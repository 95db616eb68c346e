"""Configuration files: TOML with units, validated into immutable SI values."""

from hiirs.config.circuit import leakage_branch_name
from hiirs.config.loader import (PRESETS, apply_override, build_system, build_traditional,
                                 load_config, load_preset, parse_config, read_preset, read_toml,
                                 with_overrides)
from hiirs.config.schema import chamber_ports
from hiirs.config.physical import build_model
from hiirs.config.model import (AnalysisSettings, Assumption, Config, CylinderSpec, RoadSettings,
                                TraditionalSuspension)

__all__ = [
    "PRESETS", "AnalysisSettings", "Assumption", "Config", "CylinderSpec", "RoadSettings",
    "TraditionalSuspension", "apply_override", "build_model", "build_system", "build_traditional",
    "chamber_ports", "leakage_branch_name", "load_config", "load_preset", "parse_config", "read_preset", "read_toml",
    "with_overrides",
]
