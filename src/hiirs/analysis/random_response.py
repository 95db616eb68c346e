"""Response of a car to a random two-track road (paper section 3.2.2, Eqs. 48-55).

Conventions
-----------
* Every PSD is **one-sided per Hz**: the variance of a signal is the integral of its
  PSD over positive frequencies only.  The road input matrix is
  ``S(f) = [[S_D, S_X], [S_X, S_D]]`` with ``S_D = S_q(f/u)/u`` (Eq. 48; ``c u / f²``
  for w = 1, Eq. 51) and ``S_X = γ(f/u) S_D`` (Eqs. 52-54, see
  :mod:`hiirs.road.coherence`).
* An output with transfer functions ``H_i1, H_i2`` from the left and right road
  elevations has the PSD ``S_i = H_i^* S H_i^T`` (Eq. 55,
  :func:`hiirs.spectra.response_psd`).
* RMS values integrate the PSD over ``band`` (trapezoidal rule, band edges
  interpolated; :func:`hiirs.spectra.band_rms`).  The band is an explicit argument:
  the paper does not state it; the configuration's ``analysis.band`` (0.5-50 Hz in the
  paper preset, the paper's validity range) is what the callers in hiirs pass.

Outputs (names as used in :attr:`RoadResponse.psd` and :attr:`RoadResponse.rms`)
---------------------------------------------------------------------------------
``bounce_acc``
    Body bounce acceleration ``s² H_yb`` in m/s².
``roll_acc``
    Body roll acceleration ``s² H_θ`` in rad/s².
``deflection[<cylinder>]``
    Suspension deflection at a cylinder, ``g_c · H_y`` with ``g_c`` the cylinder's
    kinematics row (compression positive), in m.
``tyre_load[<road>]``
    Dynamic tyre load at the wheel on road input ``j``,
    ``k_t (ξ_j − y_w) + c_t (ξ̇_j − ẏ_w)``, in N: ``(k_t + s c_t)(e_j − H_w)`` with
    ``k_t, c_t`` the (single) non-zero entry of column ``j`` of the model's
    ``road_stiffness`` / ``road_damping`` and ``w`` its row (the wheel).
``pressure[<node>]``, ``flow[<branch>]``
    Optional network quantities (Pa, m³/s at the branch inlet) by name.

Derived scalars
---------------
* ``bounce_peak_hz``, ``roll_peak_hz``: frequency of the maximum of the bounce /
  roll **acceleration** PSD inside ``peak_band`` (default :data:`PEAK_BAND`,
  0.5-4 Hz: the body modes, below the wheel-hop modes near 7-10 Hz), refined by a
  log-log parabola (:func:`hiirs.spectra.peak_frequency`).  This is the "natural
  frequency" of the paper's Tables 5-6.  If the maximum lies on an edge of the band
  (no interior peak, e.g. a roll mode damped so strongly that its PSD only shows a
  shoulder) ``*_peak_interior`` is ``False`` and the value is the edge frequency.
  Because the input PSD (``∝ 1/f²``) and the coherence change with speed, the
  peak moves slightly with speed although the FRF does not.
* ``bounce_weighted_rms`` (ISO 2631-1 ``Wk``) and ``roll_weighted_rms`` (``We``)
  over the same band; body accelerations at the centre of gravity, without
  seat transmissibility or multiplying factors.
* ``stroke_usage[<cylinder>]`` = ``3 σ_d / (stroke / 2)``: the 3-sigma deflection
  amplitude relative to the travel available from mid-stroke in either direction
  (a value ≥ 1 means the end stops are reached more often than about 0.3 % of
  the time for a Gaussian response).  Only for cylinders whose stroke is given.

Evaluation is vectorised over frequency.  The transfer functions do not depend on
speed or road class: :func:`road_transfer` evaluates them once on a frequency grid
and :func:`road_response` accepts the result in place of the system, so that a set
of speeds and classes costs one FRF evaluation per system.
:func:`road_response_loop` is a slow per-frequency reference implementation for
verification.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs.comfort.iso2631 import weighted_rms, weighting_magnitude
from hiirs.errors import ConfigError, ModelError
from hiirs.road.coherence import (CoherenceModel, FullyCoherent, Independent, IsotropicCoherence,
                                  input_psd_matrix)
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite
from hiirs.spectra import band_rms, peak_frequency, response_psd
from hiirs.system import CoupledSystem, frequency_response

__all__ = [
    "PEAK_BAND",
    "BOUNCE_WEIGHTING",
    "ROLL_WEIGHTING",
    "RoadTransfer",
    "RoadResponse",
    "road_transfer",
    "road_response",
    "road_response_loop",
    "frequency_grid",
    "kmh_to_ms",
]

#: Band (Hz) searched for the bounce and roll "natural frequency" (PSD peak).
PEAK_BAND = (0.5, 4.0)
#: ISO 2631-1 weightings applied to body bounce and roll acceleration.
BOUNCE_WEIGHTING = "Wk"
ROLL_WEIGHTING = "We"
#: Degrees of freedom of body bounce and roll in the half-car model.
BOUNCE_DOF = "y_b"
ROLL_DOF = "theta"


def _readonly(a: ArrayLike, dtype=np.float64) -> NDArray:
    arr = np.array(a, dtype=dtype, copy=True)
    arr.setflags(write=False)
    return arr


def kmh_to_ms(speed_kmh: float, key: str = "speed") -> float:
    """Speed in m/s from km/h, validated (finite, > 0).

    Parameters
    ----------
    speed_kmh : float
        Speed in km/h (finite, > 0).
    key : str, optional
        Name given to the value in the error message (default ``"speed"``).

    Returns
    -------
    float
        ``speed_kmh / 3.6`` in m/s.

    Raises
    ------
    ConfigError
        If ``speed_kmh`` is not a finite positive number.
    """
    return check_positive_finite(key, speed_kmh) / 3.6


def frequency_grid(band: tuple[float, float], points: int = 4000,
                   peak_band: tuple[float, float] = PEAK_BAND) -> NDArray[np.float64]:
    """Log-spaced grid (Hz) spanning both the RMS band and the peak band.

    Parameters
    ----------
    band, peak_band : tuple of float
        (f_lo, f_hi) in Hz, 0 < f_lo < f_hi.
    points : int
        Number of frequencies (>= 16).
    """
    lo_b, hi_b = _check_band("band", band)
    lo_p, hi_p = _check_band("peak_band", peak_band)
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 16:
        raise ConfigError("points", points, "an integer >= 16")
    return np.geomspace(min(lo_b, lo_p), max(hi_b, hi_p), int(points))


def _check_band(key: str, band: object) -> tuple[float, float]:
    try:
        lo, hi = float(band[0]), float(band[1])  # type: ignore[index]
    except (TypeError, IndexError, ValueError):
        raise ConfigError(key, band, "a pair (f_lo, f_hi) of frequencies in Hz") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
        raise ConfigError(key, band, "0 < f_lo < f_hi, finite, in Hz")
    return lo, hi


@dataclass(frozen=True, eq=False)
class RoadTransfer:
    """Transfer functions of every road-response output, independent of speed.

    Attributes
    ----------
    f : ndarray, shape (nfreq,)
        Frequencies in Hz.
    names : tuple of str
        Output names (see the module docstring).
    units : tuple of str
        SI unit of each output.
    h : ndarray, shape (nfreq, nout, 2), complex
        Output per unit left / right road elevation.
    cylinders : tuple of str
        Cylinders with a ``deflection[...]`` output.
    """

    f: NDArray[np.float64]
    names: tuple[str, ...]
    units: tuple[str, ...]
    h: NDArray[np.complex128]
    cylinders: tuple[str, ...]

    def index(self, name: str) -> int:
        """Position of an output by name.

        Parameters
        ----------
        name : str
            Output name, one of :attr:`names` (``"bounce_acc"``, ``"deflection[left]"``, …).

        Returns
        -------
        int
            Index into the second axis of :attr:`h` (and into :attr:`names`, :attr:`units`).

        Raises
        ------
        ModelError
            If there is no output of that name.
        """
        try:
            return self.names.index(name)
        except ValueError:
            raise ModelError(f"unknown output {name!r}; known: {list(self.names)}") from None


def _tyre_rows(mech) -> list[tuple[str, int, int, float, float]]:
    """(road name, road index, wheel DOF index, k_t, c_t) for every road input."""
    out = []
    for j, road in enumerate(mech.road_names):
        kcol = mech.road_stiffness[:, j]
        ccol = mech.road_damping[:, j]
        rows = np.flatnonzero((kcol != 0.0) | (ccol != 0.0))
        if rows.size != 1:
            raise ModelError(f"road input {road!r} acts on {rows.size} degrees of freedom; "
                             "the tyre load needs exactly one (the wheel)")
        i = int(rows[0])
        out.append((road, j, i, float(kcol[i]), float(ccol[i])))
    return out


def _outputs_from_frf(system: CoupledSystem, resp, nodes: Sequence[str],
                      branches: Sequence[str]) -> tuple[list[str], list[str], NDArray, tuple[str, ...]]:
    mech = system.mechanics
    s = resp.s
    disp = resp.displacement  # (nfreq, n_dof, n_road)
    if disp.shape[2] != 2:
        raise ModelError(f"road response needs two road inputs (left, right), got {disp.shape[2]}")
    names: list[str] = ["bounce_acc", "roll_acc"]
    units: list[str] = ["m/s^2", "rad/s^2"]
    cols = [resp.dof(BOUNCE_DOF, "acceleration"), resp.dof(ROLL_DOF, "acceleration")]
    cyl_names = tuple(c.name for c in mech.cylinders)
    for c in mech.cylinders:
        names.append(f"deflection[{c.name}]")
        units.append("m")
        cols.append(np.einsum("d,fdr->fr", c.kinematics, disp))
    for road, j, i, kt, ct in _tyre_rows(mech):
        e = np.zeros(disp.shape[2])
        e[j] = 1.0
        names.append(f"tyre_load[{road}]")
        units.append("N")
        cols.append((kt + s * ct)[:, None] * (e[None, :] - disp[:, i, :]))
    for node in nodes:
        names.append(f"pressure[{node}]")
        units.append("Pa")
        cols.append(resp.pressure(node))
    for br in branches:
        names.append(f"flow[{br}]")
        units.append("m^3/s")
        cols.append(resp.flow(br, "inlet"))
    return names, units, np.stack(cols, axis=1), cyl_names


def road_transfer(system: CoupledSystem, f: ArrayLike, *, nodes: Sequence[str] = (),
                  branches: Sequence[str] = ()) -> RoadTransfer:
    """Evaluate the FRF once and assemble the transfer functions of every output.

    Parameters
    ----------
    system : CoupledSystem
        HIIRS (with network) or traditional car; DOFs must include ``y_b`` and ``theta``.
    f : array_like, shape (nfreq,)
        Strictly increasing frequencies in Hz, > 0.
    nodes, branches : sequence of str
        Network nodes (pressure) and branches (inlet flow) to include.

    Returns
    -------
    RoadTransfer
    """
    f_arr = _check_grid(f)
    if (nodes or branches) and system.network is None:
        raise ModelError("pressures and flows need a system with a hydraulic network")
    resp = frequency_response(system, 2j * np.pi * f_arr)
    names, units, h, cyl = _outputs_from_frf(system, resp, tuple(nodes), tuple(branches))
    return RoadTransfer(_readonly(f_arr), tuple(names), tuple(units),
                        _readonly(h, np.complex128), cyl)


def _check_grid(f: ArrayLike) -> NDArray[np.float64]:
    f_arr = np.asarray(f, dtype=np.float64)
    if f_arr.ndim != 1 or f_arr.size < 3:
        raise ModelError(f"f must be one-dimensional with at least 3 points, got shape {f_arr.shape}")
    if not np.all(np.isfinite(f_arr)) or np.any(f_arr <= 0.0) or np.any(np.diff(f_arr) <= 0.0):
        raise ConfigError("f", "grid", "strictly increasing, finite frequencies > 0 in Hz")
    return f_arr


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
        Band searched for the bounce / roll PSD peak, Hz.
    road_coefficient : float
        G_d(n0) of the road spectrum, m³.
    psd : Mapping[str, ndarray]
        One-sided PSD per Hz of every output, shape (nfreq,), read-only.
    units : Mapping[str, str]
        SI unit of every output (the PSD unit is its square per Hz).
    rms : Mapping[str, float]
        RMS of every output over ``band``.
    bounce_peak_hz, roll_peak_hz : float
        Acceleration-PSD peak frequencies in ``peak_band``.
    bounce_peak_interior, roll_peak_interior : bool
        ``False`` when the maximum is on an edge of ``peak_band``.
    bounce_weighted_rms, roll_weighted_rms : float
        ISO 2631-1 Wk / We weighted RMS over ``band`` (m/s², rad/s²).
    stroke : Mapping[str, float]
        Full stroke (m) of the cylinders whose stroke was given.
    stroke_usage : Mapping[str, float]
        ``3 σ_deflection / (stroke / 2)`` per cylinder.
    """

    f: NDArray[np.float64]
    speed: float
    band: tuple[float, float]
    peak_band: tuple[float, float]
    road_coefficient: float
    psd: Mapping[str, NDArray[np.float64]]
    units: Mapping[str, str]
    rms: Mapping[str, float]
    bounce_peak_hz: float
    roll_peak_hz: float
    bounce_peak_interior: bool
    roll_peak_interior: bool
    bounce_weighted_rms: float
    roll_weighted_rms: float
    stroke: Mapping[str, float]
    stroke_usage: Mapping[str, float]

    @property
    def bounce_rms(self) -> float:
        """RMS body bounce acceleration over the band, m/s²."""
        return self.rms["bounce_acc"]

    @property
    def roll_rms(self) -> float:
        """RMS body roll acceleration over the band, rad/s²."""
        return self.rms["roll_acc"]

    @property
    def speed_kmh(self) -> float:
        """Speed in km/h."""
        return self.speed * 3.6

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
            Speeds, bands, road coefficient, RMS values with their units, peak
            frequencies, ISO 2631 weighted RMS values and stroke figures (plain floats,
            lists and dicts).
        """
        out = {
            "speed_m_s": self.speed,
            "speed_kmh": self.speed_kmh,
            "band_hz": list(self.band),
            "peak_band_hz": list(self.peak_band),
            "road_coefficient_m3": self.road_coefficient,
            "rms": dict(self.rms),
            "units": dict(self.units),
            "bounce_peak_hz": self.bounce_peak_hz,
            "roll_peak_hz": self.roll_peak_hz,
            "bounce_peak_interior": self.bounce_peak_interior,
            "roll_peak_interior": self.roll_peak_interior,
            "bounce_weighted_rms_Wk": self.bounce_weighted_rms,
            "roll_weighted_rms_We": self.roll_weighted_rms,
            "stroke_m": dict(self.stroke),
            "stroke_usage_3sigma_over_half_stroke": dict(self.stroke_usage),
        }
        if include_psd:
            out["f_hz"] = self.f.tolist()
            out["psd"] = {k: v.tolist() for k, v in self.psd.items()}
        return out


def _finish(f: NDArray, speed: float, band, peak_band, coef: float, names, units,
            psd: NDArray, rms: NDArray, peaks: NDArray, interior: NDArray, wrms: NDArray,
            cylinders: Sequence[str], strokes: Mapping[str, float] | None) -> RoadResponse:
    rms_map = {n: float(v) for n, v in zip(names, rms)}
    stroke: dict[str, float] = {}
    usage: dict[str, float] = {}
    for cyl, length in (strokes or {}).items():
        if cyl not in cylinders:
            raise ModelError(f"stroke given for unknown cylinder {cyl!r}; known: {list(cylinders)}")
        length = check_positive_finite(f"cylinders.{cyl}.stroke", length)
        stroke[cyl] = length
        usage[cyl] = 3.0 * rms_map[f"deflection[{cyl}]"] / (0.5 * length)
    return RoadResponse(
        f=_readonly(f), speed=speed, band=band, peak_band=peak_band, road_coefficient=coef,
        psd=_frozen_map({n: _readonly(psd[:, k]) for k, n in enumerate(names)}),
        units=_frozen_map(dict(zip(names, units))), rms=_frozen_map(rms_map),
        bounce_peak_hz=float(peaks[0]), roll_peak_hz=float(peaks[1]),
        bounce_peak_interior=bool(interior[0]), roll_peak_interior=bool(interior[1]),
        bounce_weighted_rms=float(wrms[0]), roll_weighted_rms=float(wrms[1]),
        stroke=_frozen_map(stroke), stroke_usage=_frozen_map(usage))


def _peak_interior(f: NDArray, psd: NDArray, peak_band: tuple[float, float]) -> NDArray[np.bool_]:
    """True where the grid maximum within peak_band is not its first or last grid point."""
    idx = np.flatnonzero((f >= peak_band[0]) & (f <= peak_band[1]))
    k = np.argmax(psd[idx], axis=0)
    return (k > 0) & (k < idx.size - 1)


def road_response(system: CoupledSystem | RoadTransfer, road_spectrum: RoadSpectrum,
                  coherence: CoherenceModel, speed: float, f: ArrayLike | None = None, *,
                  band: tuple[float, float], peak_band: tuple[float, float] = PEAK_BAND,
                  nodes: Sequence[str] = (), branches: Sequence[str] = (),
                  strokes: Mapping[str, float] | None = None) -> RoadResponse:
    """PSDs and RMS values of the response to a random two-track road (Eq. 55).

    Parameters
    ----------
    system : CoupledSystem or RoadTransfer
        The car, or transfer functions already evaluated by :func:`road_transfer`
        (then ``f`` must be omitted or equal to its grid, and ``nodes`` /
        ``branches`` are those of the transfer).
    road_spectrum : RoadSpectrum
        Roughness spectrum of each track.
    coherence : CoherenceModel
        Left/right coherence γ(n).
    speed : float
        Vehicle speed in m/s (> 0).
    f : array_like, shape (nfreq,)
        Strictly increasing frequencies in Hz covering ``band`` and ``peak_band``
        (e.g. :func:`frequency_grid`); log spacing with >= 2000 points over 0.5-50 Hz
        resolves the body and wheel resonances to well below 0.1 %.
    band : tuple of float
        RMS band in Hz (keyword, no default; the configuration's ``analysis.band``).
    peak_band : tuple of float
        Band of the "natural frequency" search, Hz (default :data:`PEAK_BAND`).
    nodes, branches : sequence of str
        Network node pressures / branch inlet flows to add (only with a system).
    strokes : mapping of str to float, optional
        Full stroke in m per cylinder name, for ``stroke_usage``.

    Returns
    -------
    RoadResponse
    """
    u = check_positive_finite("speed", speed)
    band = _check_band("band", band)
    peak_band = _check_band("peak_band", peak_band)
    if isinstance(system, RoadTransfer):
        tr = system
        if f is not None:
            f_arr = np.asarray(f, dtype=np.float64)
            if f_arr.shape != tr.f.shape or not np.array_equal(f_arr, tr.f):
                raise ModelError("f differs from the grid of the given RoadTransfer")
        if nodes or branches:
            raise ModelError("nodes/branches must be chosen in road_transfer when a RoadTransfer is given")
    else:
        if f is None:
            raise ModelError("f is required when a system is given")
        tr = road_transfer(system, f, nodes=nodes, branches=branches)
    f_arr = tr.f
    s_in = input_psd_matrix(road_spectrum, coherence, u, f_arr)
    psd = response_psd(tr.h, s_in)  # (nfreq, nout)
    rms = band_rms(f_arr, psd, band)
    acc = psd[:, :2]
    peaks = peak_frequency(f_arr, acc, peak_band)
    interior = _peak_interior(f_arr, acc, peak_band)
    wrms = np.array([weighted_rms(f_arr, acc[:, 0], BOUNCE_WEIGHTING, band),
                     weighted_rms(f_arr, acc[:, 1], ROLL_WEIGHTING, band)])
    return _finish(f_arr, u, band, peak_band, road_spectrum.coefficient, tr.names, tr.units,
                   psd, rms, peaks, interior, wrms, tr.cylinders, strokes)


def road_response_loop(system: CoupledSystem, road_spectrum: RoadSpectrum,
                       coherence: CoherenceModel, speed: float, f: ArrayLike, *,
                       band: tuple[float, float], peak_band: tuple[float, float] = PEAK_BAND,
                       nodes: Sequence[str] = (), branches: Sequence[str] = (),
                       strokes: Mapping[str, float] | None = None) -> RoadResponse:
    """Slow reference of :func:`road_response`: one frequency at a time.

    Every frequency gets its own FRF evaluation, its own 2x2 input matrix (from the
    scalar formulas ``S_D = S_q(f/u)/u`` and ``S_X = γ(f/u) S_D``) and explicit
    quadratic forms ``conj(h) @ S @ h``; the band integrals are plain trapezoidal
    sums over the grid points in the band plus linearly interpolated edges.  Meant
    for tests and benchmarks only.

    Parameters
    ----------
    system : CoupledSystem
        The car (a :class:`RoadTransfer` is not accepted here).
    road_spectrum : RoadSpectrum
        Roughness spectrum of each track.
    coherence : CoherenceModel
        Left/right coherence γ(n).
    speed : float
        Vehicle speed in m/s (> 0).
    f : array_like, shape (nfreq,)
        Strictly increasing frequencies in Hz covering ``band`` and ``peak_band``.
    band : tuple of float
        RMS band ``(f_lo, f_hi)`` in Hz (keyword, no default).
    peak_band : tuple of float, optional
        Band of the "natural frequency" search, Hz (default :data:`PEAK_BAND`).
    nodes, branches : sequence of str, optional
        Network node pressures / branch inlet flows to add as outputs.
    strokes : mapping of str to float, optional
        Full stroke in m per cylinder name, for ``stroke_usage``.

    Returns
    -------
    RoadResponse
        Same fields as :func:`road_response` (PSD arrays of shape ``(nfreq,)``).
    """
    u = check_positive_finite("speed", speed)
    band = _check_band("band", band)
    peak_band = _check_band("peak_band", peak_band)
    f_arr = _check_grid(f)
    names: list[str] | None = None
    rows = []
    for fk in f_arr:
        resp = frequency_response(system, np.array([2j * np.pi * fk]))
        nm, units, h, cyl = _outputs_from_frf(system, resp, tuple(nodes), tuple(branches))
        names = nm
        sd = float(road_spectrum.spatial_psd(fk / u)) / u
        g = float(coherence.coherence(np.array(fk / u)))
        s2 = np.array([[sd, g * sd], [g * sd, sd]])
        hk = h[0]
        rows.append([float(np.real(np.conj(hk[o]) @ s2 @ hk[o])) for o in range(hk.shape[0])])
    psd = np.maximum(np.array(rows), 0.0)
    assert names is not None

    def integral(p: NDArray) -> float:
        lo, hi = band
        total = 0.0
        for a in range(f_arr.size - 1):
            fa, fb = f_arr[a], f_arr[a + 1]
            x0, x1 = max(fa, lo), min(fb, hi)
            if x1 <= x0:
                continue
            p0 = p[a] + (p[a + 1] - p[a]) * (x0 - fa) / (fb - fa)
            p1 = p[a] + (p[a + 1] - p[a]) * (x1 - fa) / (fb - fa)
            total += 0.5 * (p0 + p1) * (x1 - x0)
        return total

    rms = np.array([math.sqrt(integral(psd[:, o])) for o in range(psd.shape[1])])
    peaks = np.empty(2)
    interior = np.empty(2, dtype=bool)
    for o in range(2):
        inside = [k for k in range(f_arr.size) if peak_band[0] <= f_arr[k] <= peak_band[1]]
        kb = max(inside, key=lambda k: psd[k, o])
        interior[o] = inside[0] < kb < inside[-1]
        if interior[o] and min(psd[kb - 1, o], psd[kb, o], psd[kb + 1, o]) > 0.0:
            x = np.log(f_arr[kb - 1:kb + 2])
            y = np.log(psd[kb - 1:kb + 2, o])
            a2, a1, _ = np.polyfit(x, y, 2)
            peaks[o] = math.exp(min(max(-a1 / (2 * a2), x[0]), x[2])) if a2 < 0 else f_arr[kb]
        else:
            peaks[o] = f_arr[kb]
    w_b = np.array([float(weighting_magnitude(fk, BOUNCE_WEIGHTING)) ** 2 for fk in f_arr])
    w_r = np.array([float(weighting_magnitude(fk, ROLL_WEIGHTING)) ** 2 for fk in f_arr])
    wrms = np.array([math.sqrt(integral(w_b * psd[:, 0])), math.sqrt(integral(w_r * psd[:, 1]))])
    return _finish(f_arr, u, band, peak_band, road_spectrum.coefficient, names, units, psd, rms,
                   peaks, interior, wrms, cyl, strokes)
