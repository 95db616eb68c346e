"""Time series and PNG traces of a simulation, prepared in memory and written at the end.

:func:`time_series_columns` lists every column of the time-series table (catalogue
names where the catalogue has one: ``heave_acc``, ``roll_acc``, ``pitch_acc``,
``travel[<strut>]``, ``pressure[<node>]``, ``flow[<branch>]``; then ``road[<wheel>]``,
``displacement[<dof>]``, ``acceleration[<dof>]``, ``flow[<shunt>]``,
``motor_speed[<motor>]`` and ``electrical_power[<motor>]``, which it does not name).
:func:`csv_text` formats them as hiirs writes every CSV (provenance comments,
``name [unit]`` headers); :func:`trace_figures` renders the PNG traces (body
accelerations, chamber and accumulator pressures, motor speed, electrical power) to bytes;
:func:`write_outputs` writes the prepared files into temporary files and renames them all
at the end, the summary last, so an interrupted command leaves the folder as it was.
"""

from __future__ import annotations

import io
import os
from collections.abc import Mapping, Sequence
from contextlib import ExitStack
from pathlib import Path

import numpy as np

from hiirs.elements import element_type
from hiirs.output import atomic_open, column, current

__all__ = ["time_series_columns", "csv_text", "parquet_frame", "parquet_bytes", "trace_figures", "write_outputs",
           "ROTATION_ROLES", "ROLE_QUANTITY"]

#: body roles whose coordinate is an angle (rad)
ROTATION_ROLES = ("roll", "pitch")
#: catalogue quantity of each body role's acceleration
ROLE_QUANTITY = {"heave": "heave_acc", "roll": "roll_acc", "pitch": "pitch_acc"}


def _dof_units(mech) -> list[str]:
    rot = {mech.dof_names[k] for role in ROTATION_ROLES if mech.has_role(role) for k in mech.role_indices(role)}
    return ["rad" if d in rot else "m" for d in mech.dof_names]


def time_series_columns(sim, system, road=None) -> list[tuple[str, str, np.ndarray]]:
    """Every column of the time-series table: name, unit, ``(nt,)`` values.

    Parameters
    ----------
    sim : Simulation
    system : CoupledSystem
        The system simulated.
    road : callable, optional
        The road input (``road(t) -> [ξ, ξ̇]``), for the ``road[<wheel>]`` columns.

    Returns
    -------
    list of (str, str, numpy.ndarray)
    """
    mech = system.mechanics
    cols: list[tuple[str, str, np.ndarray]] = [("t", "s", sim.t)]
    for role, name in ROLE_QUANTITY.items():
        if mech.has_role(role):
            cols.append((name, "rad/s^2" if role in ROTATION_ROLES else "m/s^2",
                         sim.acceleration[:, mech.role_index(role)]))
    if road is not None:
        xi = np.asarray(road(sim.t))[:len(mech.road_names)]
        cols += [(f"road[{w}]", "m", xi[k]) for k, w in enumerate(mech.road_names)]
    for cyl in mech.cylinders:
        cols.append((f"travel[{cyl.name}]", "m", sim.displacement @ np.asarray(cyl.kinematics)))
    units = _dof_units(mech)
    cols += [(f"displacement[{d}]", u, sim.displacement[:, k]) for k, (d, u) in enumerate(zip(mech.dof_names, units))]
    cols += [(f"acceleration[{d}]", f"{u}/s^2", sim.acceleration[:, k])
             for k, (d, u) in enumerate(zip(mech.dof_names, units))]
    cols += [(f"pressure[{n}]", "Pa", sim.node_pressure[:, k]) for k, n in enumerate(sim.node_names)]
    cols += [(f"flow[{b}]", "m^3/s", sim.branch_flow[:, k]) for k, b in enumerate(sim.branch_names)]
    cols += [(f"flow[{s}]", "m^3/s", sim.shunt_flow[:, k]) for k, s in enumerate(sim.shunt_names)]
    cols += [(f"motor_speed[{m}]", "rad/s", sim.motor_speed[:, k]) for k, m in enumerate(sim.motor_names)]
    cols += [(f"electrical_power[{m}]", "W", sim.electrical_power[:, k]) for k, m in enumerate(sim.motor_names)]
    return cols


def csv_text(columns: Sequence[tuple[str, str, np.ndarray]]) -> str:
    """The columns as CSV text: provenance comments, ``name [unit]`` headers, one row per sample.

    Parameters
    ----------
    columns : sequence of (str, str, array_like)

    Returns
    -------
    str
    """
    buf = io.StringIO()
    prov = current()
    if prov is not None:
        buf.write(prov.csv_comment())
    buf.write(",".join(column(n, u) for n, u, _ in columns) + "\n")
    data = np.column_stack([np.asarray(v, dtype=np.float64) for _, _, v in columns])
    np.savetxt(buf, data, fmt="%.12g", delimiter=",")
    return buf.getvalue()


def parquet_frame(columns: Sequence[tuple[str, str, np.ndarray]]):
    """The columns as a :class:`pyarrow.Table` (float64) and the unit of each column.

    Built from the arrays directly: no pandas import in a command's run.

    Parameters
    ----------
    columns : sequence of (str, str, array_like)

    Returns
    -------
    table : pyarrow.Table
    units : dict
    """
    from hiirs.output.frames import require

    pa = require("pyarrow", "the Parquet time series")
    # from the arrays' buffers (pa.array would import pandas to ask whether they are pandas objects)
    arrays = [np.ascontiguousarray(v, dtype=np.float64) for _, _, v in columns]
    table = pa.table({n: pa.Array.from_buffers(pa.float64(), a.size, [None, pa.py_buffer(a)])
                      for (n, _, _), a in zip(columns, arrays)})
    return table, {n: u for n, u, _ in columns}


