"""The computed Tables 5 and 6 beside the paper's (values from :mod:`hiirs.paperdata`).

Rows are those of :data:`hiirs.tables.COMPARISON_COLUMNS`
(``case, quantity, unit, paper, computed, rel_diff, flag``), quantities named as in
:mod:`hiirs.outputs` (``heave_acc_peak_hz``, ``roll_acc_peak_hz``, ``heave_acc_rms``,
``roll_acc_rms``), plus the Class C / Class B ratios ``<q>_C/B`` and the reductions
against the traditional car ``<q>_reduction_pct``.

Known inconsistencies of the paper's tables, flagged in the rows:

* Class C / Class B: for a linear model the response PSD is proportional to the road
  coefficient, so at equal speed every RMS ratio between Class C and Class B must be
  exactly sqrt(4) = 2. In Table 5 the ratio is 4.0 for bounce at 72 km/h and roll at 36
  and 72 km/h, 2.22 for bounce at 36 km/h and 2.0 only at 108 km/h. A cell is flagged
  when the interval of ratios compatible with the printed rounding (half a unit of the
  last digit on both values) excludes 2.
* The 72 km/h Class-B reductions that follow from Table 6 are 64.91 % (bounce) and
  11.01 % (roll); the text's roll value is the difference divided by the HIIRS value
  instead of the traditional one, the abstract's bounce value is the reduction at
  108 km/h, and the abstract's roll value follows from no pair of table values.
* The traditional-car "natural frequencies" (independent of speed) are undamped
  natural frequencies of the spring/tyre system, not PSD peaks.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from hiirs import paperdata
from hiirs.outputs import unit_of
from hiirs.tables import COMPARISON_COLUMNS, Table, comparison_row

__all__ = ["case_label", "paper_class_ratio_violations", "table5", "table6"]

#: The RMS quantities of Tables 5-6 (their ratios and reductions are rows too).
_RMS = tuple(q for q in paperdata.TABLE56_QUANTITIES if q.endswith("_rms"))
#: A linear model's exact RMS ratio between neighbouring ISO 8608 classes (PSD ratio 4).
_CLASS_RATIO = 2.0


def case_label(suspension: str, road_class: str, speed_kmh: float) -> str:
    """The ``case`` cell of a row of Tables 5-6.

    Parameters
    ----------
    suspension : str
        ``"hiirs"``, ``"traditional"`` or ``"hiirs vs traditional"``.
    road_class : str
        ISO 8608 class, or ``"C/B"`` for a class ratio.
    speed_kmh : float
        Speed in km/h.

    Returns
    -------
    str
        ``"hiirs, class B, 36 km/h"``.
    """
    return f"{suspension}, class {road_class}, {speed_kmh:g} km/h"


def paper_class_ratio_violations(table: Mapping[tuple[str, float], Mapping[str, float]] = paperdata.TABLE5,
                                 rounding: float = paperdata.TABLE56_RMS_ROUNDING
                                 ) -> dict[tuple[str, float], tuple[float, bool]]:
    """Class C / Class B ratios of the paper's RMS values and whether they violate 2.

    Parameters
    ----------
    table : mapping, optional
        ``(road_class, speed_kmh) -> {"heave_acc_rms": m/s², "roll_acc_rms": rad/s², ...}``
        (default :data:`hiirs.paperdata.TABLE5`); only speeds with both a Class B and a
        Class C entry are used.
    rounding : float, optional
        Half-width ``e`` of the rounding interval of each printed value, in the units of
        the values (default :data:`hiirs.paperdata.TABLE56_RMS_ROUNDING`).

    Returns
    -------
    dict
        ``(quantity, speed_kmh) -> (ratio, violates)`` where ``violates`` is True when
        2 lies outside ``[(c − e)/(b + e), (c + e)/(b − e)]``, ``e`` = ``rounding``.
    """
    lo_cls, hi_cls = paperdata.TABLE5_ROAD_CLASSES
    out = {}
    for (cls, speed), vals in table.items():
        if cls != lo_cls or (hi_cls, speed) not in table:
            continue
        for q in _RMS:
            b, c = vals[q], table[(hi_cls, speed)][q]
            lo, hi = (c - rounding) / (b + rounding), (c + rounding) / (b - rounding)
            out[(q, speed)] = (c / b, not (lo <= _CLASS_RATIO <= hi))
    return out


def _peak_note(resp, q: str, peak_band) -> str:
    if q.endswith("_peak_hz") and not getattr(resp, q.removesuffix("_hz") + "_interior"):
        return f"no PSD peak inside {peak_band[0]:g}-{peak_band[1]:g} Hz (maximum on the band edge)"
    return ""


def _quantity_rows(responses, susp: str, cls: str, v: float, ref, peak_band) -> list[tuple]:
    resp = responses[(susp, cls, v)]
    return [comparison_row(case_label(susp, cls, v), q, unit_of(q), None if ref is None else ref[q],
                           float(getattr(resp, q)), _peak_note(resp, q, peak_band))
            for q in paperdata.TABLE56_QUANTITIES]


def table5(responses, classes, speeds, peak_band) -> Table:
    """Table 5: the HIIRS car on every class and speed, and the Class C / Class B ratios.

    Parameters
    ----------
    responses : Mapping[(suspension, class, speed_kmh), RoadResponse]
        Must hold ``("hiirs", c, v)`` for every class and speed.
    classes : sequence of str
        ISO 8608 classes.
    speeds : sequence of float
        Speeds in km/h.
    peak_band : tuple of float
        Band of the PSD-peak search, Hz (for the notes).

    Returns
    -------
    Table
        Key ``"table5"``, columns :data:`~hiirs.tables.COMPARISON_COLUMNS`.
    """
    rows = []
    for c in classes:
        for v in speeds:
            rows += _quantity_rows(responses, "hiirs", c, v, paperdata.TABLE5.get((c, v)), peak_band)
    notes = ["peak frequencies: maximum of the acceleration PSD in "
             f"{peak_band[0]:g}-{peak_band[1]:g} Hz; RMS over the configured band."]
    lo_cls, hi_cls = paperdata.TABLE5_ROAD_CLASSES
    if lo_cls in classes and hi_cls in classes:
        viol = paper_class_ratio_violations()
        ratio_class = f"{hi_cls}/{lo_cls}"
        for v in speeds:
            for q in _RMS:
                comp = getattr(responses[("hiirs", hi_cls, v)], q) / getattr(responses[("hiirs", lo_cls, v)], q)
                pv = viol.get((q, v))
                note = "paper violates the exact C/B = 2 scaling of a linear model" if pv is not None and pv[1] else ""
                rows.append(comparison_row(case_label("hiirs", ratio_class, v), f"{q}_{ratio_class}", "-",
                                           None if pv is None else pv[0], comp, note))
        notes.append("C/B rows: RMS ratio Class C / Class B at equal speed; a linear model gives "
                     "exactly sqrt(256/64) = 2. Paper cells are flagged when 2 is outside the range "
                     "allowed by the printed rounding.")
    return Table("table5", "Table 5: HIIRS car, body accelerations on random roads", COMPARISON_COLUMNS,
                 tuple(rows), note="\n".join(f"- {n}" for n in notes))


def _reduction_note(q: str, v: float, ref_h, ref_t) -> str:
    note = "paper value derived from its Table 6 as 100 (trad - hiirs) / trad"
    claims = paperdata.REDUCTION_CLAIMS
    text, abstract = claims["section 3.2.2 and conclusion (72 km/h, Class B)"], claims["abstract"]
    k = _RMS.index(q)
    if math.isclose(v, paperdata.REDUCTION_TEXT_SPEED_KMH):
        note += f"; text claims {text[k]:.2f} %, abstract {abstract[k]:.2f} %"
        if k == 1:
            note += (f" ({text[k]:.2f} % = (trad - hiirs) / hiirs = "
                     f"{100 * (ref_t[q] - ref_h[q]) / ref_h[q]:.2f} %; {abstract[k]:.2f} % matches no table pair)")
    if math.isclose(v, paperdata.REDUCTION_ABSTRACT_BOUNCE_SPEED_KMH) and k == 0:
        note += f"; the abstract's {abstract[k]:.2f} % is this {v:g} km/h value"
    return note


def table6(responses, cls: str, speeds, peak_band, undamped: Mapping[str, float]) -> Table:
    """Table 6: HIIRS and traditional car on one class, and the RMS reductions.

    Parameters
    ----------
    responses : Mapping[(suspension, class, speed_kmh), RoadResponse]
        Must hold ``("hiirs", cls, v)`` and ``("traditional", cls, v)`` for every speed.
    cls : str
        ISO 8608 class; paper values are shown for :data:`hiirs.paperdata.TABLE6_ROAD_CLASS`.
    speeds : sequence of float
        Speeds in km/h.
    peak_band : tuple of float
        Band of the PSD-peak search, Hz.
    undamped : Mapping[str, float]
        Undamped ``"bounce"`` and ``"roll"`` frequencies of the traditional car, Hz.

    Returns
    -------
    Table
        Key ``"table6"``, columns :data:`~hiirs.tables.COMPARISON_COLUMNS`.
    """
    paper_class = cls == paperdata.TABLE6_ROAD_CLASS
    rows = []
    for susp in ("hiirs", "traditional"):
        for v in speeds:
            ref = paperdata.TABLE6.get((susp, v)) if paper_class else None
            rows += _quantity_rows(responses, susp, cls, v, ref, peak_band)
    for v in speeds:
        for q in _RMS:
            h = getattr(responses[("hiirs", cls, v)], q)
            t = getattr(responses[("traditional", cls, v)], q)
            ref_h = paperdata.TABLE6.get(("hiirs", v)) if paper_class else None
            ref_t = paperdata.TABLE6.get(("traditional", v)) if paper_class else None
            paper = None if ref_h is None else 100.0 * (ref_t[q] - ref_h[q]) / ref_t[q]
            note = "" if paper is None else _reduction_note(q, v, ref_h, ref_t)
            rows.append(comparison_row(case_label("hiirs vs traditional", cls, v), f"{q}_reduction_pct", "%",
                                       paper, 100.0 * (t - h) / t, note))
    trad = paperdata.TABLE6[("traditional", paperdata.TABLE56_SPEEDS_KMH[0])]
    notes = (f"Road class {cls}; reduction = 100 (traditional - HIIRS) / traditional.",
             f"The paper's traditional-car natural frequencies ({trad['heave_acc_peak_hz']:.2f} Hz, "
             f"{trad['roll_acc_peak_hz']:.2f} Hz) are undamped values; computed undamped frequencies of the "
             f"traditional car: bounce {undamped['bounce']:.3f} Hz, roll {undamped['roll']:.3f} Hz. "
             "The computed peak_hz rows are acceleration-PSD peaks.")
    return Table("table6", f"Table 6: HIIRS vs traditional suspension, Class {cls}", COMPARISON_COLUMNS,
                 tuple(rows), note="\n".join(f"- {n}" for n in notes))
