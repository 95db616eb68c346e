"""The three levers against harshness on the physical HIIRS: the numbers of docs/levers.md.

Use: python examples/levers_demo.py [duration_s]

For the preset ``physical_hiirs`` and the same circuit with each lever of
``examples/levers.toml`` added on its own (a bypass orifice from each rectifier AC node to
the low-pressure side, a relief valve from each AC node to the low-pressure side, a hose
compliance at each AC node), it prints

* from a simulation on ISO 8608 class C at 72 km/h (the charged model from its static
  operating point, seed 7, 1 ms output, ``rtol = atol = 1e-6``): the RMS heave (body)
  acceleration, the largest chamber pressure, the mean electrical power and the energy
  balance's relative residual;
* from the statistical linearisation's mean circuit: each rectifier leg's trapped oil
  compliance ``C`` and the closed-chamber stiffness ``A²/C`` of the chamber it holds.

Nothing is written.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from hiirs.config import build_model
from hiirs.config.loader import load_config, parse_config
from hiirs.config.tree import read_preset, read_toml
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.simulate import RoadInput, simulate
from hiirs.statlin.mean import mean_circuit

HERE = Path(__file__).resolve().parent
LEVERS = ("bypass", "relief", "hose")


def variant(lever: str | None):
    """``physical_hiirs`` with the elements of one lever of examples/levers.toml (None: the preset)."""
    tree = read_preset("physical_hiirs")
    if lever is None:
        return parse_config(tree, source="physical_hiirs")
    full = read_toml(HERE / "levers.toml", "--config")
    for name, table in full["components"].items():
        tree["components"].setdefault(name, table)
    preset_elements = {e["name"] for e in tree["circuit"]["elements"]}
    tree["circuit"]["elements"] += [e for e in full["circuit"]["elements"]
                                    if e["name"] not in preset_elements and e["component"] == lever]
    return parse_config(tree, source=f"physical_hiirs + {lever}")


def run(cfg, duration: float) -> dict:
    model = build_model(cfg)
    dt = 1e-3
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, 20.0, max(duration, 2.0), dt, 7,
                                     band=(0.5, 50.0))
    t = np.linspace(0.0, duration, int(round(duration / dt)) + 1)
    sim = simulate(model, RoadInput.from_tracks(tracks), (0.0, duration), t, rtol=1e-6, atol=1e-6, energy=True,
                   method="RadauIIA-numba")
    ports = [sim.node_names.index(p) for p in model.system.network.ports]
    circuit = mean_circuit(model)
    area = {ch.node: ch.area for ch in model.system.chambers}
    stiff = [area[held[0]] ** 2 / c for held, c in zip(circuit.leg_ports, circuit.trapped) if held]
    return {"rms_heave": float(np.sqrt(np.mean(sim.acceleration[:, sim.dof_names.index("y_b")] ** 2))),
            "max_chamber": float(sim.node_pressure[:, ports].max()),
            "power": float(sim.electrical_power.sum(axis=1).mean()),
            "residual": sim.energy.balance().relative_residual, "engine": sim.engine,
            "trapped": [float(c) for c in circuit.trapped], "stiffness": stiff}


def main(duration: float = 1.0) -> None:
    load_config(HERE / "levers.toml")                   # the example itself parses
    for lever in (None, *LEVERS):
        r = run(variant(lever), duration)
        print(f"{lever or 'preset':8s} rms heave {r['rms_heave']:.4f} m/s^2, max chamber "
              f"{r['max_chamber'] / 1e6:.4f} MPa, power {r['power']:.2f} W, residual {r['residual']:.1e}, "
              f"{r['engine']}; legs' trapped C {np.round(np.array(r['trapped']) * 1e13, 3)} e-13 m^3/Pa, "
              f"closed-chamber stiffness {np.round(np.array(r['stiffness']) / 1e6, 2)} MN/m")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 1.0)
