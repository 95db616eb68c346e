"""Energy balance of the vehicle: road input against every dissipation, per frequency.

For a linear, passive model with symmetric mass and stiffness matrices the time-averaged
power the road puts in equals the power dissipated in all resistive elements, at every
frequency (each harmonic is balanced on its own) and therefore for every band. Two partial
balances hold as well: the mechanics (road input = tyre damping + suspension damping +
power into the cylinders) and the circuit (power into the ports = power absorbed by the
series elements + power drawn by the shunts, Tellegen's theorem).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.energy.band import band_integral, readonly
from hiirs.numerics.grid import resolve_grid
from hiirs.energy.power import PowerSpectra

__all__ = ["EnergyBalance", "energy_balance"]


@dataclass(frozen=True, eq=False)
class EnergyBalance:
    """Power balance densities (W/Hz) and band means (W).

    Attributes
    ----------
    f : numpy.ndarray
        ``(nfreq,)`` in Hz.
    input_density : numpy.ndarray
        Road input summed over the tyres, ``(nfreq,) + D`` (``D`` the design axis, ``()``
        for one design).
    dissipated_density : numpy.ndarray
        Every dissipation summed (load and internal resistance included), ``(nfreq,) + D``.
    mechanical_residual, hydraulic_residual : numpy.ndarray
        ``(nfreq,) + D``: road input − tyre damping − suspension damping − port power, and
        port power − branch power − shunt power.
    band : tuple of float
    total_input, total_dissipated : float or numpy.ndarray
        Band integrals in W (shape ``D``).
    """

    f: np.ndarray
    input_density: np.ndarray
    dissipated_density: np.ndarray
    mechanical_residual: np.ndarray
    hydraulic_residual: np.ndarray
    band: tuple[float, float]
    total_input: float
    total_dissipated: float

    @property
    def relative_error(self) -> np.ndarray:
        """``|input − dissipated| / max(|input|, tiny)`` at every frequency, ``(nfreq,) + D``."""
        scale = np.maximum(np.abs(self.input_density), np.finfo(float).tiny)
        return np.abs(self.input_density - self.dissipated_density) / scale

    @property
    def integrated_relative_error(self) -> float:
        """``|total_input − total_dissipated| / |total_input|`` (shape ``D``)."""
        return _total(np.abs(np.asarray(self.total_input) - self.total_dissipated)
                      / np.maximum(np.abs(self.total_input), np.finfo(float).tiny))

    def _columns(self) -> dict:
        """Name -> ``(array (nfreq,) + D, unit)`` of the per-frequency quantities."""
        return {"input_density": (self.input_density, "W/Hz"),
                "dissipated_density": (self.dissipated_density, "W/Hz"),
                "mechanical_residual": (self.mechanical_residual, "W/Hz"),
                "hydraulic_residual": (self.hydraulic_residual, "W/Hz"),
                "relative_error": (self.relative_error, "1")}

    def to_dataframe(self):
        """The densities per frequency as a table (needs ``pip install hiirs[io]``).

        Returns
        -------
        pandas.DataFrame
            Index ``frequency`` (Hz; ``(frequency, design)`` for a batch), columns
            ``input_density``, ``dissipated_density``, ``mechanical_residual``,
            ``hydraulic_residual`` (W/Hz) and ``relative_error``; ``attrs`` holds the
            units, the band and the band totals.

        Raises
        ------
        hiirs.output.frames.MissingDependencyError
            Without pandas.
        """
        from hiirs.output.frames import require

        pd = require("pandas", "EnergyBalance.to_dataframe()")
        cols = self._columns()
        design = self.input_density.shape[1:]
        if design:
            idx = pd.MultiIndex.from_product([self.f, range(int(np.prod(design)))], names=["frequency", "design"])
        else:
            idx = pd.Index(self.f, name="frequency")
        df = pd.DataFrame({k: np.asarray(a).reshape(-1) for k, (a, _) in cols.items()}, index=idx)
        df.attrs.update(units={k: u for k, (_, u) in cols.items()}, band_hz=tuple(self.band),
                        total_input_w=_floats(self.total_input), total_dissipated_w=_floats(self.total_dissipated))
        return df

    def to_xarray(self):
        """The densities as an :class:`xarray.Dataset` (needs ``pip install hiirs[io]``).

        Returns
        -------
        xarray.Dataset
            Variables as the columns of :meth:`to_dataframe`, dims ``(frequency, [design])``,
            each with a ``units`` attribute; the band totals in ``attrs`` (W).

        Raises
        ------
        hiirs.output.frames.MissingDependencyError
            Without xarray.
        """
        from hiirs.output.frames import require

        xr = require("xarray", "EnergyBalance.to_xarray()")
        design = self.input_density.shape[1:]
        dims = ("frequency",) + (("design",) if len(design) == 1 else tuple(f"design_{k}" for k in range(len(design))))
        coords = {"frequency": ("frequency", self.f, {"units": "Hz"})}
        coords.update({d: np.arange(n) for d, n in zip(dims[1:], design)})
        return xr.Dataset({k: (dims, np.asarray(a), {"units": u}) for k, (a, u) in self._columns().items()},
                          coords=coords, attrs={"band_hz": list(self.band),
                                                "total_input_w": _floats(self.total_input),
                                                "total_dissipated_w": _floats(self.total_dissipated)})

    def _repr_html_(self) -> str:
        """Band totals and errors, and a figure of the input and dissipated densities."""
        from hiirs.output import html

        rows = [("band", f"{html.number(self.band[0], 4)} .. {html.number(self.band[1], 4)} Hz"),
                ("total input [W]", self.total_input), ("total dissipated [W]", self.total_dissipated),
                ("integrated relative error", self.integrated_relative_error),
                ("largest relative error per frequency", float(np.max(self.relative_error))
                 if self.relative_error.size else None)]
        parts = [html.table(rows, caption="energy balance")]
        if self.input_density.ndim == 1 and len(self.f) > 1 and np.all(self.f > 0):
            from hiirs.output.plotting import new_figure

            fig = new_figure((5, 3))
            ax = fig.add_subplot()
            ax.loglog(self.f, np.abs(self.input_density), label="road input")
            ax.loglog(self.f, np.abs(self.dissipated_density), "--", label="dissipated")
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel("power density [W/Hz]")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
            fig.tight_layout()
            parts.append(html.figure(fig, "energy balance densities"))
        return html.block("EnergyBalance", *parts)


def energy_balance(spectra: PowerSpectra, band: tuple[float, float] | None = None) -> EnergyBalance:
    """Check the power balance of :class:`PowerSpectra` per frequency and over ``band``.

    Parameters
    ----------
    spectra : PowerSpectra
    band : tuple of float, optional
        ``(f_lo, f_hi)`` in Hz, inside the grid of ``spectra``; default the grid's band.

    Returns
    -------
    EnergyBalance
    """
    band = resolve_grid(spectra.f, band)[1]
    sp = spectra
    inp = sp.road_input.sum(axis=-1)
    dis = sp.dissipated()
    port = sp.hydraulic_input.sum(axis=-1)
    mech = inp - sp.tyre_damping.sum(axis=-1) - sp.suspension_damping - port
    hyd = port - sp.branch.sum(axis=-1) - sp.shunt.sum(axis=-1)
    return EnergyBalance(
        f=readonly(sp.f), input_density=readonly(inp), dissipated_density=readonly(dis),
        mechanical_residual=readonly(mech), hydraulic_residual=readonly(hyd), band=band,
        total_input=_total(band_integral(sp.f, inp, band)),
        total_dissipated=_total(band_integral(sp.f, dis, band)))


def _total(v):
    a = np.asarray(v, dtype=float)
    return float(a) if a.ndim == 0 else readonly(a)


def _floats(v):
    a = np.asarray(v, dtype=float)
    return float(a) if a.ndim == 0 else a.tolist()
