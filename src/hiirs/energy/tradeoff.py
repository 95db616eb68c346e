"""Trade-off studies: harvested power against load resistance and against ride comfort.

A design variable is changed with :func:`dataclasses.replace` on the elements and the
network is rebuilt; for every design value the frequency response is computed at all
frequencies at once and the mean powers and RMS accelerations follow from it (a Python
loop runs over the few design values only). Plots are PNG files (matplotlib, Agg backend)
written atomically.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from hiirs import paperdata
from hiirs.elements.accumulator import Accumulator
from hiirs.elements.motor import MotorGenerator
from hiirs.energy.power import DEFAULT_BAND, _check_band, _readonly, log_grid, mean_power, power_spectra
from hiirs.errors import ConfigError, ModelError
from hiirs.io import atomic_write_bytes
from hiirs.network.graph import Branch, Network, Shunt
from hiirs.system.coupled import CoupledSystem
from hiirs.system.response import frequency_response

__all__ = [
    "PARAMETERS",
    "TradeoffResult",
    "Table7",
    "TABLE7_PAPER_W",
    "TABLE7_CONCLUSION_W",
    "replace_elements",
    "with_design",
    "tradeoff_study",
    "plot_power_vs_load",
    "plot_power_vs_comfort",
    "table7",
]

#: Design variables understood by :func:`with_design`.
PARAMETERS = ("load_resistance", "displacement", "accumulator_pressure_scale")

#: Table 7 of the paper (W) at 36, 72, 108 km/h on a Class C road.
TABLE7_PAPER_W = paperdata.TABLE7_POWER_W
#: The same quantities as printed in the paper's conclusion (inconsistent with Table 7).
TABLE7_CONCLUSION_W = paperdata.CONCLUSION_POWER_W


def replace_elements(system: CoupledSystem, kind: type, change: Callable[[object], object]
                     ) -> CoupledSystem:
    """Copy of ``system`` with every network element of type ``kind`` replaced.

    Parameters
    ----------
    system : CoupledSystem
        Must have a network.
    kind : type
        Element class (``MotorGenerator``, ``Accumulator``, …).
    change : callable
        ``element -> new element`` (e.g. ``lambda m: dataclasses.replace(m, load_resistance=5)``).

    Returns
    -------
    CoupledSystem
    """
    net = system.network
    if net is None:
        raise ModelError("this system has no hydraulic network")
    found = False

    def sub(el):
        nonlocal found
        if isinstance(el, kind):
            found = True
            return change(el)
        return el

    branches = tuple(Branch(b.name, sub(b.element), b.inlet, b.outlet) for b in net.branches)
    shunts = tuple(Shunt(x.name, sub(x.element), x.node) for x in net.shunts)
    if not found:
        raise ModelError(f"the network has no element of type {kind.__name__}")
    new = Network(net.ports, net.nodes, branches, shunts, net.aliases)
    return CoupledSystem(system.mechanics, new, system.chambers)


def with_design(system: CoupledSystem, parameter: str, value: float) -> CoupledSystem:
    """Set one design variable on every motor or accumulator.

    Parameters
    ----------
    system : CoupledSystem
        System with a hydraulic network containing the elements to change (not modified).
    parameter : {"load_resistance", "displacement", "accumulator_pressure_scale"}
        ``load_resistance`` R_e in Ω and ``displacement`` D in m³/rev of every motor;
        ``accumulator_pressure_scale`` multiplies the mean working pressure of every
        accumulator (dimensionless; each must stay at or above its pre-charge).
    value : float
        New value (Ω, m³/rev) or scale factor.

    Returns
    -------
    CoupledSystem
        A copy of ``system`` with the changed elements.

    Raises
    ------
    ConfigError
        For an unknown ``parameter`` or an invalid element value.
    ModelError
        If the system has no network or no element of the needed type.
    """
    if parameter == "load_resistance":
        return replace_elements(system, MotorGenerator, lambda m: replace(m, load_resistance=value))
    if parameter == "displacement":
        return replace_elements(system, MotorGenerator, lambda m: replace(m, displacement=value))
    if parameter == "accumulator_pressure_scale":
        return replace_elements(system, Accumulator,
                                lambda a: replace(a, mean_pressure=a.mean_pressure * value))
    raise ConfigError("tradeoff.parameter", parameter, f"one of {PARAMETERS}")


@dataclass(frozen=True, eq=False)
class TradeoffResult:
    """Harvested power and comfort for a sweep of one design variable.

    Attributes
    ----------
    parameter : str
    values : numpy.ndarray
        Design values, ``(n,)``.
    harvested : numpy.ndarray
        Total ``R_e E[I²]`` in W, ``(n,)``.
    road_input : numpy.ndarray
        Power put in by the road in W, ``(n,)``.
    rms_bounce : numpy.ndarray
        RMS body bounce acceleration in m/s², ``(n,)``.
    rms_roll : numpy.ndarray
        RMS body roll acceleration in rad/s², ``(n,)``.
    band : tuple of float
    speed : float
    """

    parameter: str
    values: np.ndarray
    harvested: np.ndarray
    road_input: np.ndarray
    rms_bounce: np.ndarray
    rms_roll: np.ndarray
    band: tuple[float, float]
    speed: float

    @property
    def efficiency(self) -> np.ndarray:
        """``harvested / road_input``, ``(n,)``."""
        return self.harvested / self.road_input

    @property
    def optimum(self) -> tuple[float, float]:
        """``(value, harvested)`` at the largest harvested power among the design values."""
        k = int(np.argmax(self.harvested))
        return float(self.values[k]), float(self.harvested[k])


def tradeoff_study(system: CoupledSystem, parameter: str, values: Sequence[float], spectrum,
                   coherence, speed: float, *, band: tuple[float, float] = DEFAULT_BAND,
                   n_freq: int = 1500, bounce: str = "y_b", roll: str = "theta") -> TradeoffResult:
    """Sweep a design variable (see :func:`with_design`).

    Parameters
    ----------
    system : CoupledSystem
    parameter : str
    values : sequence of float
    spectrum, coherence : road spectrum and coherence model
    speed : float
        m/s.
    band : tuple of float
        Hz, for both the mean power and the RMS accelerations.
    n_freq : int
        Log-spaced frequencies in the band.
    bounce, roll : str
        Degree-of-freedom names of the body bounce and roll.

    Returns
    -------
    TradeoffResult
    """
    from hiirs.road import input_psd_matrix
    from hiirs.spectra import band_rms, response_psd

    band = _check_band(band)
    vals = np.asarray(values, dtype=float)
    if vals.ndim != 1 or vals.size == 0:
        raise ConfigError("tradeoff.values", values, "a non-empty 1-D sequence of numbers")
    f = log_grid(band, n_freq)
    s = 2j * np.pi * f
    psd = input_psd_matrix(spectrum, coherence, speed, f)
    out = np.zeros((4, vals.size))
    for i, v in enumerate(vals):
        sys_i = with_design(system, parameter, float(v))
        resp = frequency_response(sys_i, s)
        res = mean_power(power_spectra(sys_i, f, psd, resp), band)
        acc = np.stack([resp.dof(bounce, "acceleration"), resp.dof(roll, "acceleration")], axis=1)
        rms = band_rms(f, response_psd(acc, psd), band)
        out[:, i] = res.total_harvested, res.total_input, rms[0], rms[1]
    return TradeoffResult(parameter, _readonly(vals), *(_readonly(x) for x in out), band,
                          float(speed))


_LABELS = {"load_resistance": "load resistance $R_e$ (Ω)",
           "displacement": "motor displacement $D$ (cm³/rev)",
           "accumulator_pressure_scale": "accumulator mean pressure scale (–)"}


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    return buf.getvalue()


def _xvals(r: TradeoffResult) -> np.ndarray:
    return r.values * 1e6 if r.parameter == "displacement" else r.values


def plot_power_vs_load(result: TradeoffResult, path) -> None:
    """PNG: harvested power against the swept variable, the optimum marked.

    Parameters
    ----------
    result : TradeoffResult
        Usually a ``load_resistance`` sweep.
    path : str or os.PathLike
        Output file, written atomically.
    """
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = Figure(figsize=(6, 4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    x = _xvals(result)
    ax.plot(x, result.harvested, "o-", label="harvested power")
    v, p = result.optimum
    vx = v * 1e6 if result.parameter == "displacement" else v
    ax.plot([vx], [p], "r*", ms=14, label=f"optimum {vx:.3g}: {p:.3g} W")
    if result.parameter == "load_resistance":
        ax.set_xscale("log")
    ax.set_xlabel(_LABELS.get(result.parameter, result.parameter))
    ax.set_ylabel("mean harvested power (W)")
    ax.set_title(f"{result.speed * 3.6:.0f} km/h, band {result.band[0]:g}–{result.band[1]:g} Hz")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    atomic_write_bytes(path, _png(fig))


def plot_power_vs_comfort(results: Sequence[TradeoffResult], path) -> None:
    """PNG: harvested power against RMS bounce and roll acceleration, one curve per sweep.

    Parameters
    ----------
    results : sequence of TradeoffResult
    path : str or os.PathLike
        Output file, written atomically.
    """
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = Figure(figsize=(10, 4))
    FigureCanvasAgg(fig)
    axes = [fig.add_subplot(1, 2, k + 1) for k in range(2)]
    for r in results:
        for ax, rms in zip(axes, (r.rms_bounce, r.rms_roll)):
            ax.plot(rms, r.harvested, "o-", label=r.parameter)
            ax.annotate(f"{_xvals(r)[0]:.3g}", (rms[0], r.harvested[0]), fontsize=7)
            ax.annotate(f"{_xvals(r)[-1]:.3g}", (rms[-1], r.harvested[-1]), fontsize=7)
    axes[0].set_xlabel("RMS bounce acceleration (m/s²)")
    axes[1].set_xlabel("RMS roll acceleration (rad/s²)")
    for ax in axes:
        ax.set_ylabel("mean harvested power (W)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    atomic_write_bytes(path, _png(fig))


@dataclass(frozen=True, eq=False)
class Table7:
    """Mean harvested power on a Class C road next to the paper's Table 7.

    Attributes
    ----------
    speeds_kmh : tuple of float
    computed_w : numpy.ndarray
        ``(3,)`` total ``R_e E[I²]`` in W.
    paper_w, conclusion_w : tuple of float
        Table 7 and the conclusion's values (they disagree at 72 and 108 km/h).
    band : tuple of float
    """

    speeds_kmh: tuple[float, ...]
    computed_w: np.ndarray
    paper_w: tuple[float, ...]
    conclusion_w: tuple[float, ...]
    band: tuple[float, float]

    @property
    def relative_difference(self) -> np.ndarray:
        """``computed / paper − 1`` against Table 7, ``(3,)``."""
        return self.computed_w / np.asarray(self.paper_w) - 1.0

    @property
    def paper_inconsistency(self) -> np.ndarray:
        """``conclusion / Table 7 − 1`` (nonzero at 72 and 108 km/h), ``(3,)``."""
        return np.asarray(self.conclusion_w) / np.asarray(self.paper_w) - 1.0

    def to_dict(self) -> dict:
        """Plain dictionary of the table."""
        return {"speeds_kmh": list(self.speeds_kmh), "band_hz": list(self.band),
                "computed_w": [float(x) for x in self.computed_w],
                "table7_w": list(self.paper_w), "conclusion_w": list(self.conclusion_w),
                "relative_difference": [float(x) for x in self.relative_difference],
                "paper_inconsistency": [float(x) for x in self.paper_inconsistency],
                "note": "the paper's conclusion gives 416.40/656.90 W where its Table 7 "
                        "gives 417.39/655.90 W (abstract: 417.40 W)"}


def table7(system: CoupledSystem, *, band: tuple[float, float] = DEFAULT_BAND,
           track: float = 1.8, n_freq: int = 4000, coherence=None) -> Table7:
    """Mean harvested power on an ISO 8608 Class C road at 36, 72, 108 km/h.

    Parameters
    ----------
    system : CoupledSystem
    band : tuple of float
        Hz; default 0.5–50 Hz.
    track : float
        Wheel track L in m for the isotropic coherence of Eq. (54) (2 × 0.9 m).
    n_freq : int
    coherence : coherence model, optional
        Overrides the isotropic coherence.

    Returns
    -------
    Table7
    """
    from hiirs.energy.power import road_mean_power
    from hiirs.road import IsotropicCoherence, RoadSpectrum

    spec = RoadSpectrum.iso8608("C")
    coh = coherence if coherence is not None else IsotropicCoherence(track, spec.waviness)
    speeds = (36.0, 72.0, 108.0)
    p = np.array([road_mean_power(system, spec, coh, v / 3.6, band=band, n_freq=n_freq)
                  .total_harvested for v in speeds])
    return Table7(speeds, _readonly(p), TABLE7_PAPER_W, TABLE7_CONCLUSION_W, _check_band(band))
