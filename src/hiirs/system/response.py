"""Frequency response of the coupled system to the road inputs (paper Eqs. 41–43)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from hiirs.numerics.arrays import as_s
from hiirs.numerics.grid import FrequencyGrid, rad_to_hz
from hiirs.errors import ModelError, expect_type
from hiirs.output.files import atomic_write_text
from hiirs.network.reduction import Reduction
from hiirs.system.coupled import CoupledSystem
from hiirs.numerics.small import SMALL_STACK
from hiirs.numerics.stacked import eliminate, nonzero_entries

__all__ = ["FrequencyResponse", "frequency_response"]

_KINDS = {"displacement": 0, "velocity": 1, "acceleration": 2}


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Transfer functions from each road input to every response of the system.

    All arrays have the frequency axis first, then the design axis of a batched system
    (``D = ()`` for one design, ``(n_design,)`` for a batch); the last axis is the road
    input (``road_names``). Displacements in m (rad for rotations) per m of road input.

    Attributes
    ----------
    s : numpy.ndarray
        Complex frequencies in rad/s, shape ``(nfreq,)``.
    dof_names, road_names, node_names, branch_names, shunt_names : tuple of str
    displacement : numpy.ndarray
        ``(nfreq,) + D + (n_dof, n_road)``.
    port_pressure : numpy.ndarray
        ``(nfreq,) + D + (n_port, n_road)`` in Pa/m: the chamber pressures (empty port axis
        without a network); ``node_pressure`` (every node, ports first) is formed from them
        on first use.
    branch_inlet_flow, branch_outlet_flow : numpy.ndarray
        ``(nfreq,) + D + (n_branch, n_road)`` in m³/s per m.
    shunt_flow : numpy.ndarray
        ``(nfreq,) + D + (n_shunt, n_road)`` in m³/s per m.
    """

    s: np.ndarray
    dof_names: tuple[str, ...]
    road_names: tuple[str, ...]
    node_names: tuple[str, ...]
    branch_names: tuple[str, ...]
    shunt_names: tuple[str, ...]
    displacement: np.ndarray
    port_pressure: np.ndarray
    aliases: tuple[tuple[str, str], ...]
    _reduction: Reduction | None

    @cached_property
    def node_pressure(self) -> np.ndarray:
        """``(nfreq,) + D + (n_node, n_road)``: every node's pressure in Pa per m (formed on first use)."""
        if self._reduction is None:
            return self.port_pressure
        return _readonly(self._reduction.node_pressures(self.port_pressure))

    @cached_property
    def _flows(self) -> tuple[np.ndarray, np.ndarray]:
        if self._reduction is None:
            empty = _readonly(np.zeros(self.node_pressure.shape, dtype=np.complex128))
            return empty, empty
        q_in, q_out = self._reduction.branch_flows(self.node_pressure)
        return _readonly(q_in), _readonly(q_out)

    @property
    def branch_inlet_flow(self) -> np.ndarray:
        """``(nfreq,) + D + (n_branch, n_road)``: flow entering each branch, m³/s per m (formed on first use)."""
        return self._flows[0]

    @property
    def branch_outlet_flow(self) -> np.ndarray:
        """``(nfreq,) + D + (n_branch, n_road)``: flow leaving each branch, m³/s per m (formed on first use)."""
        return self._flows[1]

    @cached_property
    def shunt_flow(self) -> np.ndarray:
        """``(nfreq,) + D + (n_shunt, n_road)``: flow into each shunt, m³/s per m (formed on first use)."""
        if self._reduction is None:
            return _readonly(np.zeros(self.node_pressure.shape, dtype=np.complex128))
        return _readonly(self._reduction.shunt_flows(self.node_pressure))

    @property
    def frequency_hz(self) -> np.ndarray:
        """``Im(s) / 2π`` in Hz, shape ``(nfreq,)``."""
        return rad_to_hz(self.s.imag)

    def _s(self) -> np.ndarray:
        """``s`` shaped to broadcast against ``(nfreq,) + D + (n_road,)``."""
        return self.s.reshape(self.s.shape + (1,) * (self.displacement.ndim - 2))

    def dof(self, name: str, kind: str = "displacement") -> np.ndarray:
        """Response of one degree of freedom, shape ``(nfreq,) + D + (n_road,)``.

        Parameters
        ----------
        name : str
            Degree of freedom (``"y_b"``, ``"theta"``, …).
        kind : {"displacement", "velocity", "acceleration"}
            Multiplies the displacement response by ``s**0``, ``s`` or ``s**2``.
        """
        if kind not in _KINDS:
            raise ModelError(f"kind: got {kind!r}, expected one of {sorted(_KINDS)}")
        try:
            k = self.dof_names.index(name)
        except ValueError:
            raise ModelError(f"unknown degree of freedom {name!r}; known: {list(self.dof_names)}") from None
        return self.displacement[..., k, :] * (self._s() ** _KINDS[kind])

    def pressure(self, node: str) -> np.ndarray:
        """Pressure at a node (or alias) per unit road input, shape ``(nfreq, n_road)``.

        Parameters
        ----------
        node : str
            Node name (port or internal) or an alias.

        Returns
        -------
        numpy.ndarray, shape (nfreq, n_road)
            Complex, Pa per m of road displacement (read-only view).

        Raises
        ------
        ModelError
            For an unknown node.
        """
        node = dict(self.aliases).get(node, node)
        if node not in self.node_names:
            raise ModelError(f"unknown node {node!r}; known: {list(self.node_names)}")
        return self.node_pressure[..., self.node_names.index(node), :]

    def flow(self, branch: str, end: str = "inlet") -> np.ndarray:
        """Flow through a branch at its inlet or outlet, shape ``(nfreq, n_road)``.

        Parameters
        ----------
        branch : str
            Branch name.
        end : {"inlet", "outlet"}, optional
            Which end (default ``"inlet"``).

        Returns
        -------
        numpy.ndarray, shape (nfreq, n_road)
            Complex, m³/s per m of road displacement (read-only view).

        Raises
        ------
        ModelError
            For an unknown branch or ``end``.
        """
        if branch not in self.branch_names:
            raise ModelError(f"unknown branch {branch!r}; known: {list(self.branch_names)}")
        if end not in ("inlet", "outlet"):
            raise ModelError(f"end: got {end!r}, expected 'inlet' or 'outlet'")
        k = self.branch_names.index(branch)
        if "_flows" in self.__dict__ or self._reduction is None:
            arr = self.branch_inlet_flow if end == "inlet" else self.branch_outlet_flow
            return arr[..., k, :]
        q_in, q_out = self._reduction.branch_flow(k, self.node_pressure)
        return _readonly(q_in if end == "inlet" else q_out)

    def to_csv(self, path, *, kinds: tuple[str, ...] = ("displacement",)) -> None:
        """Write magnitudes and phases of every DOF, node pressure and branch inlet flow.

        One row per frequency; columns ``f_hz``, then for each output and road input
        ``<output>/<road>_abs`` and ``<output>/<road>_deg``. Written atomically.

        Parameters
        ----------
        path : str or path-like
            CSV file to write.
        kinds : tuple of str, optional
            DOF responses to write, each of ``"displacement"``, ``"velocity"``,
            ``"acceleration"`` (columns of the latter two get ``_vel`` / ``_acc``
            appended to the DOF name); default displacement only. Node pressures and
            branch inlet flows are always written once.
        """
        cols: list[tuple[str, np.ndarray]] = [("f_hz", self.frequency_hz)]
        for kind in kinds:
            suffix = "" if kind == "displacement" else f"_{kind[:3]}"
            for name in self.dof_names:
                h = self.dof(name, kind)
                for j, road in enumerate(self.road_names):
                    cols.append((f"{name}{suffix}/{road}_abs", np.abs(h[:, j])))
                    cols.append((f"{name}{suffix}/{road}_deg", np.degrees(np.angle(h[:, j]))))
        for k, node in enumerate(self.node_names):
            for j, road in enumerate(self.road_names):
                h = self.node_pressure[:, k, j]
                cols.append((f"pressure[{node}]/{road}_abs", np.abs(h)))
                cols.append((f"pressure[{node}]/{road}_deg", np.degrees(np.angle(h))))
        for k, br in enumerate(self.branch_names):
            for j, road in enumerate(self.road_names):
                h = self.branch_inlet_flow[:, k, j]
                cols.append((f"flow[{br}]/{road}_abs", np.abs(h)))
                cols.append((f"flow[{br}]/{road}_deg", np.degrees(np.angle(h))))
        lines = [",".join(c[0] for c in cols)]
        data = np.column_stack([c[1] for c in cols])
        lines += [",".join(f"{v:.12g}" for v in row) for row in data]
        atomic_write_text(path, "\n".join(lines) + "\n")


    def _design_dims(self) -> tuple[str, ...]:
        """Names of the design axes: ``()``, ``("design",)``, or ``design_0, design_1 ...``."""
        nd = self.displacement.ndim - 3
        return ("design",) if nd == 1 else tuple(f"design_{k}" for k in range(nd))

    def to_xarray(self, *, hydraulics: bool = True):
        """The response as an :class:`xarray.Dataset` (needs ``pip install hiirs[io]``).

        Parameters
        ----------
        hydraulics : bool, optional
            Also the node pressures, branch flows and shunt flows (formed on first use);
            default True.

        Returns
        -------
        xarray.Dataset
            ``displacement`` with dims ``(frequency, [design,] dof, road)`` (complex, m or
            rad per m of road input); with ``hydraulics`` also ``node_pressure`` (dim
            ``node``, Pa/m), ``branch_inlet_flow`` and ``branch_outlet_flow`` (dim
            ``branch``, m³/s per m) and ``shunt_flow`` (dim ``shunt``). Coordinates:
            ``frequency`` in Hz, ``s`` in rad/s along it, the design index, the names of the
            DOFs, roads, nodes, branches and shunts; every variable has a ``units``
            attribute.

        Raises
        ------
        hiirs.output.frames.MissingDependencyError
            Without xarray.
        """
        from hiirs.output.frames import require

        xr = require("xarray", "FrequencyResponse.to_xarray()")
        design = self._design_dims()
        lead = ("frequency", *design)
        shape = self.displacement.shape[1:1 + len(design)]
        coords = {"frequency": ("frequency", self.frequency_hz, {"units": "Hz"}),
                  "s": ("frequency", self.s, {"units": "rad/s"}),
                  "dof": list(self.dof_names), "road": list(self.road_names)}
        coords.update({d: np.arange(n) for d, n in zip(design, shape)})
        data = {"displacement": ((*lead, "dof", "road"), self.displacement,
                                 {"units": "m/m (rad/m for a rotation)"})}
        if hydraulics:
            coords.update(node=list(self.node_names), branch=list(self.branch_names),
                          shunt=list(self.shunt_names))
            data["node_pressure"] = ((*lead, "node", "road"), self.node_pressure, {"units": "Pa/m"})
            data["branch_inlet_flow"] = ((*lead, "branch", "road"), self.branch_inlet_flow, {"units": "m^3/s/m"})
            data["branch_outlet_flow"] = ((*lead, "branch", "road"), self.branch_outlet_flow,
                                          {"units": "m^3/s/m"})
            data["shunt_flow"] = ((*lead, "shunt", "road"), self.shunt_flow, {"units": "m^3/s/m"})
        return xr.Dataset(data, coords=coords, attrs={"description": "transfer functions per m of road input"})

    def _repr_html_(self) -> str:
        """A summary table (sizes, band, peak of each DOF) and a figure of the DOF magnitudes."""
        from hiirs.output import html

        f = self.frequency_hz
        design = self.displacement.shape[1:self.displacement.ndim - 2]
        rows = [("frequencies", f"{len(f)}, {html.number(f.min(), 4)} .. {html.number(f.max(), 4)} Hz"
                 if len(f) else "0"),
                ("designs", int(np.prod(design)) if design else 1),
                ("degrees of freedom", ", ".join(self.dof_names)), ("road inputs", ", ".join(self.road_names)),
                ("nodes / branches / shunts", f"{len(self.node_names)} / {len(self.branch_names)} / "
                                              f"{len(self.shunt_names)}")]
        first = self.displacement[(slice(None),) + (0,) * len(design)]  # design 0
        mag = np.abs(first)
        peaks = []
        for k, name in enumerate(self.dof_names):
            if len(f) and len(self.road_names):
                i, j = np.unravel_index(np.argmax(mag[:, k, :]), mag.shape[::2])
                peaks.append((name, self.road_names[j], float(mag[i, k, j]), float(f[i])))
        parts = [html.table(rows, caption="frequency response"),
                 html.table(peaks, header=("dof", "from road", "peak |H| [m/m or rad/m]", "at [Hz]"),
                            caption="peaks" + (" (design 0)" if design else ""))]
        if len(f) > 1 and np.all(f > 0):
            from hiirs.output.plotting import new_figure

            fig = new_figure((5, 3))
            ax = fig.add_subplot()
            for k, name in enumerate(self.dof_names):
                ax.loglog(f, mag[:, k, 0], label=name)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(f"|H| from {self.road_names[0]} road [m/m, rad/m]")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
            fig.tight_layout()
            parts.append(html.figure(fig, "frequency response magnitudes"))
        return html.block("FrequencyResponse", *parts)


