"""Road metrics of a batch of designs: catalogue statistics, powers and their ratio.

Every design of a :class:`~hiirs.sweep.batch.DesignBatch` is evaluated at once
(arrays ``(nfreq, n_design, …)``) by :func:`batch_response`: the steps of
:func:`hiirs.system.frequency_response` with the flows of the needed branches only. A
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

from hiirs import outputs
from hiirs.analysis.road_transfer import PEAK_BAND
from hiirs.comfort.iso2631 import weighting_magnitude
from hiirs.energy.motor import motor_branches
from hiirs.energy.power import cross_density
from hiirs.errors import ConfigError
from hiirs.spectra import band_integral, band_rms, peak_frequency
from hiirs.sweep.batch import DesignBatch
from hiirs.system.response import FrequencyResponse

__all__ = ["PEAK_BAND", "road_metrics", "harvested_power_density", "road_power_density", "batch_response"]


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def batch_response(system, f: np.ndarray, branches) -> FrequencyResponse:
    """The frequency response of a batched system, with the flows of some branches only.

    The steps of :func:`hiirs.system.frequency_response` — the system's own network
    reduction (:meth:`~hiirs.system.CoupledSystem.solve_network`), port impedance
    (:meth:`~hiirs.system.CoupledSystem.port_impedance_map`) and mechanics — with the
    back substitution to every node pressure, but branch flows only for ``branches``
    (a sweep needs the motors' flows; the flows of every branch would cost more than the
    rest of the response together).

    Parameters
    ----------
    system : CoupledSystem
        With a network; any design shape ``D``.
    f : numpy.ndarray
        Frequencies in Hz, ``(nfreq,)``.
    branches : sequence of str
        Branches whose inlet and outlet flows are wanted.

    Returns
    -------
    FrequencyResponse
        Arrays ``(nfreq,) + D + (…, n_road)``; ``branch_names`` are ``branches`` only and
        there are no shunt flows.
    """
    s = 2j * np.pi * np.asarray(f, dtype=float)
    design = system.design_shape
    sd = np.broadcast_to(s.reshape(s.shape + (1,) * len(design)), s.shape + design)
    ss = sd[..., None, None]
    mech = system.mechanics
    net = system.network
    sol = system.solve_network(sd)
    zw = system.port_impedance_map(sd, sol)
    w = system.displacement_map
    b = mech.dynamic_stiffness(sd) + ss * (np.swapaxes(w, -1, -2) @ zw)
    forcing = np.broadcast_to(mech.road_forcing(sd), sd.shape + mech.road_stiffness.shape[-2:])
    h = np.linalg.solve(b, forcing)
    p_nodes = sol.node_pressures(ss * (zw @ h))
    names = tuple(br.name for br in net.branches)
    idx = [names.index(n) for n in branches]
    plan = system.plan
    pi = p_nodes[..., [plan.branch_inlets[k] for k in idx], :]
    po = p_nodes[..., [plan.branch_outlets[k] for k in idx], :]
    yii, yio, yoi, yoo = (y[..., idx, None] for y in sol.branch_parameters)
    q_in = yii * pi + yio * po
    q_out = -(yoi * pi + yoo * po)
    empty = np.zeros(sd.shape + (0, len(mech.road_names)), dtype=np.complex128)
    return FrequencyResponse(_readonly(s), mech.dof_names, mech.road_names, net.all_nodes,
                             tuple(branches), (), _readonly(h), _readonly(p_nodes), _readonly(q_in),
                             _readonly(q_out), _readonly(empty), net.aliases)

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
                 band: tuple[float, float], *, peak_band: tuple[float, float] = PEAK_BAND
                 ) -> tuple[Mapping[str, np.ndarray], ...]:
    """Road metrics of every design of a batch, for each road input PSD matrix.

    Parameters
    ----------
    batch : DesignBatch
    f : numpy.ndarray
        Frequencies in Hz, ``(nfreq,)`` (e.g. :func:`hiirs.energy.power.log_grid`).
    psds : sequence of numpy.ndarray
        Road input PSD matrices, each ``(nfreq, n_road, n_road)``.
    metrics : sequence of str
        Road metric names (:func:`hiirs.sweep.metrics.check_metric`).
    band : tuple of float
        RMS and power band in Hz.
    peak_band : tuple of float, optional
        Band of the ``*_peak_hz`` metrics (default :data:`PEAK_BAND`).

    Returns
    -------
    tuple of Mapping
        One per road: metric name -> ``(n_design,)`` read-only array.

    Raises
    ------
    ConfigError
        For a power metric of a configuration without a motor-generator.
    """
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
    flows = [i for b, i, st in parsed.values() if b == "flow" and st is not None]
    resp = batch_response(system, f, tuple(dict.fromkeys(motors + flows)))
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
