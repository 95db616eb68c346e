"""hiirs: frequency-domain models of hydraulically interconnected regenerative suspensions.

The main entry points are available from the top level (imported on first use)::

    import hiirs
    cfg = hiirs.load_config()                      # the paper's preset, or a TOML file
    car = hiirs.build_system(cfg)
    grid = hiirs.FrequencyGrid.log(0.1, 50.0, 1000)   # Hz; also .w (rad/s) and .s (= jω)
    h = hiirs.frequency_response(car, grid)
    modes = hiirs.modal_analysis(car)
    model = hiirs.build_model(hiirs.load_config("physical_hiirs"))   # chambers' oil, charge, laws
    sim = hiirs.simulate(model, hiirs.RoadInput(dt, elevation), (0.0, 10.0), t)
"""

from __future__ import annotations

import importlib

from hiirs.errors import ArgumentError, ConfigError, HiirsError, ModelError, NetworkError

__version__ = "0.3.0.dev0"

#: top-level name -> module that defines it (imported lazily, so ``import hiirs`` is cheap)
_LAZY = {
    "load_config": "hiirs.config",
    "with_overrides": "hiirs.config",
    "build_system": "hiirs.config",
    "build_model": "hiirs.config",
    "PhysicalModel": "hiirs.system.physical",
    "build_traditional": "hiirs.config",
    "frequency_response": "hiirs.system",
    "FrequencyGrid": "hiirs.numerics.grid",
    "modal_analysis": "hiirs.modal.solver",
    "simulate": "hiirs.simulation.simulate",
    "RoadInput": "hiirs.simulation.simulate",
    "road_response": "hiirs.analysis.random_response",
    "road_mean_power": "hiirs.energy",
    "reproduce": "hiirs.report",
    "load_statespace": "hiirs.export",
}

__all__ = ["ArgumentError", "ConfigError", "HiirsError", "ModelError", "NetworkError", "__version__", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hiirs' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