def frequency_response(system: CoupledSystem, s: FrequencyGrid | np.ndarray) -> FrequencyResponse:
    """Transfer functions ``H = B⁻¹ F`` (Eq. 43) and of every hydraulic quantity.

    Parameters
    ----------
    system : CoupledSystem
        One design, or a batch (``system.design_shape == (n_design,)``).
    s : FrequencyGrid or array_like
        A grid (at its ``s = jω``), or complex frequencies ``(nfreq,)`` in rad/s (any, not only jω).

    Returns
    -------
    FrequencyResponse
        Arrays ``(nfreq,) + system.design_shape + (..., n_road)``.

    Notes
    -----
    On :data:`~hiirs.numerics.small.SMALL_STACK` points or more, with one displacement map for every design
    (``system.long_stack_ready``), ``B`` is formed and solved with the frequencies last (:mod:`hiirs.numerics.stacked`);
    otherwise, and where elimination rejects, by one LAPACK solve per frequency. The two agree to rounding.
    """
    expect_type(system, CoupledSystem, "system", "a CoupledSystem (hiirs.build_system(cfg))")
    s = np.atleast_1d(as_s(s.s if isinstance(s, FrequencyGrid) else s))
    if s.ndim != 1:
        raise ModelError(f"s: shape {s.shape}, expected a 1-D array of frequencies")
    if not np.all(np.isfinite(s)):
        raise ModelError(f"s: {s[~np.isfinite(s)][0]} among {s.size} frequencies, expected finite complex frequencies")
    design = system.design_shape
    sd = np.broadcast_to(s.reshape(s.shape + (1,) * len(design)), s.shape + design)
    mech = system.mechanics
    net = system.network
    if net is None:
        h = np.linalg.solve(mech.dynamic_stiffness(sd), _forcing(mech, sd))
        empty = np.zeros(sd.shape + (0, len(mech.road_names)), dtype=np.complex128)
        return FrequencyResponse(_readonly(s), mech.dof_names, mech.road_names, (), (), (),
                                 _readonly(h), _readonly(empty), (), None)
    sol = system.solve_network(sd)
    if sd.size >= SMALL_STACK and system.long_stack_ready:
        h, p_port = _long_stack(system, sd, sol)
    else:
        h, p_port = _short_stack(system, sd, sol)
    return FrequencyResponse(
        _readonly(s), mech.dof_names, mech.road_names, net.all_nodes,
        tuple(br.name for br in net.branches), tuple(sh.name for sh in net.shunts),
        _readonly(h), _readonly(p_port), net.aliases, sol)