def _chamber_and_accumulator_nodes(system) -> list[tuple[str, str]]:
    nodes = [(c.node, f"chamber {c.node}") for c in system.chambers]
    for sh in system.network.shunts:
        if element_type(sh.element).gas_storage:
            nodes.append((sh.node, f"accumulator {sh.name} ({sh.node})"))
    return nodes


def trace_figures(sim, system, title: str = "", absolute: bool = False) -> dict[str, bytes]:
    """PNG traces as bytes: body accelerations, chamber and accumulator pressures, motors.

    Parameters
    ----------
    sim : Simulation
    system : CoupledSystem
    title : str
        Above each figure.
    absolute : bool
        Whether the pressures are absolute (nonlinear laws) or deviations (linear).

    Returns
    -------
    dict
        File name -> PNG bytes: ``acceleration.png``, ``pressure.png``,
        ``motor_speed.png``, ``electrical_power.png`` (the last two when the circuit
        has motors).
    """
    from hiirs.output.plotting import figure_png, subplots

    mech = system.mechanics
    roles = [r for r in ROLE_QUANTITY if mech.has_role(r)]
    out = {}
    fig, axes = subplots(len(roles), 1, figsize=(8, 2.2 * len(roles) + 0.6), sharex=True, squeeze=False)
    for ax, role in zip(axes[:, 0], roles):
        ax.plot(sim.t, sim.acceleration[:, mech.role_index(role)], lw=0.7)
        ax.set_ylabel(f"{ROLE_QUANTITY[role]} [{'rad/s²' if role in ROTATION_ROLES else 'm/s²'}]")
        ax.grid(True, alpha=0.3)
    _finish(fig, axes[-1, 0], axes[0, 0], title or "body accelerations")
    out["acceleration.png"] = figure_png(fig)
    fig, axes = subplots(1, 1, figsize=(9.5, 3.6), squeeze=False)
    ax = axes[0, 0]
    for node, label in _chamber_and_accumulator_nodes(system):
        ax.plot(sim.t, 1e-6 * sim.node_pressure[:, system.network.node_index(node)], lw=0.7, label=label)
    ax.set_ylabel("pressure [MPa]" if absolute else "pressure deviation [MPa]")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax.grid(True, alpha=0.3)
    _finish(fig, ax, ax, title or "chamber and accumulator pressures")
    out["pressure.png"] = figure_png(fig)
    for fname, data, label in (("motor_speed.png", sim.motor_speed, "motor speed [rad/s]"),
                               ("electrical_power.png", sim.electrical_power, "electrical power [W]")):
        if not sim.motor_names:
            continue
        fig, axes = subplots(1, 1, figsize=(9, 3.2), squeeze=False)
        ax = axes[0, 0]
        for k, m in enumerate(sim.motor_names):
            ax.plot(sim.t, data[:, k], lw=0.7, label=m)
        ax.set_ylabel(label)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        ax.grid(True, alpha=0.3)
        _finish(fig, ax, ax, title or label.split(" [")[0])
        out[fname] = figure_png(fig)
    return out


def _finish(fig, bottom, top, title: str) -> None:
    bottom.set_xlabel("time [s]")
    top.set_title(title, fontsize=10)
    fig.tight_layout()


def parquet_bytes(frame, units: Mapping[str, str]) -> bytes:
    """A table as Parquet bytes with the metadata of :func:`hiirs.output.frames.write_parquet`.

    Parameters
    ----------
    frame : pyarrow.Table
        The table (:func:`parquet_frame`).
    units : mapping
        Column -> unit (``hiirs-units``); the current provenance goes to ``hiirs-provenance``.

    Returns
    -------
    bytes
    """
    import json

    from hiirs.output.frames import require

    pa = require("pyarrow", "the Parquet time series")
    import pyarrow.parquet as pq

    tbl = frame
    meta = dict(tbl.schema.metadata or {})
    meta[b"hiirs-units"] = json.dumps(dict(units), sort_keys=True).encode("utf-8")
    prov = current()
    if prov is not None:
        meta[b"hiirs-provenance"] = json.dumps(prov.to_dict(), sort_keys=True).encode("utf-8")
    buf = io.BytesIO()
    pq.write_table(tbl.replace_schema_metadata(meta), buf)
    return buf.getvalue()


def write_outputs(out_dir: str | os.PathLike, files: Mapping[str, str | bytes], key: str = "--out") -> list[str]:
    """Write prepared files into a folder: all complete in temporary files, then renamed together.

    Each file goes through :func:`hiirs.output.atomic_open`; every temporary file is
    written before the first is renamed into place, so an interrupt while writing leaves
    the folder as it was (no temporary file, no new file). The renames run in reverse
    order of ``files``: put the summary first, it is renamed last.

    Parameters
    ----------
    out_dir : str or path-like
    files : mapping
        File name -> UTF-8 text or bytes (a PNG gets the current provenance).
    key : str
        The option that named the folder.

    Returns
    -------
    list of str
        The paths written.
    """
    from hiirs.output.provenance import png_with_provenance

    root = Path(out_dir)
    prov = current()
    with ExitStack() as stack:
        for name, data in files.items():
            binary = isinstance(data, bytes)
            f = stack.enter_context(atomic_open(root / name, "wb" if binary else "w", key=key))
            f.write(png_with_provenance(data, prov) if binary and prov is not None else data)
    return [str(root / name) for name in files]
