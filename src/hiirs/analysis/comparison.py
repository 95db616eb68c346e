"""HIIRS versus the traditional suspension on random roads: the paper's Tables 5 and 6.

:func:`compare` computes, for the road classes and speeds of the paper's Tables 5-6
(:mod:`hiirs.paperdata`: ISO 8608 classes B and C, 36, 72 and 108 km/h), the body heave
(bounce) and roll acceleration PSD peaks and RMS values
(:mod:`hiirs.analysis.random_response`) of the HIIRS car and of the traditional car
(the configuration's ``[traditional]`` springs and dampers). One FRF evaluation per car
serves every road and speed. The tables themselves, with the paper's values and the
flags on its inconsistencies, are built by :mod:`hiirs.analysis.paper_tables`; they are
:class:`hiirs.tables.Table` objects, the one table type of hiirs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import scipy.linalg

from hiirs import paperdata
from hiirs.analysis.paper_tables import case_label, paper_class_ratio_violations, table5, table6
from hiirs import defaults
from hiirs.analysis.random_response import RoadResponse, road_response, road_transfer
from hiirs.numerics.grid import rad_to_hz, resolve_grid
from hiirs.config import build_system, build_traditional
from hiirs.errors import ConfigError
from hiirs.tables import Table
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms

__all__ = [
    "Comparison",
    "compare",
    "case_label",
    "paper_class_ratio_violations",
    "undamped_body_frequencies",
]


@dataclass(frozen=True, eq=False)
class Comparison:
    """Result of :func:`compare`.

    Attributes
    ----------
    table5 : Table
        HIIRS, every class and speed, plus Class C / Class B RMS ratios.
    table6 : Table
        HIIRS and traditional on ``table6_class``, plus the relative reductions.
    responses : Mapping[(suspension, class, speed_kmh), RoadResponse]
    traditional_undamped_hz : Mapping[str, float]
        Undamped bounce and roll natural frequencies of the traditional car (Hz).
    f : ndarray
        Frequency grid, Hz.
    band : tuple of float
        RMS band, Hz.
    """

    table5: Table
    table6: Table
    responses: Mapping[tuple[str, str, float], RoadResponse]
    traditional_undamped_hz: Mapping[str, float]
    f: np.ndarray
    band: tuple[float, float]

    def cell(self, table: str, quantity: str, suspension: str, road_class: str,
             speed_kmh: float) -> dict:
        """One row of Table 5 or 6 as a dictionary.

        Parameters
        ----------
        table : {"table5", "table6"}
            Which table.
        quantity : str
            ``heave_acc_rms``, ``roll_acc_peak_hz``, ``heave_acc_rms_C/B``,
            ``roll_acc_rms_reduction_pct`` …
        suspension : str
            ``hiirs``, ``traditional`` or ``hiirs vs traditional``.
        road_class : str
            ISO 8608 class, or ``"C/B"`` for ratios.
        speed_kmh : float
            Speed in km/h.

        Returns
        -------
        dict
            ``case, quantity, unit, paper, computed, rel_diff, flag``.

        Raises
        ------
        KeyError
            If no row matches.
        """
        t = {"table5": self.table5, "table6": self.table6}[table]
        return t.record({"quantity": quantity, "case": case_label(suspension, road_class, speed_kmh)})


def undamped_body_frequencies(mech) -> dict[str, float]:
    """Undamped natural frequencies (Hz) of the body bounce and roll modes of ``M ÿ + K y = 0``.

    Each mode is labelled by the body DOF (role ``heave`` or ``roll``) with the largest
    kinetic-energy share ``φ_i² M_ii``.

    Parameters
    ----------
    mech : MechanicalModel
        Model with a heave and a roll degree of freedom (mass and stiffness matrices,
        shape ``(n, n)``; damping is ignored).

    Returns
    -------
    dict
        ``{"bounce": f_b, "roll": f_r}`` in Hz (the modes' labels).
    """
    lam, vec = scipy.linalg.eigh(mech.stiffness, mech.mass)
    diag = np.diag(mech.mass)
    energy = vec**2 * diag[:, None]
    energy /= energy.sum(axis=0, keepdims=True)
    out = {}
    for name, role in (("bounce", "heave"), ("roll", "roll")):
        k = int(np.argmax(energy[mech.role_index(role)]))
        out[name] = float(rad_to_hz(np.sqrt(max(lam[k], 0.0))))
    return out


def compare(cfg, classes: Sequence[str] = paperdata.TABLE5_ROAD_CLASSES,
            speeds_kmh: Sequence[float] = paperdata.TABLE56_SPEEDS_KMH, f=None, *,
            band: tuple[float, float] | None = None, peak_band: tuple[float, float] | None = None,
            coherence: str | None = None, table6_class: str = paperdata.TABLE6_ROAD_CLASS) -> Comparison:
    """Tables 5 and 6: HIIRS vs traditional for road classes and speeds.

    Parameters
    ----------
    cfg : Config
        Configuration (vehicle, circuit, road settings, analysis band).
    classes : sequence of str
        ISO 8608 classes (default those of Table 5, B and C).
    speeds_kmh : sequence of float
        Speeds in km/h (> 0; default 36, 72, 108).
    f : FrequencyGrid or array_like, optional
        Frequency grid in Hz; default the log grid of ``hiirs.defaults`` ``frequency.points``
        points spanning the band and the peak band.
    band : tuple of float, optional
        RMS band in Hz; default ``cfg.analysis.band``.
    peak_band : tuple of float, optional
        Band of the PSD-peak search, Hz; default ``hiirs.defaults`` ``road.peak_band``.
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
    peak_band = defaults.get("road.peak_band") if peak_band is None else peak_band
    grid, band = resolve_grid(f, band, cover=(peak_band,))
    strokes = {name: spec.stroke for name, spec in cfg.cylinders}
    systems = {"hiirs": build_system(cfg), "traditional": build_traditional(cfg)}
    responses: dict[tuple[str, str, float], RoadResponse] = {}
    for susp, system in systems.items():
        tr = road_transfer(system, grid)
        cyl_strokes = {k: v for k, v in strokes.items() if k in tr.cylinders}
        for c in classes:
            for v, u in zip(speeds, speeds_ms):
                responses[(susp, c, v)] = road_response(tr, spectra[c], coh, u, band=band,
                                                        peak_band=peak_band, strokes=cyl_strokes)
    undamped = undamped_body_frequencies(systems["traditional"].mechanics)
    t5 = table5(responses, classes, speeds, peak_band)
    t6 = table6(responses, table6_class, speeds, peak_band, undamped)
    return Comparison(t5, t6, MappingProxyType(responses), MappingProxyType(undamped),
                      grid.f, band)  # type: ignore[arg-type]
