"""Mean powers over a frequency band: the integrals of :class:`~hiirs.energy.PowerSpectra`.

Every mean power in W is the band integral (:func:`hiirs.energy.band.band_integral`) of
its density; dissipation is also summed by energy category (the category each element
type declares, plus the motor's losses, its internal and load resistances and the tyre
and suspension dampers).

Shapes: for one design every per-element entry is a float and every per-tyre, per-port
or per-motor entry a vector; for a batched system (design axis ``D``) each carries ``D``
in front (``D + (n_motor,)``, and arrays of shape ``D`` in the mappings).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from hiirs.elements.declaration import ENERGY_CATEGORIES
from hiirs.energy.band import band_integral, readonly
from hiirs.numerics.arrays import check_finite_response
from hiirs.numerics.grid import FrequencyGrid, resolve_grid
from hiirs.energy.power import MOTOR_CATEGORY, PowerSpectra, power_spectra
from hiirs.system.coupled import CoupledSystem
from hiirs.system.response import frequency_response

__all__ = ["PowerResult", "mean_power", "road_mean_power", "road_mean_powers"]

#: Categories listed in :attr:`PowerResult.categories` even when nothing dissipates there.
_ALWAYS_LISTED = tuple(c for c in ENERGY_CATEGORIES if c not in (MOTOR_CATEGORY, "compliances"))


def _scalar(v):
    """A float for one design, a read-only array of shape ``D`` for a batch."""
    a = np.asarray(v, dtype=float)
    return float(a) if a.ndim == 0 else readonly(a)


def _floats(v):
    """JSON form: a float, or nested lists of floats for a batch."""
    a = np.asarray(v, dtype=float)
    return float(a) if a.ndim == 0 else a.tolist()


@dataclass(frozen=True, eq=False)
class PowerResult:
    """Mean powers in W over a frequency band.

    ``D`` is the design axis (``()`` for one design, then every "float" is a Python float).

    Attributes
    ----------
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz.
    harvested : numpy.ndarray
        ``R_e E[I²]`` per motor, ``D + (n_motor,)``.
    internal : numpy.ndarray
        ``R_in E[I²]`` per motor, ``D + (n_motor,)``.
    motor_loss : numpy.ndarray
        Hydraulic power absorbed by each motor less ``(R_e + R_in) E[I²]``.
    road_input : numpy.ndarray
        Power from the road through each tyre, ``D + (n_road,)``.
    tyre_damping : numpy.ndarray
        ``D + (n_road,)``.
    suspension_damping : float or numpy.ndarray
        Shape ``D``.
    hydraulic_input : numpy.ndarray
        Per port, ``D + (n_port,)``.
    branch : Mapping[str, float]
        Power absorbed by every series element, by branch name (arrays ``D`` for a batch).
    shunt : Mapping[str, float]
        Power drawn by every shunt, by shunt name.
    categories : Mapping[str, float]
        Dissipation summed by kind: ``"pipelines"``, ``"valves"``, ``"leakage"``,
        ``"accumulator_valves"``, ``"compliances"`` (the element types' energy categories,
        compliances only when nonzero), ``"motor_losses"``, ``"internal_resistance"``,
        ``"load_resistance"``, ``"tyre_damping"``, ``"suspension_damping"``.
    motor_names : tuple of str
    """

    band: tuple[float, float]
    harvested: np.ndarray
    internal: np.ndarray
    motor_loss: np.ndarray
    road_input: np.ndarray
    tyre_damping: np.ndarray
    suspension_damping: float
    hydraulic_input: np.ndarray
    branch: dict
    shunt: dict
    categories: dict
    motor_names: tuple[str, ...]

    @property
    def total_harvested(self):
        """Electrical power in every load resistance, W (shape ``D``)."""
        return _scalar(np.sum(self.harvested, axis=-1))

    @property
    def total_input(self):
        """Power taken from the vehicle vibration (put in by the road), W (shape ``D``)."""
        return _scalar(np.sum(self.road_input, axis=-1))

    @property
    def total_dissipated(self):
        """Sum of every entry of :attr:`categories`, W (equals :attr:`total_input`)."""
        return _scalar(sum(self.categories.values()))

    @property
    def efficiency(self):
        """Harvesting efficiency: load power over road input power (dimensionless)."""
        h, t = np.asarray(self.total_harvested), np.asarray(self.total_input)
        return _scalar(np.where(t > 0, h / np.where(t > 0, t, 1.0), 0.0))

    @property
    def hydraulic_efficiency(self):
        """Load power over the power the cylinders put into the circuit."""
        h, t = np.asarray(self.total_harvested), np.sum(self.hydraulic_input, axis=-1)
        return _scalar(np.where(t > 0, h / np.where(t > 0, t, 1.0), 0.0))

    def to_dict(self) -> dict:
        """Plain JSON-serialisable dictionary (floats and lists; nested lists for a batch)."""
        return {
            "band_hz": list(self.band),
            "motors": list(self.motor_names),
            "harvested_w": _floats(self.harvested),
            "total_harvested_w": _floats(self.total_harvested),
            "internal_resistance_w": _floats(self.internal),
            "motor_loss_w": _floats(self.motor_loss),
            "road_input_w": _floats(self.road_input),
            "total_input_w": _floats(self.total_input),
            "tyre_damping_w": _floats(self.tyre_damping),
            "suspension_damping_w": _floats(self.suspension_damping),
            "hydraulic_input_w": _floats(self.hydraulic_input),
            "branch_w": {k: _floats(v) for k, v in self.branch.items()},
            "shunt_w": {k: _floats(v) for k, v in self.shunt.items()},
            "categories_w": {k: _floats(v) for k, v in self.categories.items()},
            "total_dissipated_w": _floats(self.total_dissipated),
            "efficiency": _floats(self.efficiency),
            "hydraulic_efficiency": _floats(self.hydraulic_efficiency),
        }

    def _entries(self) -> list[tuple[str, str, object, str]]:
        """``(group, name, value, unit)`` of every mean power (values of shape ``D``)."""
        out = []
        for group, arr in (("harvested", self.harvested), ("internal_resistance", self.internal),
                           ("motor_loss", self.motor_loss)):
            out += [(group, m, _scalar(np.asarray(arr)[..., k]), "W") for k, m in enumerate(self.motor_names)]
        for group, arr, what in (("road_input", self.road_input, "tyre"), ("tyre_damping", self.tyre_damping, "tyre"),
                                 ("hydraulic_input", self.hydraulic_input, "port")):
            arr = np.asarray(arr)
            out += [(group, f"{what} {k}", _scalar(arr[..., k]), "W") for k in range(arr.shape[-1])]
        out.append(("suspension_damping", "total", self.suspension_damping, "W"))
        out += [("branch", k, v, "W") for k, v in self.branch.items()]
        out += [("shunt", k, v, "W") for k, v in self.shunt.items()]
        out += [("category", k, v, "W") for k, v in self.categories.items()]
        out += [("total", "harvested", self.total_harvested, "W"), ("total", "input", self.total_input, "W"),
                ("total", "dissipated", self.total_dissipated, "W"),
                ("efficiency", "load / road input", self.efficiency, "1"),
                ("efficiency", "load / hydraulic input", self.hydraulic_efficiency, "1")]
        return out

    def to_dataframe(self):
        """Every mean power as a table (needs ``pip install hiirs[io]``).

        Returns
        -------
        pandas.DataFrame
            Index ``(group, name)`` — groups ``harvested``, ``internal_resistance``,
            ``motor_loss`` (by motor), ``road_input``, ``tyre_damping``,
            ``hydraulic_input``, ``suspension_damping``, ``branch``, ``shunt``,
            ``category``, ``total``, ``efficiency`` — and ``(design, group, name)`` for a
            batch; columns ``value`` and ``unit`` (W, or 1 for an efficiency).

        Raises
        ------
        hiirs.output.frames.MissingDependencyError
            Without pandas.
        """
        from hiirs.output.frames import require

        pd = require("pandas", "PowerResult.to_dataframe()")
        entries = self._entries()
        shape = np.shape(self.total_input)
        if not shape:
            idx = pd.MultiIndex.from_tuples([(g, n) for g, n, _, _ in entries], names=["group", "name"])
            df = pd.DataFrame({"value": [float(v) for _, _, v, _ in entries],
                               "unit": [u for _, _, _, u in entries]}, index=idx)
        else:
            rows = [(d, g, n, float(np.asarray(v)[d]), u) for d in np.ndindex(shape) for g, n, v, u in entries]
            rows = [(d[0] if len(d) == 1 else d, g, n, v, u) for d, g, n, v, u in rows]
            df = pd.DataFrame(rows, columns=["design", "group", "name", "value", "unit"]).set_index(
                ["design", "group", "name"])
        df.attrs["band_hz"] = tuple(self.band)
        return df

    def _repr_html_(self) -> str:
        """Totals, efficiencies, power per motor and dissipation by kind (a bar chart for one design)."""
        from hiirs.output import html

        entries = self._entries()
        head = [(f"{g}: {n}", v, u) for g, n, v, u in entries if g in ("total", "efficiency", "harvested")]
        cats = [(n, v, u) for g, n, v, u in entries if g == "category"]
        parts = [html.table([("band", f"{html.number(self.band[0], 4)} .. {html.number(self.band[1], 4)} Hz")]
                            + head, caption="mean power"),
                 html.table(cats, header=("dissipated in", "mean power", "unit"), caption="by kind")]
        if not np.shape(self.total_input) and cats:
            from hiirs.output.plotting import new_figure

            fig = new_figure((4.5, 0.3 * len(cats) + 1.0))
            ax = fig.add_subplot()
            ax.barh([n for n, _, _ in cats], [float(v) for _, v, _ in cats], color="tab:orange")
            ax.invert_yaxis()
            ax.set_xlabel("mean power [W]")
            ax.tick_params(labelsize=7)
            fig.tight_layout()
            parts.append(html.figure(fig, "dissipation by kind"))
        return html.block("PowerResult", *parts)


def mean_power(spectra: PowerSpectra, band: tuple[float, float] | None = None) -> PowerResult:
    """Integrate power densities over a band (trapezoidal rule, edges interpolated).

    Parameters
    ----------
    spectra : PowerSpectra
        Densities on a grid covering ``band`` (one design or a batch).
    band : tuple of float, optional
        ``(f_lo, f_hi)`` in Hz inside the grid of ``spectra``; default the grid's band.

    Returns
    -------
    PowerResult
        Shapes as described there (``D`` of ``spectra`` in front).
    """
    grid, band = resolve_grid(spectra.f, band)  # one grid: its band rule is computed once
    sp = spectra

    def integ(a):
        return band_integral(grid, np.asarray(a), band)

    harvested, internal, loss = integ(sp.harvested), integ(sp.internal), integ(sp.motor_loss)
    branch = integ(sp.branch)
    shunt = integ(sp.shunt)
    cats: dict = {"tyre_damping": _scalar(integ(sp.tyre_damping).sum(axis=-1)),
                  "suspension_damping": _scalar(integ(sp.suspension_damping))}
    for name in ENERGY_CATEGORIES:
        if name == MOTOR_CATEGORY:  # counted below as losses, internal and load resistance
            continue
        ks = [k for k, c in enumerate(sp.branch_categories) if c == name]
        ks_sh = [k for k, c in enumerate(sp.shunt_categories) if c == name]
        v = sum(branch[..., k] for k in ks) + sum(shunt[..., k] for k in ks_sh)
        if np.any(v != 0) or name in _ALWAYS_LISTED:
            cats[name] = _scalar(v + np.zeros(sp.design_shape))
    cats["motor_losses"] = _scalar(loss.sum(axis=-1))
    cats["internal_resistance"] = _scalar(internal.sum(axis=-1))
    cats["load_resistance"] = _scalar(harvested.sum(axis=-1))
    return PowerResult(
        band=band, harvested=readonly(harvested), internal=readonly(internal),
        motor_loss=readonly(loss), road_input=readonly(integ(sp.road_input)),
        tyre_damping=readonly(integ(sp.tyre_damping)),
        suspension_damping=_scalar(integ(sp.suspension_damping)),
        hydraulic_input=readonly(integ(sp.hydraulic_input)),
        branch=MappingProxyType({n: _scalar(branch[..., k]) for k, n in enumerate(sp.branch_names)}),
        shunt=MappingProxyType({n: _scalar(shunt[..., k]) for k, n in enumerate(sp.shunt_names)}),
        categories=MappingProxyType(cats), motor_names=sp.motor_names)


def road_mean_power(system: CoupledSystem, spectrum, coherence, speed: float,
                    grid: FrequencyGrid | None = None, *, band: tuple[float, float] | None = None,
                    response=None) -> PowerResult:
    """Mean powers for a road spectrum, a coherence model between the tracks and a speed.

    Parameters
    ----------
    system : CoupledSystem
        One design or a batch (design axis ``D``).
    spectrum : hiirs.road.RoadSpectrum
    coherence : hiirs.road coherence model (``.coherence(n)``)
    speed : float
        Vehicle speed in m/s.
    grid : FrequencyGrid, optional
        Frequencies of the trapezoidal rule; default the log grid of ``hiirs.defaults``
        ``frequency.points`` points over ``band``.
    band : tuple of float, optional
        ``(f_lo, f_hi)`` in Hz inside the grid; default the grid's band (without a grid,
        ``hiirs.defaults`` ``frequency.band``, 0.5–50 Hz).
    response : FrequencyResponse, optional
        ``frequency_response(system, grid)`` if already computed (it does not depend on the
        speed: several speeds share one).

    Returns
    -------
    PowerResult
    """
    from hiirs.road.tracks import wheel_positions_psd

    grid, band = resolve_grid(grid, band)
    psd = wheel_positions_psd(system.mechanics, spectrum, coherence, speed, grid.f)
    return mean_power(power_spectra(system, grid, psd, response=response), band)


def road_mean_powers(system: CoupledSystem, spectrum, coherence, speeds, grid: FrequencyGrid | None = None, *,
                     band: tuple[float, float] | None = None) -> list[PowerResult]:
    """:func:`road_mean_power` at several speeds, from one frequency response of the system.

    The response does not depend on the speed (only the road's spectra do), so it is computed
    once; the results are those of :func:`road_mean_power` at each speed, bit for bit.

    Parameters
    ----------
    system : CoupledSystem
    spectrum : hiirs.road.RoadSpectrum
    coherence : hiirs.road coherence model
    speeds : iterable of float
        Vehicle speeds in m/s.
    grid : FrequencyGrid, optional
        As :func:`road_mean_power`.
    band : tuple of float, optional
        As :func:`road_mean_power`.

    Returns
    -------
    list of PowerResult
        One per speed, in order.

    Raises
    ------
    ModelError
        When the response is not finite at a frequency of the grid.
    """
    grid, band = resolve_grid(grid, band)
    with np.errstate(all="ignore"):               # a response that overflows is refused here, in one line
        response = frequency_response(system, grid)
    check_finite_response(response.displacement, grid.f)
    return [road_mean_power(system, spectrum, coherence, v, grid, band=band, response=response) for v in speeds]
