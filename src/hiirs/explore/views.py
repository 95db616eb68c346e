"""The linear views of a design, computed by the functions the commands call.

* the body accelerations' frequency response of the HIIRS and the traditional car, as
  ``hiirs frf --kind acceleration`` computes it (:func:`hiirs.system.frequency_response`
  on a :class:`~hiirs.numerics.grid.FrequencyGrid` over ``cli.frf_band``);
* the certified modes of both cars (:func:`hiirs.modal.modal_analysis` on the modal region
  of ``hiirs modes``);
* over speed on an ISO 8608 class: the RMS responses of ``hiirs road`` (:func:`road_transfer`,
  :func:`road_response`) and the harvested power of ``hiirs power`` (:func:`road_mean_powers`).

Each view is a JSON-ready dict of SI numbers with their units; the names of the series are
those of the commands' CSV columns and JSON keys.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from hiirs import defaults
from hiirs.analysis.random_response import kmh_to_ms, road_response, road_transfer
from hiirs.config import Config, build_model, build_system, build_traditional
from hiirs.config.plausible import check_physical
from hiirs.energy import road_mean_powers
from hiirs.errors import ConfigError, HiirsError
from hiirs.modal import DEFAULT_MODAL_REGION, modal_analysis
from hiirs.numerics.grid import FrequencyGrid, union_band
from hiirs.output import unit_text
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.statlin.fixedpoint import statistical_linearisation
from hiirs.system import frequency_response

__all__ = ["BODY_ROLES", "FRF_POINTS", "ROAD_POINTS", "MAX_SPEEDS", "frf_grid", "frf_view", "modes_view",
           "road_view", "systems", "check_speeds", "statlin_estimate"]

#: body roles whose accelerations are shown (rotations in rad/s^2 per m of road)
BODY_ROLES = ("heave", "roll", "pitch")
#: frequencies of the response plot (log-spaced over ``cli.frf_band``, as ``hiirs frf --points``)
FRF_POINTS = 300
#: frequencies of the road and power integrals (``hiirs road/power --points``)
ROAD_POINTS = 300
#: most speeds of one request
MAX_SPEEDS = 40


def systems(cfg: Config):
    """The HIIRS and the traditional car of a configuration (``--suspension hiirs|traditional``).

    Parameters
    ----------
    cfg : Config

    Returns
    -------
    dict
        ``"hiirs"`` and ``"traditional"`` -> CoupledSystem.
    """
    return {"hiirs": build_system(cfg), "traditional": build_traditional(cfg)}


def frf_grid(points: int = FRF_POINTS) -> FrequencyGrid:
    """The grid of ``hiirs frf --points <points>`` with its default band and spacing.

    Parameters
    ----------
    points : int

    Returns
    -------
    FrequencyGrid
    """
    spacing = "log" if defaults.get("cli.frf_spacing") == "log" else "linear"
    return FrequencyGrid.from_band(defaults.get("cli.frf_band"), points, spacing, key="--f-min")


def frf_view(cars: dict, grid: FrequencyGrid) -> dict:
    """Body accelerations per unit road displacement of each car, magnitude and phase.

    Parameters
    ----------
    cars : dict
        ``"hiirs"`` / ``"traditional"`` -> CoupledSystem.
    grid : FrequencyGrid

    Returns
    -------
    dict
        ``f_hz`` and ``series``: one per car, body DOF and road input, named as the columns of
        ``hiirs frf --kind acceleration`` (``y_b_acc/left``) with ``abs`` and ``deg``.
    """
    series = []
    for car, system in cars.items():
        mech = system.mechanics
        resp = frequency_response(system, grid.s)
        for role in BODY_ROLES:
            for i in mech.role_indices(role):
                name = mech.dof_names[i]
                unit = ("rad/m" if role != "heave" else "m/m") + "/s^2"
                h = resp.dof(name, "acceleration")
                for j, road in enumerate(resp.road_names):
                    series.append({"suspension": car, "dof": name, "role": role, "road": road,
                                   "name": f"{name}_acc/{road}", "unit": unit,
                                   "abs": np.abs(h[:, j]), "deg": np.degrees(np.angle(h[:, j]))})
    return {"f_hz": grid.f, "unit_f": "Hz", "series": series}


def modes_view(cars: dict, executor=None) -> dict:
    """The certified modes of each car, as ``hiirs modes --json`` has them, and what is not certified.

    Parameters
    ----------
    cars : dict
        ``"hiirs"`` / ``"traditional"`` -> CoupledSystem.
    executor : concurrent.futures.Executor, optional
        Where each analysis's two halves run, the complex region and the real-axis search
        (``modal_analysis(executor=)``; the same results), the cars' analyses queued at once
        (a thread each). Default None: here, one car after the other.

    Returns
    -------
    dict
        ``suspensions``: car -> the modal analysis as a dict with ``holds``; ``warnings``: one line
        for each count that is not certified (the page shows them).
    """
    def analysis(system):
        return modal_analysis(system, DEFAULT_MODAL_REGION, executor=executor)

    if executor is None:
        results = [analysis(system) for system in cars.values()]
    else:   # every car's tasks queued at once: a short one runs while a long one is under way
        with ThreadPoolExecutor(len(cars), thread_name_prefix="hiirs-modes-car") as threads:
            results = list(threads.map(analysis, cars.values()))
    out, warnings = {}, []
    for car, res in zip(cars, results):
        d = res.to_dict()
        d["holds"] = bool(res.holds)
        d["real_certified"] = res.real_certified
        out[car] = d
        c = res.certificate
        if not res.holds:
            warnings.append(f"{car}: the eigenvalue count is NOT certified: found {c.found}, expected "
                            f"{c.expected}: {c.note}")
        elif res.real_certified is False:
            warnings.append(f"{car}: the list of real eigenvalues is NOT certified complete: "
                            f"{res.real_certificate.note}")
    return {"suspensions": out, "warnings": warnings, "region": DEFAULT_MODAL_REGION.to_dict()}


def check_speeds(speeds, key: str = "speeds") -> list[float]:
    """Speeds in km/h from a request: a non-empty list of at most :data:`MAX_SPEEDS` positive numbers.

    Parameters
    ----------
    speeds : object
        As the request gives them.
    key : str
        Their name in an error message.

    Returns
    -------
    list of float
    """
    if not isinstance(speeds, list) or not speeds or len(speeds) > MAX_SPEEDS:
        given = f"{len(speeds)} speeds" if isinstance(speeds, list) else speeds
        raise ConfigError(key, given, f"a list of 1 to {MAX_SPEEDS} speeds in km/h")
    return [check_physical(key, v, "speed") for v in speeds]


def road_view(cfg: Config, cars: dict, road_class: str, speeds_kmh: list[float],
              points: int = ROAD_POINTS) -> dict:
    """RMS responses of both cars and the harvested power over speed on one ISO 8608 class.

    Parameters
    ----------
    cfg : Config
    cars : dict
        ``"hiirs"`` / ``"traditional"`` -> CoupledSystem.
    road_class : str
        ``"A"`` .. ``"H"``.
    speeds_kmh : list of float
    points : int
        Frequencies of ``hiirs road --points`` and ``hiirs power --points``.

    Returns
    -------
    dict
        ``speeds_kmh``; ``rms``: car -> quantity -> list over speed (``hiirs road --json``
        ``values``) with ``units``; ``power``: the ``hiirs power --json`` results over speed.
    """
    spectrum = road_spectrum(cfg.road, road_class)
    coh = coherence_model(cfg.road, None)
    band = cfg.analysis.band
    peak_band = defaults.get("road.peak_band")
    grid = FrequencyGrid.from_band(union_band(band, peak_band), points)
    strokes = {name: spec.stroke for name, spec in cfg.cylinders}
    speeds_ms = [kmh_to_ms(v, "speeds") for v in speeds_kmh]
    rms, units = {}, {}
    for car, system in cars.items():
        transfer = road_transfer(system, grid)
        rows = [road_response(transfer, spectrum, coh, v, band=band, peak_band=peak_band,
                              strokes={k: s for k, s in strokes.items() if k in transfer.cylinders}).to_dict()
                for v in speeds_ms]
        rms[car] = {q: [r["values"][q] for r in rows] for q in rows[0]["values"]}
        units[car] = {q: unit_text(u) for q, u in rows[0]["units"].items()}
    power_grid = FrequencyGrid.from_band(band, points)
    power = [p.to_dict() for p in road_mean_powers(cars["hiirs"], spectrum, coh, speeds_ms, power_grid)]
    return {"road_class": road_class, "coherence": cfg.road.coherence, "band_hz": list(band),
            "speeds_kmh": speeds_kmh, "rms": rms, "units": units,
            "power": {"total_harvested_w": [p["total_harvested_w"] for p in power],
                      "total_input_w": [p["total_input_w"] for p in power], "results": power}}


def statlin_estimate(cfg: Config, road_class: str, speed_kmh: float) -> dict:
    """The statistical linearisation's estimate of a run (``hiirs road --linearisation statistical``).

    Parameters
    ----------
    cfg : Config
    road_class : str
    speed_kmh : float

    Returns
    -------
    dict
        The fixed point as ``hiirs road --json`` reports it (harvested power, RMS body
        accelerations, mean pressures, valves), or ``{"error": line}`` when it has none.
    """
    try:
        fp = statistical_linearisation(build_model(cfg), road_spectrum(cfg.road, road_class),
                                       coherence_model(cfg.road, None), kmh_to_ms(speed_kmh, "speed"),
                                       band=cfg.analysis.band)
    except HiirsError as exc:
        return {"error": " ".join(str(exc).split())}
    return {"speed_kmh": speed_kmh, "road_class": road_class, **fp.to_dict()}
