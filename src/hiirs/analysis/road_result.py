"""The result of a random-road analysis: PSDs, RMS values and statistics at one speed.

Names are the catalogue's (:mod:`hiirs.outputs`); see
:mod:`hiirs.analysis.road_response` for how they are computed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs.errors import ModelError
from hiirs.outputs import unit_of
from hiirs.road.speed import ms_to_kmh
from hiirs.road.spectrum import check_positive_finite

__all__ = ["RoadResponse", "finish_response"]


def _readonly(a: ArrayLike, dtype=np.float64) -> NDArray:
    arr = np.array(a, dtype=dtype, copy=True)
    arr.setflags(write=False)
    return arr


def _frozen_map(d: Mapping) -> Mapping:
    return MappingProxyType(dict(d))


@dataclass(frozen=True, eq=False)
class RoadResponse:
    """PSDs and RMS values of the response to a random road at one speed.

    Attributes
    ----------
    f : ndarray, shape (nfreq,)
        Frequencies in Hz.
    speed : float
        Vehicle speed in m/s.
    band : tuple of float
        RMS band in Hz.
    peak_band : tuple of float
        Band searched for the heave / roll PSD peak, Hz.
    road_coefficient : float
        G_d(n0) of the road spectrum, m³ (NaN for a given input matrix).
    psd : Mapping[str, ndarray]
        One-sided PSD per Hz of every output (catalogue names), shape (nfreq,), read-only.
    units : Mapping[str, str]
        SI unit of every output (the PSD unit is its square per Hz).
    rms : Mapping[str, float]
        RMS of every output over ``band``.
    heave_acc_peak_hz, roll_acc_peak_hz : float
        Acceleration-PSD peak frequencies in ``peak_band`` (roll NaN without roll).
    heave_acc_peak_interior, roll_acc_peak_interior : bool
        ``False`` when the maximum is on an edge of ``peak_band``.
    heave_acc_rms_wk, roll_acc_rms_we : float
        ISO 2631-1 Wk / We weighted RMS over ``band`` (m/s², rad/s²).
    stroke : Mapping[str, float]
        Full stroke (m) of the cylinders whose stroke was given.
    stroke_usage : Mapping[str, float]
        ``3 σ_travel / (stroke / 2)`` per strut (``stroke_usage[<strut>]``).
    """

    f: NDArray[np.float64]
    speed: float
    band: tuple[float, float]
    peak_band: tuple[float, float]
    road_coefficient: float
    psd: Mapping[str, NDArray[np.float64]]
    units: Mapping[str, str]
    rms: Mapping[str, float]
    heave_acc_peak_hz: float
    roll_acc_peak_hz: float
    heave_acc_peak_interior: bool
    roll_acc_peak_interior: bool
    heave_acc_rms_wk: float
    roll_acc_rms_we: float
    stroke: Mapping[str, float]
    stroke_usage: Mapping[str, float]

    @property
    def heave_acc_rms(self) -> float:
        """RMS body heave acceleration over the band, m/s² (``heave_acc_rms``)."""
        return self.rms["heave_acc"]

    @property
    def roll_acc_rms(self) -> float:
        """RMS body roll acceleration over the band, rad/s² (NaN without roll)."""
        return self.rms.get("roll_acc", math.nan)

    @property
    def speed_kmh(self) -> float:
        """Speed in km/h."""
        return ms_to_kmh(self.speed)

    def to_dict(self, *, include_psd: bool = False) -> dict:
        """Plain-Python summary (JSON-serialisable); PSD arrays only on request.

        Parameters
        ----------
        include_psd : bool, optional
            Also write the frequency grid (``"f_hz"``, length nfreq) and every PSD
            (``"psd"``: output name -> list of nfreq values, in each output's squared
            unit per Hz). Default False.

        Returns
        -------
        dict
            Speeds, bands, road coefficient, and ``values``: every statistic under its
            catalogue name (``heave_acc_rms``, ``travel[left]_rms``, ``heave_acc_rms_wk``,
            ``heave_acc_peak_hz``, ``stroke_usage[left]`` …, the names of
            :mod:`hiirs.outputs`, as in sweeps and reports) with ``units`` under the same
            names; ``peak_interior`` says whether each peak lies inside the peak band
            (plain floats, lists and dicts).
        """
        values = {f"{name}_rms": value for name, value in self.rms.items()}
        values.update({"heave_acc_rms_wk": self.heave_acc_rms_wk, "heave_acc_peak_hz": self.heave_acc_peak_hz})
        if "roll_acc" in self.rms:
            values.update({"roll_acc_rms_we": self.roll_acc_rms_we, "roll_acc_peak_hz": self.roll_acc_peak_hz})
        values.update({f"stroke_usage[{k}]": v for k, v in self.stroke_usage.items()})
        out = {
            "speed_m_s": self.speed,
            "speed_kmh": self.speed_kmh,
            "band_hz": list(self.band),
            "peak_band_hz": list(self.peak_band),
            "road_coefficient_m3": self.road_coefficient,
            "values": values,
            "units": {name: unit_of(name) for name in values},
            "peak_interior": {"heave_acc_peak_hz": self.heave_acc_peak_interior,
                              "roll_acc_peak_hz": self.roll_acc_peak_interior},
            "stroke_m": dict(self.stroke),
        }
        if include_psd:
            out["f_hz"] = self.f.tolist()
            out["psd"] = {k: v.tolist() for k, v in self.psd.items()}
        return out

    def to_dataframe(self):
        """The RMS value of every output with its unit (needs ``pip install hiirs[io]``).

        Returns
        -------
        pandas.DataFrame
            Index ``output`` (catalogue names), columns ``rms`` and ``unit``; ``attrs``
            holds the speed (m/s), the band (Hz) and the road coefficient (m³).

        Raises
        ------
        hiirs.output.frames.MissingDependencyError
            Without pandas.
        """
        from hiirs.output import unit_text
        from hiirs.output.frames import require

        pd = require("pandas", "RoadResponse.to_dataframe()")
        names = list(self.rms)
        df = pd.DataFrame({"rms": [self.rms[n] for n in names],
                           "unit": [unit_text(self.units[n]) for n in names]},
                          index=pd.Index(names, name="output"))
        df.attrs.update(speed_m_s=self.speed, band_hz=tuple(self.band), road_coefficient_m3=self.road_coefficient)
        return df

    def to_xarray(self):
        """The PSD of every output as an :class:`xarray.Dataset` (needs ``pip install hiirs[io]``).

        Returns
        -------
        xarray.Dataset
            One variable per output (catalogue names) over the coordinate ``frequency``
            (Hz); each has the attributes ``units`` (its squared unit per Hz) and ``rms``
            (over :attr:`band`, in its unit).

        Raises
        ------
        hiirs.output.frames.MissingDependencyError
            Without xarray.
        """
        from hiirs.output import unit_text
        from hiirs.output.frames import require

        xr = require("xarray", "RoadResponse.to_xarray()")
        data = {n: ("frequency", v, {"units": f"({unit_text(self.units[n])})^2/Hz", "rms": self.rms[n]})
                for n, v in self.psd.items()}
        return xr.Dataset(data, coords={"frequency": ("frequency", self.f, {"units": "Hz"})},
                          attrs={"speed_m_s": self.speed, "band_hz": list(self.band),
                                 "road_coefficient_m3": self.road_coefficient,
                                 "description": "one-sided PSD per Hz"})

    def _repr_html_(self) -> str:
        """Summary, RMS values with units, and a figure of the acceleration PSDs."""
        from hiirs.output import html, unit_text
        from hiirs.output.plotting import new_figure

        summary = [("speed", f"{html.number(self.speed_kmh, 4)} km/h"),
                   ("band", f"{html.number(self.band[0], 4)} .. {html.number(self.band[1], 4)} Hz"),
                   ("road coefficient G_d(n0)", f"{html.number(self.road_coefficient)} m^3"),
                   ("heave_acc peak", f"{html.number(self.heave_acc_peak_hz, 4)} Hz"),
                   ("heave_acc_rms_wk", f"{html.number(self.heave_acc_rms_wk)} m/s^2")]
        if "roll_acc" in self.rms:
            summary += [("roll_acc peak", f"{html.number(self.roll_acc_peak_hz, 4)} Hz"),
                        ("roll_acc_rms_we", f"{html.number(self.roll_acc_rms_we)} rad/s^2")]
        summary += [(f"stroke_usage[{k}]", v) for k, v in self.stroke_usage.items()]
        rms = [(n, v, unit_text(self.units[n])) for n, v in self.rms.items()]
        parts = [html.table(summary, caption="random road response"),
                 html.table(rms, header=("output", "RMS", "unit"), caption="RMS over the band")]
        shown = [n for n in ("heave_acc", "roll_acc", "pitch_acc") if n in self.psd]
        if shown and len(self.f) > 1 and np.all(self.f > 0):
            fig = new_figure((5, 3))
            ax = fig.add_subplot()
            for n in shown:
                ax.loglog(self.f, self.psd[n], label=f"{n} [({unit_text(self.units[n])})^2/Hz]")
            ax.axvspan(*self.band, color="0.9", zorder=0)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel("PSD")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
            fig.tight_layout()
            parts.append(html.figure(fig, "acceleration PSDs"))
        return html.block("RoadResponse", *parts)


def finish_response(f: NDArray, speed: float, band, peak_band, coef: float, names, units,
                    psd: NDArray, rms: NDArray, peaks: Mapping[str, tuple[float, bool]],
                    wrms: Mapping[str, float], cylinders: Sequence[str],
                    strokes: Mapping[str, float] | None) -> RoadResponse:
    """Assemble a :class:`RoadResponse` from computed PSDs and statistics.

    Parameters
    ----------
    f : numpy.ndarray
        Frequencies in Hz, ``(nfreq,)``.
    speed : float
        m/s.
    band, peak_band : tuple of float
        Hz.
    coef : float
        Road coefficient G_d(n0), m³.
    names, units : sequence of str
        Output names and units.
    psd : numpy.ndarray
        ``(nfreq, nout)`` PSDs.
    rms : numpy.ndarray
        ``(nout,)`` RMS values.
    peaks : mapping
        ``{"heave_acc": (f_peak, interior), "roll_acc": ...}`` (roll may be missing).
    wrms : mapping
        ``{"heave_acc": Wk RMS, "roll_acc": We RMS}`` (roll may be missing).
    cylinders : sequence of str
        Struts with a travel output.
    strokes : mapping of str to float or None
        Full strokes in m.

    Returns
    -------
    RoadResponse
    """
    rms_map = {n: float(v) for n, v in zip(names, rms)}
    stroke: dict[str, float] = {}
    usage: dict[str, float] = {}
    for cyl, length in (strokes or {}).items():
        if cyl not in cylinders:
            raise ModelError(f"stroke given for unknown cylinder {cyl!r}; known: {list(cylinders)}")
        length = check_positive_finite(f"cylinders.{cyl}.stroke", length)
        stroke[cyl] = length
        usage[cyl] = 3.0 * rms_map[f"travel[{cyl}]"] / (0.5 * length)
    hp, hi = peaks["heave_acc"]
    rp, ri = peaks.get("roll_acc", (math.nan, False))
    return RoadResponse(
        f=_readonly(f), speed=speed, band=band, peak_band=peak_band, road_coefficient=coef,
        psd=_frozen_map({n: _readonly(psd[:, k]) for k, n in enumerate(names)}),
        units=_frozen_map(dict(zip(names, units))), rms=_frozen_map(rms_map),
        heave_acc_peak_hz=float(hp), roll_acc_peak_hz=float(rp),
        heave_acc_peak_interior=bool(hi), roll_acc_peak_interior=bool(ri),
        heave_acc_rms_wk=float(wrms["heave_acc"]), roll_acc_rms_we=float(wrms.get("roll_acc", math.nan)),
        stroke=_frozen_map(stroke), stroke_usage=_frozen_map(usage))
