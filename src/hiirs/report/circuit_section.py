"""The report section that shows the configured circuit: its schematic, drawn from the
configuration (:func:`hiirs.export.circuit.draw_circuit`), shared by the reproduction and
the design report."""

from __future__ import annotations

from hiirs.config import Config
from hiirs.elements import element_type
from hiirs.export.circuit import draw_circuit
from hiirs.output.plotting import figure_png
from hiirs.report.document import Figure, Section

__all__ = ["circuit_section"]


def circuit_section(cfg: Config, ctx: dict) -> Section:
    """The schematic of ``cfg``'s hydraulic circuit and strut layout, with what it holds.

    Parameters
    ----------
    cfg : Config
    ctx : dict
        The report's shared context (unused: the schematic needs only the configuration).

    Returns
    -------
    Section
    """
    net = cfg.network
    kinds: dict[str, int] = {}
    for el in [b.element for b in net.branches] + [s.element for s in net.shunts]:
        name = element_type(el).name
        kinds[name] = kinds.get(name, 0) + 1
    held = ", ".join(f"{n} × {k}" for k, n in sorted(kinds.items()))
    text = (f"The circuit as configured: {len(net.branches)} branches and {len(net.shunts)} shunts "
            f"({held}) between the cylinders' chamber ports, drawn in the style of ISO 1219-1 with "
            "every node and element named, and the strut layout in plan view. `hiirs circuit` writes "
            "the same schematic as SVG or PNG (`docs/circuit.md`).")
    fig = Figure("circuit", "Hydraulic circuit", figure_png(draw_circuit(cfg)),
                 "Check valves are drawn along their free flow; names as in the configuration.")
    return Section("circuit", "Hydraulic circuit", text, (), (fig,),
                   {"branches": len(net.branches), "shunts": len(net.shunts)})
