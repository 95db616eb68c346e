"""Road metrics of a batch of designs: catalogue statistics, powers and their ratio.

Every design of a :class:`~hiirs.sweep.batch.DesignBatch` is evaluated at once
(arrays ``(nfreq, n_design, …)``) by :func:`hiirs.system.frequency_response`, which
forms branch flows only when asked (the motors' flows, here). A
quantity's transfer function is :func:`hiirs.outputs.transfer`; its PSD is the cross
density ``Re Σ conj(H_j) S_jk H_k`` (:func:`hiirs.energy.power.cross_density`); RMS
values, weighted RMS values and peak frequencies are :func:`hiirs.spectra.band_rms`,
:func:`hiirs.comfort.iso2631.weighting_magnitude` and :func:`hiirs.spectra.peak_frequency`
on the ``(nfreq, n_design)`` PSDs. The powers are band integrals
(:func:`hiirs.spectra.band_integral`) of :func:`harvested_power_density` and
:func:`road_power_density`. These are the formulas of
:func:`hiirs.analysis.road_response.road_response` and
:func:`hiirs.energy.road_mean_power`: a design evaluated here equals the same design
evaluated by those functions to rounding.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import numpy as np

from hiirs import defaults, outputs
from hiirs.comfort.iso2631 import weighting_magnitude
from hiirs.energy.motor import motor_branches
from hiirs.energy.power import cross_density
from hiirs.errors import ConfigError
from hiirs.numerics.grid import hz_to_s
from hiirs.spectra import band_integral, band_rms, peak_frequency
from hiirs.sweep.batch import DesignBatch
from hiirs.system.response import frequency_response

__all__ = ["road_metrics", "harvested_power_density", "road_power_density"]


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def harvested_power_density(response, system, psd: np.ndarray) -> np.ndarray:
    """Density of the mean electrical power in every motor's load resistance, W/Hz.

    ``Σ_motors R_e (ω/Q · I/ω)² S_QQ`` with ``S_QQ`` the PSD of the motor's inlet flow
    and the gains ``flow_to_speed``, ``speed_to_current`` and ``load_resistance`` of
    the motor element itself (arrays of a design axis broadcast).

    Parameters
    ----------
    response : FrequencyResponse
        Of ``system`` (one design or a batch), ``(nfreq,) + D + (…, n_road)``, with the
        flows of its motor branches.
    system : CoupledSystem
        Its motors are :func:`hiirs.energy.motor.motor_branches`.
    psd : numpy.ndarray
        Road input PSD matrix ``(nfreq, n_road, n_road)``, m²/Hz.

    Returns
    -------
    numpy.ndarray
        ``(nfreq,) + D``, W/Hz (zeros without a motor).
    """
    total = np.zeros(response.displacement.shape[:-2])
    for name, el in motor_branches(system):
        q = response.flow(name)
        gain = np.asarray(el.flow_to_speed * el.speed_to_current)
        total = total + np.asarray(el.load_resistance) * gain ** 2 * cross_density(q, q, psd)
    return total


def road_power_density(response, mechanics, psd: np.ndarray) -> np.ndarray:
    """Density of the mean power the road puts into the tyres, W/Hz.

    ``Σ_j E[ξ̇_j F_j]``, ``F_j`` the dynamic tyre load behind road input ``j``
    (``tyre_load[<road>]`` of the catalogue).

    Parameters
    ----------
    response : FrequencyResponse
        One design or a batch.
    mechanics : MechanicalModel
        The model ``response`` belongs to.
    psd : numpy.ndarray
        Road input PSD matrix ``(nfreq, n_road, n_road)``, m²/Hz.

    Returns
    -------
    numpy.ndarray
        ``(nfreq,) + D``, W/Hz.
    """
    s = response.s
    lead = response.displacement.shape[1:-2]
    eye = np.eye(len(mechanics.road_names))
    total = np.zeros(response.displacement.shape[:-2])
    for j, road in enumerate(mechanics.road_names):
        force = outputs.transfer(response, mechanics, outputs.output_name("tyre_load", road))
        vel = (s.reshape(s.shape + (1,) * (len(lead) + 1)) * eye[j])
        total = total + cross_density(vel, force, psd)
    return total


def _weighting(f: np.ndarray, stat: str) -> np.ndarray:
    return weighting_magnitude(f, outputs.WEIGHTINGS[stat.removeprefix("rms_")]) ** 2


def road_metrics(batch: DesignBatch, f: np.ndarray, psds: Sequence[np.ndarray], metrics: Sequence[str],
                 band: tuple[float, float], *, peak_band: tuple[float, float] | None = None
                 ) -> tuple[Mapping[str, np.ndarray], ...]:
    """Road metrics of every design of a batch, for each road input PSD matrix.

    Parameters
    ----------
    batch : DesignBatch
    f : numpy.ndarray
        Frequencies in Hz, ``(nfreq,)`` (e.g. a :class:`~hiirs.numerics.grid.FrequencyGrid`'s ``f``).
    psds : sequence of numpy.ndarray
        Road input PSD matrices, each ``(nfreq, n_road, n_road)``.
    metrics : sequence of str
        Road metric names (:func:`hiirs.sweep.metrics.check_metric`).
    band : tuple of float
        RMS and power band in Hz.
    peak_band : tuple of float, optional
        Band of the ``*_peak_hz`` metrics (default ``hiirs.defaults`` ``road.peak_band``).

    Returns
    -------
    tuple of Mapping
        One per road: metric name -> ``(n_design,)`` read-only array.

    Raises
    ------
    ConfigError
        For a power metric of a configuration without a motor-generator.
    """
    peak_band = defaults.get("road.peak_band") if peak_band is None else peak_band
    system = batch.system
    mech = system.mechanics
    nd = batch.n_design
    parsed = {m: outputs.split_name(m) for m in metrics}
    want_power = any(b in ("harvested_power", "efficiency") for b, _, _ in parsed.values())
    want_road = any(b in ("road_power", "efficiency") for b, _, _ in parsed.values())
    motors = [name for name, _ in motor_branches(system)]
    if want_power and not motors:
        raise ConfigError("metrics.names", "harvested_power", "a configuration with a motor-generator")
    quantities = {}
    for m, (base, index, stat) in parsed.items():
        if stat is not None:
            quantities[outputs.output_name(base, index)] = None
        elif base == "stroke_usage":
            quantities[outputs.output_name("travel", index)] = None
    resp = frequency_response(system, hz_to_s(f))
    h = {q: outputs.transfer(resp, mech, q) for q in quantities}
    results = []
    for psd in psds:
        dens = {q: np.maximum(cross_density(hq, hq, psd), 0.0) for q, hq in h.items()}
        harvested = band_integral(f, harvested_power_density(resp, system, psd), band) \
            if want_power else None
        road = band_integral(f, road_power_density(resp, mech, psd), band) if want_road else None
        res: dict[str, np.ndarray] = {}
        for m, (base, index, stat) in parsed.items():
            if stat == "rms":
                v = band_rms(f, dens[outputs.output_name(base, index)], band)
            elif stat in ("rms_wk", "rms_we"):
                v = band_rms(f, dens[outputs.output_name(base, index)] * _weighting(f, stat)[:, None], band)
            elif stat == "peak_hz":
                v = peak_frequency(f, dens[outputs.output_name(base, index)], peak_band)
            elif base == "stroke_usage":
                v = 3.0 * band_rms(f, dens[outputs.output_name("travel", index)], band) / (0.5 * batch.stroke(index))
            elif base == "harvested_power":
                v = harvested
            elif base == "road_power":
                v = road
            else:  # efficiency
                v = np.where(road > 0, harvested / np.where(road > 0, road, 1.0), 0.0)
            arr = np.array(np.broadcast_to(np.asarray(v, dtype=float), (nd,)))
            arr.setflags(write=False)
            res[m] = arr
        results.append(MappingProxyType(res))
    return tuple(results)
