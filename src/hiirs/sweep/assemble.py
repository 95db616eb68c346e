"""The work folder of a sweep and the assembly of its output CSV with Pareto flags.

Finished chunks live in ``<output>.parts/chunk-NNNNNN.csv`` next to a ``manifest.json``
(the sweep's fingerprint). When every chunk is there, the output is assembled in design
order (streamed through a temporary file and a rename) and the Pareto flags appended.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from types import MappingProxyType

import numpy as np

from hiirs.errors import ConfigError, HiirsError
from hiirs.output import atomic_open, atomic_write_text, column, current, split_column
from hiirs.sweep.pareto import pareto_mask, plot_fronts
from hiirs.sweep.spec import SweepSpec

__all__ = ["PARETO_COMFORT", "PARETO_ROLL", "parts_folder", "chunk_path", "prepare_parts", "read_csv",
           "read_frame", "column_unit", "assemble"]

PARETO_COMFORT = "pareto_comfort_power"
PARETO_ROLL = "pareto_roll_bounce"


def parts_folder(out: str | os.PathLike) -> Path:
    """The work folder of an output file: ``<output>.parts``.

    Parameters
    ----------
    out : path-like

    Returns
    -------
    pathlib.Path
    """
    return Path(str(out) + ".parts")


def chunk_path(parts: Path, k: int) -> Path:
    """The file of chunk ``k`` in a work folder.

    Parameters
    ----------
    parts : pathlib.Path
    k : int

    Returns
    -------
    pathlib.Path
    """
    return parts / f"chunk-{k:06d}.csv"


def prepare_parts(parts: Path, manifest: dict, resume: bool) -> None:
    """Create (or, resuming, check) the work folder of a sweep.

    Parameters
    ----------
    parts : pathlib.Path
    manifest : dict
        What identifies the sweep (fingerprint, size, columns).
    resume : bool
        Keep the finished chunks of the same sweep; refuse another sweep's folder.
    """
    mpath = parts / "manifest.json"
    if resume and mpath.exists():
        try:
            old = json.loads(mpath.read_text("utf-8"))
        except (OSError, ValueError):
            old = None
        if old != manifest:
            raise ConfigError("--resume", str(parts),
                              "a work folder of this same sweep (its specification or configuration "
                              "changed); run without --resume to start over")
        return
    if parts.exists():
        for p in parts.glob("chunk-*.csv"):
            p.unlink()
    parts.mkdir(parents=True, exist_ok=True)
    atomic_write_text(mpath, json.dumps(manifest, indent=1, sort_keys=True) + "\n")


def read_csv(path: str | os.PathLike, *, units: bool = False):
    """Header and values of a sweep CSV (``#`` comment lines skipped, units split off).

    Parameters
    ----------
    path : path-like
    units : bool
        Also return the unit of each column.

    Returns
    -------
    header : list of str
        Column names without their units.
    values : numpy.ndarray
        Float array, one row per design (NaN in a campaign's text column ``failure``).
    units : list of str or None
        Only when ``units`` is true: the unit of each column (``None`` if not given).
    """
    with open(path, encoding="utf-8") as fh:
        line = fh.readline()
        while line.startswith("#"):
            line = fh.readline()
        split = [split_column(h) for h in line.strip().split(",")]
        header = [n for n, _ in split]
        text = {k for k, n in enumerate(header) if n.split("@")[0] == "failure"}   # a campaign's reasons: NaN here
        rows = [[float("nan") if k in text else float(x) for k, x in enumerate(line.rstrip("\n").split(","))]
                for line in fh if line.strip()]
    values = np.array(rows, dtype=float).reshape(len(rows), len(header))
    if units:
        return header, values, [u for _, u in split]
    return header, values


def read_frame(path: str | os.PathLike):
    """A sweep CSV as a :class:`pandas.DataFrame` (needs ``pip install hiirs[io]``).

    Parameters
    ----------
    path : path-like
        A CSV written by a sweep.

    Returns
    -------
    pandas.DataFrame
        Index ``design``; one column per swept key and metric (names without units),
        Pareto flags as booleans. ``attrs["units"]`` maps each column to its unit and
        ``attrs["provenance"]`` holds the provenance comments of the file.
    """
    from hiirs.output.frames import require

    pd = require("pandas", "SweepResult.to_dataframe()")
    prov: dict = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            key, _, text = line[1:].strip().partition(": ")
            try:
                prov[key] = json.loads(text)
            except ValueError:
                prov[key] = text
    header, values, units = read_csv(path, units=True)
    df = pd.DataFrame(values, columns=header)
    text = [k for k, c in enumerate(header) if c.split("@")[0] == "failure"]
    if text:
        with open(path, encoding="utf-8") as fh:
            lines = [ln.rstrip("\n").split(",") for ln in fh if ln.strip() and not ln.startswith("#")][1:]
        for k in text:
            df[header[k]] = [cells[k] for cells in lines]
    for c in header:
        if c == "design":
            df[c] = df[c].astype("int64")
        elif c in (PARETO_COMFORT, PARETO_ROLL):
            df[c] = df[c] != 0
    df = df.set_index("design") if "design" in header else df
    df.attrs["units"] = {c: u for c, u in zip(header, units)}
    df.attrs["provenance"] = prov
    return df


def column_unit(spec: SweepSpec, name: str) -> str | None:
    """The unit of a column of a sweep's output (``None`` when it has none).

    Parameters
    ----------
    spec : SweepSpec
    name : str
        ``design``, a swept key, a metric (``heave_acc_rms`` or ``heave_acc_rms@B_72kmh``),
        ``modal_certified``, a Pareto flag, or a statistical sweep's ``mean_pressure[<node>]``,
        ``statlin_converged`` or ``statlin_iterations``.

    Returns
    -------
    str or None
    """
    from hiirs.outputs import unit_of
    from hiirs.sweep.metrics import MODAL_CERTIFIED, MODAL_METRICS
    from hiirs.sweep.statistical import MEAN_PRESSURE, STATLIN_CONVERGED, STATLIN_ITERATIONS

    units = {p.key: p.unit for p in spec.parameters}
    if name in units:
        return units[name]
    if spec.linearisation == "simulation" and name not in ("design", PARETO_COMFORT, PARETO_ROLL):
        from hiirs.sweep.simulated import simulated_unit

        return simulated_unit(name.split("@")[0])
    if name in ("design", PARETO_COMFORT, PARETO_ROLL, MODAL_CERTIFIED):
        return "1"
    base = name.split("@")[0]
    if base in (STATLIN_CONVERGED, STATLIN_ITERATIONS):
        return "1"
    if base.startswith(f"{MEAN_PRESSURE}["):
        return "Pa"
    if base in MODAL_METRICS or base.endswith("_hz"):
        return "Hz" if base.endswith("_hz") else "1"
    try:
        return unit_of(base)
    except Exception:  # a name the catalogue does not know: no unit claimed
        return None


def assemble(spec: SweepSpec, parts: Path, n_chunks: int, n_design: int, out: Path,
             pareto_png) -> tuple[tuple[str, ...], MappingProxyType]:
    """Write the output CSV from the chunk files, with the Pareto flags.

    Parameters
    ----------
    spec : SweepSpec
    parts : pathlib.Path
        Work folder.
    n_chunks, n_design : int
    out : pathlib.Path
        Output CSV.
    pareto_png : path-like or None
        Plot of the fronts.

    Returns
    -------
    columns : tuple of str
    counts : Mapping
        Flag column -> number of non-dominated rows.
    """
    header: list[str] | None = None
    wanted = list(dict.fromkeys(c for c in (spec.pareto_comfort, spec.pareto_power, spec.pareto_roll,
                                            spec.pareto_bounce) if c))
    obj: dict[str, list[float]] = {c: [] for c in wanted}
    count = 0
    for k in range(n_chunks):
        with open(chunk_path(parts, k), encoding="utf-8") as fh:
            h = fh.readline().strip().split(",")
            if header is None:
                header = h
                idx = {c: header.index(c) for c in wanted}
            elif h != header:
                raise HiirsError(f"{chunk_path(parts, k)}: columns differ from the first chunk")
            for line in fh:
                if not line.strip():
                    continue
                cells = line.rstrip("\n").split(",")
                if int(cells[0]) != count:
                    raise HiirsError(f"{chunk_path(parts, k)}: design {cells[0]} out of order "
                                     f"(expected {count})")
                for c in wanted:
                    obj[c].append(float(cells[idx[c]]))
                count += 1
    if count != n_design:
        raise HiirsError(f"the chunks hold {count} designs, expected {n_design}")
    assert header is not None
    flags: list[tuple[str, np.ndarray]] = []
    panels = []
    counts: dict[str, int] = {}
    if spec.pareto_comfort and spec.pareto_power:
        m = pareto_mask(obj[spec.pareto_comfort], obj[spec.pareto_power], maximise_b=True)
        flags.append((PARETO_COMFORT, m))
        panels.append((obj[spec.pareto_comfort], obj[spec.pareto_power], m,
                       f"{spec.pareto_comfort} (minimise)", f"{spec.pareto_power} (maximise)"))
    if spec.pareto_roll and spec.pareto_bounce and spec.pareto_roll != spec.pareto_bounce:
        m = pareto_mask(obj[spec.pareto_bounce], obj[spec.pareto_roll])
        flags.append((PARETO_ROLL, m))
        panels.append((obj[spec.pareto_bounce], obj[spec.pareto_roll], m,
                       f"{spec.pareto_bounce} (minimise)", f"{spec.pareto_roll} (minimise)"))
    for name, m in flags:
        counts[name] = int(m.sum())
    columns = tuple(header + [n for n, _ in flags])
    prov = current()
    with atomic_open(out, "w") as w:
        if prov is not None:
            w.write(prov.csv_comment())
        w.write(",".join(c if column_unit(spec, c) is None else column(c, column_unit(spec, c))
                         for c in columns) + "\n")
        row = 0
        for k in range(n_chunks):
            with open(chunk_path(parts, k), encoding="utf-8") as fh:
                fh.readline()
                for line in fh:
                    if not line.strip():
                        continue
                    extra = "".join("," + ("1" if m[row] else "0") for _, m in flags)
                    w.write(line.rstrip("\n") + extra + "\n")
                    row += 1
    if pareto_png is not None and panels:
        plot_fronts(panels, pareto_png)
    return columns, MappingProxyType(counts)
