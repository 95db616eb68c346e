"""The paper's Table 7: mean harvested power on a Class C road at three speeds.

The computed powers are :func:`hiirs.energy.road_mean_power` on the ISO 8608 class of
:data:`hiirs.paperdata.TABLE7_ROAD_CLASS`; the paper's values (Table 7 and its conclusion,
which disagree) are read from :mod:`hiirs.paperdata`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs import paperdata
from hiirs.energy.band import readonly
from hiirs.numerics.grid import FrequencyGrid, resolve_grid
from hiirs.energy.mean import road_mean_powers
from hiirs.road.speed import kmh_to_ms
from hiirs.system.coupled import CoupledSystem

__all__ = ["Table7", "table7"]


@dataclass(frozen=True, eq=False)
class Table7:
    """Mean harvested power on a Class C road next to the paper's Table 7.

    Attributes
    ----------
    speeds_kmh : tuple of float
        :data:`hiirs.paperdata.TABLE7_SPEEDS_KMH`.
    computed_w : numpy.ndarray
        ``(n_speed,)`` total ``R_e E[I²]`` in W.
    paper_w, conclusion_w : tuple of float
        Table 7 and the conclusion's values (:data:`hiirs.paperdata.TABLE7_POWER_W`,
        :data:`hiirs.paperdata.CONCLUSION_POWER_W`; they disagree at two speeds).
    band : tuple of float
    """

    speeds_kmh: tuple[float, ...]
    computed_w: np.ndarray
    paper_w: tuple[float, ...]
    conclusion_w: tuple[float, ...]
    band: tuple[float, float]

    @property
    def relative_difference(self) -> np.ndarray:
        """``computed / paper − 1`` against Table 7, ``(n_speed,)``."""
        return self.computed_w / np.asarray(self.paper_w) - 1.0

    @property
    def paper_inconsistency(self) -> np.ndarray:
        """``conclusion / Table 7 − 1`` (nonzero where the paper contradicts itself), ``(n_speed,)``."""
        return np.asarray(self.conclusion_w) / np.asarray(self.paper_w) - 1.0

    def to_dict(self) -> dict:
        """Plain dictionary of the table."""
        return {"speeds_kmh": list(self.speeds_kmh), "band_hz": list(self.band),
                "computed_w": [float(x) for x in self.computed_w],
                "table7_w": list(self.paper_w), "conclusion_w": list(self.conclusion_w),
                "relative_difference": [float(x) for x in self.relative_difference],
                "paper_inconsistency": [float(x) for x in self.paper_inconsistency],
                "note": paperdata.table7_inconsistency_note()}


def table7(system: CoupledSystem, grid: FrequencyGrid | None = None, *, band: tuple[float, float] | None = None,
           track: float = 1.8, coherence=None) -> Table7:
    """Mean harvested power on the paper's Table 7 road at its speeds (:mod:`hiirs.paperdata`).

    Parameters
    ----------
    system : CoupledSystem
    grid : FrequencyGrid, optional
        Frequencies of the mean powers (:func:`~hiirs.energy.road_mean_power`'s default).
    band : tuple of float, optional
        Hz; default the grid's band (without a grid, ``hiirs.defaults`` ``frequency.band``).
    track : float
        Wheel track L in m for the isotropic coherence of Eq. (54) (the preset's 1.8 m).
    coherence : coherence model, optional
        Overrides the isotropic coherence.

    Returns
    -------
    Table7
    """
    from hiirs.road import IsotropicCoherence, RoadSpectrum

    spec = RoadSpectrum.iso8608(paperdata.TABLE7_ROAD_CLASS)
    coh = coherence if coherence is not None else IsotropicCoherence(track, spec.waviness)
    speeds = paperdata.TABLE7_SPEEDS_KMH
    grid, band = resolve_grid(grid, band)
    p = np.array([r.total_harvested for r in road_mean_powers(system, spec, coh, [kmh_to_ms(v) for v in speeds],
                                                              grid, band=band)])
    return Table7(speeds, readonly(p), paperdata.TABLE7_POWER_W, paperdata.CONCLUSION_POWER_W,
                  band)