def _long_stack(system: CoupledSystem, sd: np.ndarray, sol: Reduction) -> tuple[np.ndarray, np.ndarray]:
    """``H`` and the port pressures with the stack last (:mod:`hiirs.numerics.stacked`): on
    thousands of frequencies several times faster than one LAPACK call per frequency.
    The frequencies whose elimination is rejected are solved again by :func:`_short_stack`."""
    mech = system.mechanics
    n, r = mech.road_stiffness.shape[-2:]
    aug = np.empty((n, n + r) + sd.shape, dtype=np.complex128)   # [B | K_r + s C_r]
    _, zw = system.stacked_matrices(sd, sol, out=aug[:, :n])
    aug[:, n:] = 0.0
    nz, (kr, cr) = nonzero_entries(sd.ndim, mech.road_stiffness, mech.road_damping)
    for a, ki, ci in zip(nz, kr, cr):
        aug[a // r, n + a % r] = ki + sd * ci
    h, rejected = eliminate(aug, n)
    p_port = np.empty((zw.shape[0], r) + sd.shape, dtype=np.complex128)   # s Z W H
    np.multiply(zw[:, 0, None], h[0], out=p_port)
    term = np.empty_like(p_port)
    for d in range(1, n):
        np.multiply(zw[:, d, None], h[d], out=term)
        p_port += term
    p_port *= sd
    h, p_port = np.moveaxis(h, (0, 1), (-2, -1)), np.moveaxis(p_port, (0, 1), (-2, -1))
    if np.any(rejected):
        again = np.any(rejected.reshape(rejected.shape[0], -1), axis=1)   # those frequencies, every design
        sub = sd[again]
        h_again, p_again = _short_stack(system, sub, system.solve_network(sub))
        h, p_port = np.array(h), np.array(p_port)
        h[again], p_port[again] = h_again, p_again
    return h, p_port


def _short_stack(system: CoupledSystem, sd: np.ndarray, sol: Reduction) -> tuple[np.ndarray, np.ndarray]:
    """``H`` and the port pressures by LAPACK, one call per frequency (the scalar path)."""
    mech = system.mechanics
    ss = sd[..., None, None]
    zw = system.port_impedance_map(sd, sol)  # Z W, (nfreq, D, n_port, n)
    w = system.displacement_map
    b = np.swapaxes(w, -1, -2) @ zw          # B = s²M + sC + K + s Wᵀ Z W, in place
    b *= ss
    b += mech.dynamic_stiffness(sd)
    h = np.linalg.solve(b, _forcing(mech, sd))
    p_port = zw @ h
    p_port *= ss
    return h, p_port


def _forcing(mech, sd: np.ndarray) -> np.ndarray:
    """``K_r + s C_r``, shape ``sd.shape + (n, n_road)``."""
    return np.broadcast_to(mech.road_forcing(sd), sd.shape + mech.road_stiffness.shape[-2:])
