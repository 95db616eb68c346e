"""The data of each plot of the explorer as CSV or JSON, with units and provenance.

CSV as every command writes it (:mod:`hiirs.output`): ``#`` provenance comment lines, then
``name [unit]`` headers (:func:`hiirs.output.column`) and rows of 12 significant digits;
JSON with ``schema_version`` and ``provenance``. Non-finite numbers become ``null`` in JSON
(the page's JSON parser rejects ``Infinity``) and ``nan``/``inf`` in CSV.
"""

from __future__ import annotations

import json
import math

import numpy as np

from hiirs.errors import ConfigError
from hiirs.output import SCHEMA_VERSION, column, json_default

__all__ = ["FORMATS", "VIEWS", "clean", "json_text", "csv_text", "export_text"]

#: the formats of an export -> media type
FORMATS = {"csv": "text/csv", "json": "application/json"}
#: the views that can be exported
VIEWS = ("frf", "modes", "road", "simulation")


def clean(data):
    """``data`` with numpy values as Python ones and non-finite floats as None (strict JSON).

    Parameters
    ----------
    data : object
        Nested dicts, lists, numpy arrays and scalars.

    Returns
    -------
    object
    """
    if isinstance(data, dict):
        return {str(k): clean(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [clean(v) for v in data]
    if isinstance(data, np.ndarray):
        if data.dtype.kind in "iub" or (data.dtype.kind == "f" and np.isfinite(data).all()):
            return data.tolist()   # Python ints, floats and bools already, all finite
        return clean(data.tolist())
    if isinstance(data, (float, np.floating)):
        v = float(data)
        return v if math.isfinite(v) else None
    if isinstance(data, (str, int, bool)) or data is None:
        return data
    return clean(json_default(data))


def json_text(data: dict, prov=None) -> str:
    """Strict JSON of a view, with the schema version and provenance.

    Parameters
    ----------
    data : dict
        The view.
    prov : Provenance, optional

    Returns
    -------
    str
    """
    doc = dict(clean(data))
    doc["schema_version"] = SCHEMA_VERSION
    if prov is not None:
        doc["provenance"] = prov.to_dict()
    return json.dumps(doc, indent=1, sort_keys=True, allow_nan=False) + "\n"


def csv_text(columns, prov=None) -> str:
    """CSV of ``(name, unit, values)`` columns of one length, provenance first.

    Parameters
    ----------
    columns : sequence of (str, str, array_like)
        Name, unit (pint syntax) and values of each column.
    prov : Provenance, optional

    Returns
    -------
    str
    """
    head = prov.csv_comment() if prov is not None else ""
    arrays = [np.asarray(v, dtype=float) for _, _, v in columns]
    rows = np.column_stack(arrays) if arrays else np.empty((0, 0))
    body = "".join(",".join(f"{v:.12g}" for v in row) + "\n" for row in rows)
    return head + ",".join(column(n, u) for n, u, _ in columns) + "\n" + body


def _frf_columns(view: dict):
    cols = [("f_hz", "Hz", view["f_hz"])]
    for s in view["series"]:
        cols += [(f"{s['suspension']}/{s['name']}_abs", s["unit"], s["abs"]),
                 (f"{s['suspension']}/{s['name']}_deg", "deg", s["deg"])]
    return cols


def _modes_columns(view: dict):
    rows = []
    for k, (car, res) in enumerate(view["suspensions"].items()):
        for m in res["modes"]:
            e = m["eigenvalue"]
            rows.append((k, e["re"], e["im"], m["frequency_hz"], m["damping_ratio"], float(res["holds"])))
    data = np.array(rows, dtype=float).reshape(-1, 6)
    names = [("suspension_index", ""), ("eigenvalue_re", "1/s"), ("eigenvalue_im", "1/s"),
             ("frequency", "Hz"), ("damping_ratio", ""), ("certified", "")]
    return [(n, u, data[:, j]) for j, (n, u) in enumerate(names)]


def _road_columns(view: dict):
    cols = [("speed", "km/h", view["speeds_kmh"])]
    for car, values in view["rms"].items():
        cols += [(f"{car}/{q}", view["units"][car][q], v) for q, v in values.items()]
    cols += [("hiirs/total_harvested", "W", view["power"]["total_harvested_w"]),
             ("hiirs/total_input", "W", view["power"]["total_input_w"])]
    return cols


def _simulation_columns(view: dict):
    traces = view["traces"]
    return [("t", "s", traces["t"])] + [(s["name"], s["unit"], s["values"]) for s in traces["series"]]


_COLUMNS = {"frf": _frf_columns, "modes": _modes_columns, "road": _road_columns,
            "simulation": _simulation_columns}


def export_text(view_name: str, fmt: str, view: dict, prov=None) -> str:
    """One view as CSV or JSON text.

    Parameters
    ----------
    view_name : str
        One of :data:`VIEWS`.
    fmt : str
        ``"csv"`` or ``"json"``.
    view : dict
        The view as :mod:`hiirs.explore.views` (or a finished simulation) gives it.
    prov : Provenance, optional

    Returns
    -------
    str
    """
    if view_name not in VIEWS:
        raise ConfigError("view", view_name, f"one of {', '.join(VIEWS)}")
    if fmt not in FORMATS:
        raise ConfigError("format", fmt, f"one of {', '.join(FORMATS)}")
    if fmt == "json":
        return json_text({"view": view_name, **view}, prov)
    text = csv_text(_COLUMNS[view_name](view), prov)
    if view_name == "modes":
        cars = ", ".join(f"{k} = {car}" for k, car in enumerate(view["suspensions"]))
        text = f"# suspension_index: {cars}\n" + text
    return text
