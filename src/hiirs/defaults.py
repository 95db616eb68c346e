"""The defaults of the analyses: one registry keyed ``"module.name"``, read at call time.

Every default an analysis, a command or the report falls back on when not told otherwise
is here (as python-control's ``config.defaults``): a function reads
``defaults.get("frequency.band")`` when called, so :func:`set_defaults` (or the context
manager :func:`defaults_set`) changes what every later call uses, and
:func:`reset_defaults` restores the values below.

Keys
----
``frequency.band``
    Band in Hz of the energy analyses and of the default grid (the paper's range of
    validity, section 3.2.2).
``frequency.points``
    Points of the default log grid over ``frequency.band`` (mean powers, road responses).
``road.peak_band``
    Band in Hz searched for the heave and roll "natural frequency" (PSD peak).
``road.figure_points``
    Points of the grid of the road-response figures (Figures 7-9).
``energy.tradeoff_points``
    Points of the grid of a design-variable sweep of the mean power.
``calibration.power_points``, ``calibration.metric_points``
    Points of the grids of a calibration target's harvested powers and of the
    sensitivity study's headline metrics.
``cli.frf_band``, ``cli.frf_points``, ``cli.frf_spacing``
    Grid options of ``hiirs frf``; ``cli.frf_plot_points``: points of its plot at most.
``cli.road_points``, ``cli.power_points``
    ``--points`` of ``hiirs road`` and ``hiirs power``.
``report.frf_band``, ``report.frf_points``
    Grid of the report's transfer-function figure.
``report.power_points``, ``report.tradeoff_points``
    Points of the grids of the report's Table 7 powers and of its design-variable sweeps.
``report.design_metric_points``
    Points of the grid of the design section's harvested-power metric.
``report.sensitivity_points``
    Points of the grid of the report's sensitivity study.
``report.design_frf_f_max``, ``report.design_frf_points``
    Upper end (capped to the analysis band) and points of the design section's FRF.
``report.design_power_points``
    Points of the design section's harvested-power spectrum.
``simulation.output_step``
    Output and road-record step in s of a simulation: ``hiirs simulate --dt``, a
    synthesised road's record, ``validate-linear``'s runs, a campaign's ``[simulation] dt``,
    the explorer's runs and the report's power trace.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from types import MappingProxyType

from hiirs.errors import ConfigError

__all__ = ["DEFAULTS", "get", "set_defaults", "reset_defaults", "defaults_set", "current"]

#: The registry's initial values (read-only); :func:`current` gives those in force.
DEFAULTS: Mapping[str, object] = MappingProxyType({
    "frequency.band": (0.5, 50.0),
    "frequency.points": 4000,
    "road.peak_band": (0.5, 4.0),
    "road.figure_points": 2000,
    "energy.tradeoff_points": 1500,
    "cli.frf_band": (0.1, 50.0),
    "cli.frf_points": 1000,
    "cli.frf_spacing": "log",
    "cli.frf_plot_points": 2000,
    "cli.road_points": 4000,
    "cli.power_points": 4000,
    "calibration.power_points": 1500,
    "calibration.metric_points": 1500,
    "report.frf_band": (0.1, 50.0),
    "report.frf_points": 1200,
    "report.power_points": 3000,
    "report.tradeoff_points": 800,
    "report.design_metric_points": 1500,
    "report.sensitivity_points": 1200,
    "report.design_frf_f_max": 30.0,
    "report.design_frf_points": 600,
    "report.design_power_points": 2000,
    "simulation.output_step": 1e-3,
})

_values: dict[str, object] = dict(DEFAULTS)


def _known(key: str) -> str:
    if key not in DEFAULTS:
        raise ConfigError(key, key, f"a key of hiirs.defaults ({', '.join(sorted(DEFAULTS))})")
    return key


def get(key: str) -> object:
    """The value in force of a default.

    Parameters
    ----------
    key : str
        ``"module.name"``, one of :data:`DEFAULTS`.

    Returns
    -------
    object
        The value (set by :func:`set_defaults`, else the initial one).

    Raises
    ------
    ConfigError
        For an unknown key.
    """
    return _values[_known(key)]


def current() -> Mapping[str, object]:
    """Every default in force, read-only.

    Returns
    -------
    Mapping
        Key to value.
    """
    return MappingProxyType(dict(_values))


def set_defaults(values: Mapping[str, object]) -> None:
    """Change defaults for every later call (until :func:`reset_defaults`).

    Parameters
    ----------
    values : Mapping
        Key (``"module.name"``) to new value; every key must be known.

    Raises
    ------
    ConfigError
        For an unknown key (nothing is changed then).
    """
    for key in values:
        _known(key)
    _values.update(values)


def reset_defaults() -> None:
    """Restore every default to its initial value (:data:`DEFAULTS`)."""
    _values.clear()
    _values.update(DEFAULTS)


@contextmanager
def defaults_set(values: Mapping[str, object]) -> Iterator[None]:
    """Change defaults inside a ``with`` block, restoring those in force before on exit.

    Parameters
    ----------
    values : Mapping
        Key (``"module.name"``) to value, as for :func:`set_defaults`.

    Yields
    ------
    None
    """
    saved = dict(_values)
    set_defaults(values)
    try:
        yield
    finally:
        _values.clear()
        _values.update(saved)
