"""The fixed 2 s run of every preset whose results ``tests/data/presets_2s.json`` stores.

Run as a script to write that file again (``python tests/presets_2s.py``); the test
``tests/test_presets_2s.py`` compares a run with it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from hiirs.analysis.time_summary import summarize
from hiirs.config import PRESETS, build_model, load_config
from hiirs.numerics.ode.methods import COMPILED_METHOD
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.simulate import RoadInput, simulate

STORED = Path(__file__).parent / "data" / "presets_2s.json"
#: presets with the paper's linear circuit (no charge pressure): simulated with the linear laws
LINEAR = ("paper", "full_car_hiirs", "full_car_shared_motor")


def run(name: str) -> dict:
    """Class C at 72 km/h for 2 s (seed 1, 1 ms outputs), ``rtol = atol = 1e-3``, energy on, the
    compiled engine where numba is installed; the summary's numbers and mean pressures after
    0.5 s, the energy balance's relative residual over the same window and the count of
    right-hand-side columns."""
    cfg = load_config(name)
    model = build_model(cfg, linear=name in LINEAR)
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, 20.0, 2.0, 1e-3, 1,
                                     band=cfg.analysis.band)
    sim = simulate(model, RoadInput.from_tracks(tracks), (0.0, 2.0), np.linspace(0.0, 2.0, 2001),
                   method=COMPILED_METHOD, rtol=1e-3, atol=1e-3, energy=True)
    summary = summarize(sim, model.system, discard=0.5, linear=model.linear)
    out = {k: float(v) for k, v in summary.values.items()}
    out.update({f"mean_pressure[{k}]": float(v) for k, v in summary.mean_pressure.items()})
    out["energy_relative_residual"] = float(sim.energy.balance(0.5).relative_residual)
    out["n_rhs"] = int(sim.n_rhs)
    return out


if __name__ == "__main__":
    STORED.write_text(json.dumps({name: run(name) for name in PRESETS}, indent=1, sort_keys=True) + "\n")
    sys.exit(0)
