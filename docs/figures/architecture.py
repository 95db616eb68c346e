"""Draws docs/figures/architecture.png from the layers that tests/layering.py checks; run from the repository root."""

import sys
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyBboxPatch

sys.path.insert(0, str(Path("tests").resolve()))
from layering import LAYERS  # noqa: E402  (the one list of layers, checked by tests/test_layers.py)

SRC = Path("src/hiirs")
#: what each layer is for, top down as drawn
ROLES = {
    "sweep": "studies and the boundary: design sweeps, fits, the report, the command line",
    "analysis": "analyses on the models: road response, validity, time-domain summaries; statistical linearisation",
    "simulation": "the physical circuit in time: road inputs, the integration, the energy balance",
    "config": "configuration (TOML, units, the model builders), power balance, certified modes, canonical models",
    "system": "the coupled system: B(s), the response H = B⁻¹F, the first-order assembly, the operating point",
    "network": "circuit graph and its reduction, vehicle mechanics, road spectra, comfort, the one output layer",
    "elements": "one class per element type: its declaration, transfer or admittance, singular points, law",
    "laws": "the time-domain laws beneath the elements: protocol, linear law, valves, storage, motor, line",
    "numerics": "numerics that know no car: arrays, small-matrix stacks, the ODE integrator; spectra",
    "hiirs": "errors, the paper's data with provenance, the registry of defaults",
}
COLOURS = ["#eadcf2", "#e3e3f7", "#f6d5d5", "#fbe5c8", "#d5ecd4", "#d8ecec", "#dbe9f6", "#e8e8e8", "#f2f2e0",
           "#e0e0e0"]

fig = Figure(figsize=(10, 0.62 * len(LAYERS) + 0.5))
FigureCanvasAgg(fig)
ax = fig.add_axes((0, 0, 1, 1))
ax.set_xlim(0, 10)
ax.set_ylim(0, len(LAYERS) + 0.5)
ax.axis("off")
for k, parts in enumerate(LAYERS):
    y = k + 0.1
    ax.add_patch(FancyBboxPatch((0.2, y), 9.6, 0.8, boxstyle="round,pad=0.02", fc=COLOURS[k % len(COLOURS)],
                                ec="#555555"))
    names = [p + "/" if (SRC / p).is_dir() else (p + ".py" if p != "hiirs" else "hiirs/__init__.py") for p in parts]
    ax.text(0.35, y + 0.56, f"{k}  " + "  ".join(names),
            fontsize=9.5, weight="bold", va="center", family="monospace")
    ax.text(0.35, y + 0.24, ROLES.get(parts[0], ""), fontsize=8.5, va="center")
ax.text(9.75, len(LAYERS) + 0.2, "each part imports only its own layer or lower ones (deferred imports included); "
        "tests/test_layers.py checks it", fontsize=8, ha="right", style="italic")
fig.savefig("docs/figures/architecture.png", dpi=110)
