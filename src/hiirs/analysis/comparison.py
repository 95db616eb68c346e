"""HIIRS versus the traditional suspension on random roads: the paper's Tables 5 and 6.

:func:`compare` computes, for road classes B and C (ISO 8608, geometric class means
G_d(n0) = 64e-6 and 256e-6 m³, i.e. the paper's c = 64e-8 and 256e-8 m) and speeds
36, 72 and 108 km/h, the body bounce / roll acceleration PSD peaks and RMS values
(:mod:`hiirs.analysis.random_response`) of the HIIRS car and of the traditional car
(80 kN/m and 4400 N·s/m per side).  One FRF evaluation per car serves every road and
speed.

Reference data (never used as results)
--------------------------------------
:data:`PAPER_TABLE5` and :data:`PAPER_TABLE6` are transcribed from Guo et al.,
"Frequency-domain modelling of a hydraulically interconnected regenerative
suspension", Micromachines 12(7):733 (2021), section 3.2.2, Table 5 ("The natural
frequency and RMS acceleration response of the HIIRS-equipped vehicle") and Table 6
("The comparison of the natural frequency and RMS bounce/roll acceleration between
the HIIRS system and traditional suspension system"), from the text extraction
``hiirs-frequency-domain-paper.txt`` (lines 488-517).  The HIIRS rows of Table 6
repeat the Class-B columns of Table 5.  :data:`PAPER_REDUCTION_CLAIMS` are the
relative reductions quoted in the abstract (64.62 % bounce, 11.21 % roll) and in
section 3.2.2 and the conclusion (64.91 %, 12.38 %).

Known inconsistencies of the reference data, flagged in the tables:

* Class C / Class B: for a linear model the response PSD is proportional to the road
  coefficient, so at equal speed every RMS ratio between Class C (c = 256e-8) and
  Class B (c = 64e-8) must be exactly sqrt(4) = 2.  In Table 5 the ratio is 4.0 for
  bounce at 72 km/h and roll at 36 and 72 km/h, 2.22 for bounce at 36 km/h and 2.0
  only at 108 km/h.  A cell is flagged when the interval of ratios compatible with
  the printed rounding (half a unit of the last digit on both values) excludes 2.
* The 72 km/h Class-B reductions that follow from Table 6 are 64.91 % (bounce) and
  11.01 % (roll); 12.38 % is the roll difference divided by the HIIRS value instead of
  the traditional one, 64.62 % is the bounce reduction at 108 km/h, and 11.21 %
  follows from no pair of table values.
* The traditional-car "natural frequencies" (1.48 Hz, 2.04 Hz, independent of speed)
  are undamped natural frequencies of the spring/tyre system, not PSD peaks; the
  computed table gives PSD peaks (see ``traditional_undamped_hz`` for the undamped
  ones).
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import scipy.linalg

from hiirs.analysis.random_response import (PEAK_BAND, RoadResponse, frequency_grid, kmh_to_ms, road_response, road_transfer)
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.config import build_system, build_traditional
from hiirs.errors import ConfigError
from hiirs.io import atomic_write_text

__all__ = [
    "PAPER_TABLE5",
    "PAPER_TABLE6",
    "PAPER_REDUCTION_CLAIMS",
    "QUANTITIES",
    "TableRow",
    "ResultTable",
    "Comparison",
    "compare",
    "paper_class_ratio_violations",
    "undamped_body_frequencies",
]

#: Quantities of Tables 5-6: (attribute of RoadResponse, unit, label).
QUANTITIES = (
    ("bounce_peak_hz", "Hz", "natural frequency, bounce"),
    ("roll_peak_hz", "Hz", "natural frequency, roll"),
    ("bounce_rms", "m/s^2", "RMS bounce acceleration"),
    ("roll_rms", "rad/s^2", "RMS roll acceleration"),
)


def _t(bp, rp, b, r):
    return MappingProxyType({"bounce_peak_hz": bp, "roll_peak_hz": rp, "bounce_rms": b, "roll_rms": r})


#: Paper Table 5 (HIIRS), keyed by (road class, speed in km/h).  Reference only.
PAPER_TABLE5: Mapping[tuple[str, float], Mapping[str, float]] = MappingProxyType({
    ("B", 36.0): _t(1.48, 2.19, 0.0049, 0.0246),
    ("B", 72.0): _t(1.50, 2.19, 0.0120, 0.0614),
    ("B", 108.0): _t(1.51, 2.19, 0.0196, 0.1029),
    ("C", 36.0): _t(1.48, 2.19, 0.0109, 0.0985),
    ("C", 72.0): _t(1.50, 2.19, 0.0480, 0.2457),
    ("C", 108.0): _t(1.51, 2.19, 0.0393, 0.2059),
})

#: Paper Table 6 (Class B), keyed by (suspension, speed in km/h).  Reference only.
PAPER_TABLE6: Mapping[tuple[str, float], Mapping[str, float]] = MappingProxyType({
    ("hiirs", 36.0): _t(1.48, 2.19, 0.0049, 0.0246),
    ("hiirs", 72.0): _t(1.50, 2.19, 0.0120, 0.0614),
    ("hiirs", 108.0): _t(1.51, 2.19, 0.0196, 0.1029),
    ("traditional", 36.0): _t(1.48, 2.04, 0.0139, 0.0276),
    ("traditional", 72.0): _t(1.48, 2.04, 0.0342, 0.0690),
    ("traditional", 108.0): _t(1.48, 2.04, 0.0554, 0.1150),
})

#: Reductions (%) of RMS bounce / roll acceleration claimed in the text.
PAPER_REDUCTION_CLAIMS: Mapping[str, tuple[float, float]] = MappingProxyType({
    "abstract": (64.62, 11.21),
    "section 3.2.2 and conclusion (72 km/h, Class B)": (64.91, 12.38),
})

#: Half a unit of the last printed digit of the RMS values of Tables 5-6.
PAPER_RMS_ROUNDING = 0.5e-4


@dataclass(frozen=True)
class TableRow:
    """One cell of a result table, computed next to the paper's value.

    Attributes
    ----------
    quantity : str
        ``bounce_peak_hz``, ``roll_peak_hz``, ``bounce_rms``, ``roll_rms``,
        ``<rms>_C/B`` (class ratio) or ``<rms>_reduction_pct``.
    unit : str
    suspension : str
        ``hiirs``, ``traditional`` or ``hiirs vs traditional``.
    road_class : str
        ISO 8608 class, or ``"C/B"`` for ratios.
    speed_kmh : float
    computed : float
    paper : float or None
        Paper value (for ratios and reductions: derived from the paper's table values).
    note : str
        Flags (empty when none).
    """

    quantity: str
    unit: str
    suspension: str
    road_class: str
    speed_kmh: float
    computed: float
    paper: float | None
    note: str = ""

    @property
    def ratio(self) -> float | None:
        """computed / paper (None without a paper value)."""
        if self.paper is None or self.paper == 0.0:
            return None
        return self.computed / self.paper

    @property
    def rel_diff(self) -> float | None:
        """(computed − paper) / paper (None without a paper value)."""
        r = self.ratio
        return None if r is None else r - 1.0


_COLUMNS = ("quantity", "unit", "suspension", "road_class", "speed_kmh", "computed", "paper",
            "computed_over_paper", "rel_diff", "note")


def _fmt(v: float | None, spec: str = ".4g") -> str:
    return "" if v is None else format(v, spec)


@dataclass(frozen=True)
class ResultTable:
    """A table of :class:`TableRow` with CSV and Markdown output.

    Attributes
    ----------
    title : str
    rows : tuple of TableRow
    notes : tuple of str
        Footnotes (conventions, flagged inconsistencies).
    """

    title: str
    rows: tuple[TableRow, ...]
    notes: tuple[str, ...] = ()

    def row(self, quantity: str, suspension: str, road_class: str, speed_kmh: float) -> TableRow:
        """The row with these keys (KeyError if absent).

        Parameters
        ----------
        quantity : str
            ``bounce_rms``, ``roll_peak_hz``, … (see :class:`TableRow`).
        suspension : str
            ``hiirs``, ``traditional`` or ``hiirs vs traditional``.
        road_class : str
            ISO 8608 class, or ``"C/B"`` for ratios.
        speed_kmh : float
            Speed in km/h (compared with :func:`math.isclose`).

        Returns
        -------
        TableRow
            The first matching row.

        Raises
        ------
        KeyError
            If no row matches.
        """
        for r in self.rows:
            if (r.quantity, r.suspension, r.road_class) == (quantity, suspension, road_class) and \
                    math.isclose(r.speed_kmh, speed_kmh):
                return r
        raise KeyError((quantity, suspension, road_class, speed_kmh))

    def to_csv(self, path: str | os.PathLike) -> None:
        """Write all rows as CSV (atomic); floats with 10 significant digits.

        Parameters
        ----------
        path : str or path-like
            CSV file to write (parent folders are created).
        """
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(_COLUMNS)
        for r in self.rows:
            w.writerow([r.quantity, r.unit, r.suspension, r.road_class, _fmt(r.speed_kmh, "g"),
                        _fmt(r.computed, ".10g"), _fmt(r.paper, ".10g"), _fmt(r.ratio, ".10g"),
                        _fmt(r.rel_diff, ".10g"), r.note])
        atomic_write_text(path, buf.getvalue())

    def to_markdown(self) -> str:
        """GitHub-flavoured Markdown table with the title and the notes."""
        lines = [f"**{self.title}**", "",
                 "| quantity | unit | suspension | class | speed (km/h) | computed | paper | computed/paper | note |",
                 "|---|---|---|---|---:|---:|---:|---:|---|"]
        for r in self.rows:
            lines.append(f"| {r.quantity} | {r.unit} | {r.suspension} | {r.road_class} | "
                         f"{r.speed_kmh:g} | {_fmt(r.computed)} | {_fmt(r.paper)} | "
                         f"{_fmt(r.ratio, '.3g')} | {r.note} |")
        if self.notes:
            lines.append("")
            lines += [f"- {n}" for n in self.notes]
        return "\n".join(lines) + "\n"


@dataclass(frozen=True, eq=False)
class Comparison:
    """Result of :func:`compare`.

    Attributes
    ----------
    table5 : ResultTable
        HIIRS, every class and speed, plus Class C / Class B RMS ratios.
    table6 : ResultTable
        HIIRS and traditional on ``table6_class``, plus the relative reductions.
    responses : Mapping[(suspension, class, speed_kmh), RoadResponse]
    traditional_undamped_hz : Mapping[str, float]
        Undamped bounce and roll natural frequencies of the traditional car (Hz).
    f : ndarray
        Frequency grid, Hz.
    band : tuple of float
        RMS band, Hz.
    """

    table5: ResultTable
    table6: ResultTable
    responses: Mapping[tuple[str, str, float], RoadResponse]
    traditional_undamped_hz: Mapping[str, float]
    f: np.ndarray
    band: tuple[float, float]


def paper_class_ratio_violations(table: Mapping[tuple[str, float], Mapping[str, float]] = PAPER_TABLE5,
                                 rounding: float = PAPER_RMS_ROUNDING) -> dict[tuple[str, float], tuple[float, bool]]:
    """Class C / Class B ratios of the paper's RMS values and whether they violate 2.

    Parameters
    ----------
    table : mapping, optional
        ``(road_class, speed_kmh) -> {"bounce_rms": m/s², "roll_rms": rad/s², ...}``
        (default :data:`PAPER_TABLE5`); only speeds with both a Class B and a Class C
        entry are used.
    rounding : float, optional
        Half-width ``e`` of the rounding interval of each printed value, in the units of
        the values (default :data:`PAPER_RMS_ROUNDING`).

    Returns
    -------
    dict
        ``(quantity, speed_kmh) -> (ratio, violates)`` where ``violates`` is True when
        2 lies outside ``[(c − e)/(b + e), (c + e)/(b − e)]``, ``e`` = ``rounding``.
    """
    out = {}
    for (cls, speed), vals in table.items():
        if cls != "B" or ("C", speed) not in table:
            continue
        for q in ("bounce_rms", "roll_rms"):
            b, c = vals[q], table[("C", speed)][q]
            lo, hi = (c - rounding) / (b + rounding), (c + rounding) / (b - rounding)
            out[(q, speed)] = (c / b, not (lo <= 2.0 <= hi))
    return out


def undamped_body_frequencies(mech) -> dict[str, float]:
    """Undamped natural frequencies (Hz) of the body bounce and roll modes of ``M ÿ + K y = 0``.

    Each mode is labelled by the body DOF (``y_b`` or ``theta``) with the largest
    kinetic-energy share ``φ_i² M_ii``.

    Parameters
    ----------
    mech : MechanicalModel
        Model with degrees of freedom ``y_b`` and ``theta`` (mass and stiffness
        matrices, shape ``(n, n)``; damping is ignored).

    Returns
    -------
    dict
        ``{"bounce": f_b, "roll": f_r}`` in Hz.
    """
    lam, vec = scipy.linalg.eigh(mech.stiffness, mech.mass)
    ib, it = mech.dof_index("y_b"), mech.dof_index("theta")
    diag = np.diag(mech.mass)
    energy = vec**2 * diag[:, None]
    energy /= energy.sum(axis=0, keepdims=True)
    out = {}
    for name, i in (("bounce", ib), ("roll", it)):
        k = int(np.argmax(energy[i]))
        out[name] = float(np.sqrt(max(lam[k], 0.0)) / (2 * np.pi))
    return out


def compare(cfg, classes: Sequence[str] = ("B", "C"), speeds_kmh: Sequence[float] = (36.0, 72.0, 108.0),
            f=None, *, band: tuple[float, float] | None = None,
            peak_band: tuple[float, float] = PEAK_BAND, coherence: str | None = None,
            table6_class: str = "B") -> Comparison:
    """Tables 5 and 6: HIIRS vs traditional for road classes and speeds.

    Parameters
    ----------
    cfg : Config
        Configuration (vehicle, circuit, road settings, analysis band).
    classes : sequence of str
        ISO 8608 classes (default B and C).
    speeds_kmh : sequence of float
        Speeds in km/h (> 0).
    f : array_like, optional
        Frequency grid in Hz; default :func:`frequency_grid` of the band, 4000 points.
    band : tuple of float, optional
        RMS band in Hz; default ``cfg.analysis.band``.
    peak_band : tuple of float
        Band of the PSD-peak search, Hz.
    coherence : str, optional
        Overrides ``cfg.road.coherence`` (isotropic, coherent, independent).
    table6_class : str
        Road class of Table 6 (the paper: B); must be among ``classes``.

    Returns
    -------
    Comparison
    """
    band = tuple(cfg.analysis.band if band is None else band)  # type: ignore[assignment]
    classes = tuple(classes)
    speeds = tuple(float(v) for v in speeds_kmh)
    if not classes:
        raise ConfigError("classes", classes, "at least one ISO 8608 class")
    if not speeds:
        raise ConfigError("speeds_kmh", speeds_kmh, "at least one speed in km/h")
    if table6_class not in classes:
        raise ConfigError("table6_class", table6_class, f"one of the compared classes {classes}")
    speeds_ms = [kmh_to_ms(v, "speed_kmh") for v in speeds]
    spectra = {c: road_spectrum(cfg.road, c) for c in classes}
    coh = coherence_model(cfg.road, coherence)
    f_arr = frequency_grid(band, 4000, peak_band) if f is None else np.asarray(f, dtype=np.float64)
    strokes = {name: spec.stroke for name, spec in cfg.cylinders}
    systems = {"hiirs": build_system(cfg), "traditional": build_traditional(cfg)}
    responses: dict[tuple[str, str, float], RoadResponse] = {}
    for susp, system in systems.items():
        tr = road_transfer(system, f_arr)
        cyl_strokes = {k: v for k, v in strokes.items() if k in tr.cylinders}
        for c in classes:
            for v, u in zip(speeds, speeds_ms):
                responses[(susp, c, v)] = road_response(tr, spectra[c], coh, u, band=band,
                                                        peak_band=peak_band, strokes=cyl_strokes)
    undamped = undamped_body_frequencies(systems["traditional"].mechanics)
    t5 = _table5(responses, classes, speeds, peak_band)
    t6 = _table6(responses, table6_class, speeds, peak_band, undamped)
    return Comparison(t5, t6, MappingProxyType(responses), MappingProxyType(undamped),
                      f_arr, band)  # type: ignore[arg-type]


def _peak_note(resp: RoadResponse, q: str, peak_band) -> str:
    interior = resp.bounce_peak_interior if q == "bounce_peak_hz" else resp.roll_peak_interior
    if q.endswith("_peak_hz") and not interior:
        return f"no PSD peak inside {peak_band[0]:g}-{peak_band[1]:g} Hz (maximum on the band edge)"
    return ""


def _table5(responses, classes, speeds, peak_band) -> ResultTable:
    rows = []
    for c in classes:
        for v in speeds:
            resp = responses[("hiirs", c, v)]
            ref = PAPER_TABLE5.get((c, v))
            for q, unit, _ in QUANTITIES:
                rows.append(TableRow(q, unit, "hiirs", c, v, float(getattr(resp, q)),
                                     None if ref is None else ref[q], _peak_note(resp, q, peak_band)))
    notes = ["peak frequencies: maximum of the acceleration PSD in "
             f"{peak_band[0]:g}-{peak_band[1]:g} Hz; RMS over the configured band."]
    if "B" in classes and "C" in classes:
        viol = paper_class_ratio_violations()
        for v in speeds:
            for q in ("bounce_rms", "roll_rms"):
                comp = responses[("hiirs", "C", v)].rms[q.replace("_rms", "_acc")] / \
                    responses[("hiirs", "B", v)].rms[q.replace("_rms", "_acc")]
                pv = viol.get((q, v))
                note = ""
                if pv is not None and pv[1]:
                    note = "paper violates the exact C/B = 2 scaling of a linear model"
                rows.append(TableRow(f"{q}_C/B", "-", "hiirs", "C/B", v, comp,
                                     None if pv is None else pv[0], note))
        notes.append("C/B rows: RMS ratio Class C / Class B at equal speed; a linear model gives "
                     "exactly sqrt(256/64) = 2. Paper cells are flagged when 2 is outside the range "
                     "allowed by the printed rounding.")
    return ResultTable("Table 5: HIIRS car, body accelerations on random roads", tuple(rows),
                       tuple(notes))


def _table6(responses, cls, speeds, peak_band, undamped) -> ResultTable:
    rows = []
    for susp in ("hiirs", "traditional"):
        for v in speeds:
            resp = responses[(susp, cls, v)]
            ref = PAPER_TABLE6.get((susp, v)) if cls == "B" else None
            for q, unit, _ in QUANTITIES:
                rows.append(TableRow(q, unit, susp, cls, v, float(getattr(resp, q)),
                                     None if ref is None else ref[q], _peak_note(resp, q, peak_band)))
    claims = dict(PAPER_REDUCTION_CLAIMS)
    for v in speeds:
        for q, k in (("bounce_rms", 0), ("roll_rms", 1)):
            h = getattr(responses[("hiirs", cls, v)], q)
            t = getattr(responses[("traditional", cls, v)], q)
            ref_h = PAPER_TABLE6.get(("hiirs", v)) if cls == "B" else None
            ref_t = PAPER_TABLE6.get(("traditional", v)) if cls == "B" else None
            paper = None if ref_h is None else 100.0 * (ref_t[q] - ref_h[q]) / ref_t[q]
            note = "paper value derived from its Table 6 as 100 (trad - hiirs) / trad" if paper is not None else ""
            if paper is not None and math.isclose(v, 72.0):
                text, abstract = claims["section 3.2.2 and conclusion (72 km/h, Class B)"], claims["abstract"]
                note += (f"; text claims {text[k]:.2f} %, abstract {abstract[k]:.2f} %")
                if k == 1:
                    note += (f" (12.38 % = (trad - hiirs) / hiirs = "
                             f"{100 * (ref_t[q] - ref_h[q]) / ref_h[q]:.2f} %; 11.21 % matches no table pair)")
            if paper is not None and math.isclose(v, 108.0) and k == 0:
                note += "; the abstract's 64.62 % is this 108 km/h value"
            rows.append(TableRow(f"{q}_reduction_pct", "%", "hiirs vs traditional", cls, v,
                                 100.0 * (t - h) / t, paper, note))
    notes = (f"Road class {cls}; reduction = 100 (traditional - HIIRS) / traditional.",
             "The paper's traditional-car natural frequencies (1.48 Hz, 2.04 Hz) are undamped values; "
             f"computed undamped frequencies of the traditional car: bounce {undamped['bounce']:.3f} Hz, "
             f"roll {undamped['roll']:.3f} Hz. The computed peak_hz rows are acceleration-PSD peaks.")
    return ResultTable(f"Table 6: HIIRS vs traditional suspension, Class {cls}", tuple(rows), notes)
