"""Mean powers of the vehicle under random road input (paper section 4, Eq. 56).

Conventions (as :mod:`hiirs.spectra`): one-sided PSDs per Hz, cross-spectra
``S_ab = lim (2/T) E[conj(A) B]``. For two outputs ``a = H_a ξ`` and ``b = H_b ξ`` of the
road displacements ``ξ`` with input PSD matrix ``S`` the mean of their product is

``E[a b] = ∫ Re(conj(H_a) S H_bᵀ) df``,

and every mean power below is such an integral of a *power density* (W/Hz):

* ``road_input``: power the road puts into each tyre, ``E[ξ̇ F_t]`` with the tyre force
  ``F_t = k_t (ξ − y_w) + c_t (ξ̇ − ẏ_w)``;
* ``tyre_damping``: ``c_t E[(ξ̇ − ẏ_w)²]`` (zero for ``c_t = 0``);
* ``suspension_damping``: ``E[ẏᵀ C_s ẏ]``, ``C_s`` the damping matrix less the tyre dampers
  (the passive dampers of a traditional suspension);
* ``hydraulic_input``: power the cylinders put into each port, ``E[P Q]``;
* ``branch``: power absorbed by every series element, ``E[P_in Q_in − P_out Q_out]``
  (for a resistance ``E[ΔP Q]``, for a pipeline the two-port power, for a motor the
  absorbed hydraulic power including the ``(1 − η_v)`` drain flow);
* ``shunt``: power drawn by every shunt, ``E[P Q]`` (for an accumulator the power
  dissipated in its valve: the gas stores nothing on average);
* ``harvested``: ``R_e E[I²]``; ``internal``: ``R_in E[I²]``; ``motor_loss``: the motor's
  absorbed hydraulic power less both (volumetric and mechanical losses).

Each element reports its dissipation under the energy category its type declares
(:attr:`hiirs.elements.ElementType.energy_category`); a motor-generator is an element whose
type declares ``harvests`` (its losses are of category ``"motor_hydraulic"``). Band means are in :mod:`hiirs.energy.mean`.

Shapes: one design gives densities ``(nfreq, k)`` (``k`` tyres, ports, branches …); a
batched system (a design axis ``D``, see :func:`hiirs.system.frequency_response`) gives
``(nfreq,) + D + (k,)``.

Tellegen's theorem makes the balance exact at every frequency:
``Σ road_input = Σ tyre_damping + suspension_damping + Σ hydraulic_input`` and
``Σ hydraulic_input = Σ branch + Σ shunt``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.elements import element_type
from hiirs.energy.band import readonly
from hiirs.numerics.grid import FrequencyGrid, as_grid
from hiirs.errors import ConfigError, ModelError
from hiirs.mechanics.model import MechanicalModel
from hiirs.system.coupled import CoupledSystem
from hiirs.system.response import FrequencyResponse, frequency_response

__all__ = [
    "MOTOR_CATEGORY",
    "PowerSpectra",
    "cross_density",
    "tyre_stations",
    "power_spectra",
]

#: The energy category of a motor-generator: the elements whose electrical power is counted.
MOTOR_CATEGORY = "motor_hydraulic"


def cross_density(ha: np.ndarray, hb: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """Density of the mean product ``E[a b]``: ``Re Σ_jk conj(H_a,j) S_jk H_b,k``.

    Parameters
    ----------
    ha, hb : numpy.ndarray
        Transfer functions of shape ``(nfreq, ..., n_in)`` (broadcastable to each other).
    psd : numpy.ndarray
        One-sided input PSD matrix, ``(nfreq, n_in, n_in)``.

    Returns
    -------
    numpy.ndarray
        Real, shape of the broadcast ``ha``/``hb`` without the last axis, in
        (unit_a · unit_b)/Hz.
    """
    ha = np.asarray(ha, dtype=np.complex128)
    hb = np.asarray(hb, dtype=np.complex128)
    s = np.asarray(psd, dtype=np.complex128)
    if s.ndim != 3 or s.shape[1] != s.shape[2] or s.shape[1] != ha.shape[-1]:
        raise ModelError(f"psd of shape {s.shape} does not match transfer functions {ha.shape}")
    nf, r = s.shape[0], s.shape[1]
    shape = np.broadcast_shapes(ha.shape, hb.shape, (nf,) + (1,) * (max(ha.ndim, hb.ndim) - 1))
    ha, hb = np.broadcast_to(ha, shape), np.broadcast_to(hb, shape)
    # one (m x r) @ (r x r) product per frequency: all outputs, designs and elements at once
    sh = np.matmul(ha.reshape(nf, -1, r).conj(), s)
    return np.einsum("...k,...k->...", sh, hb.reshape(nf, -1, r)).real.reshape(ha.shape[:-1])


def tyre_stations(mech: MechanicalModel) -> tuple[tuple[int, int, object, object], ...]:
    """The tyre behind every road input: ``(road index, dof index, k_t, c_t)``.

    Parameters
    ----------
    mech : MechanicalModel
        Model whose road coupling matrices are read (:meth:`MechanicalModel.tyre`).

    Returns
    -------
    tuple of tuple
        One ``(road index, dof index, k_t in N/m, c_t in N·s/m)`` per road input, in the
        order of ``mech.road_names``; ``k_t``, ``c_t`` are floats for one design and
        arrays of the design shape for a batch.

    Raises
    ------
    ModelError
        If a road input acts on several degrees of freedom.
    """
    return tuple((j, *mech.tyre(name)) for j, name in enumerate(mech.road_names))


def _is_motor(element) -> bool:
    return element_type(element).harvests


@dataclass(frozen=True, eq=False)
class PowerSpectra:
    """Power densities in W/Hz at every frequency (see the module docstring).

    ``D`` is the design axis of the system (``()`` for one design).

    Attributes
    ----------
    f : numpy.ndarray
        Frequencies in Hz, ``(nfreq,)``.
    road_input, tyre_damping : numpy.ndarray
        ``(nfreq,) + D + (n_road,)``.
    suspension_damping : numpy.ndarray
        ``(nfreq,) + D``.
    hydraulic_input : numpy.ndarray
        ``(nfreq,) + D + (n_port,)``.
    branch : numpy.ndarray
        ``(nfreq,) + D + (n_branch,)`` absorbed by each series element.
    shunt : numpy.ndarray
        ``(nfreq,) + D + (n_shunt,)``.
    harvested, internal, motor_loss : numpy.ndarray
        ``(nfreq,) + D + (n_motor,)``: ``R_e I²``, ``R_in I²``, remainder of the motor's
        absorbed power.
    current_psd, flow_psd : numpy.ndarray
        ``(nfreq,) + D + (n_motor,)`` one-sided PSDs of I (A²/Hz) and Q_M ((m³/s)²/Hz).
    road_names, port_names, branch_names, shunt_names, motor_names : tuple of str
    branch_categories, shunt_categories : tuple of str
        The energy category of each element's type (``"pipelines"``, ``"valves"``,
        ``"leakage"``, ``"motor_hydraulic"``; ``"accumulator_valves"``, ``"compliances"``).
    """

    f: np.ndarray
    road_input: np.ndarray
    tyre_damping: np.ndarray
    suspension_damping: np.ndarray
    hydraulic_input: np.ndarray
    branch: np.ndarray
    shunt: np.ndarray
    harvested: np.ndarray
    internal: np.ndarray
    motor_loss: np.ndarray
    current_psd: np.ndarray
    flow_psd: np.ndarray
    road_names: tuple[str, ...]
    port_names: tuple[str, ...]
    branch_names: tuple[str, ...]
    shunt_names: tuple[str, ...]
    motor_names: tuple[str, ...]
    branch_categories: tuple[str, ...]
    shunt_categories: tuple[str, ...]

    @property
    def design_shape(self) -> tuple[int, ...]:
        """``D``: ``()`` for one design, ``(n_design,)`` for a batch."""
        return self.suspension_damping.shape[1:]

    def dissipated(self) -> np.ndarray:
        """Total density dissipated anywhere (electrical load included), ``(nfreq,) + D``.

        ``Σ tyre_damping + suspension_damping + Σ branch + Σ shunt``; equals
        ``Σ road_input`` at every frequency.
        """
        return (self.tyre_damping.sum(axis=-1) + self.suspension_damping
                + self.branch.sum(axis=-1) + self.shunt.sum(axis=-1))

    def to_xarray(self):
        """The power densities as an xarray Dataset over frequency (needs ``pip install hiirs[io]``).

        Returns
        -------
        xarray.Dataset
            One variable per density (``branch_density``, ``shunt_density`` for the
            elements' absorbed power), dims ``frequency`` (Hz), the design axis ``design``
            for a batch, and ``road``, ``port``, ``branch``, ``shunt`` or ``motor``; each
            variable's ``attrs["units"]`` (W/Hz, A²/Hz, (m³/s)²/Hz).
        """
        from hiirs.output.frames import require

        xr = require("xarray", "PowerSpectra.to_xarray()")
        design = ("design",) if self.design_shape else ()
        # each axis is named by the names that label it (``motor_names`` -> ``motor``)
        spec = {"road_input": ("road_names", "W/Hz"), "tyre_damping": ("road_names", "W/Hz"),
                "suspension_damping": (None, "W/Hz"), "hydraulic_input": ("port_names", "W/Hz"),
                "branch": ("branch_names", "W/Hz"), "shunt": ("shunt_names", "W/Hz"),
                "harvested": ("motor_names", "W/Hz"), "internal": ("motor_names", "W/Hz"),
                "motor_loss": ("motor_names", "W/Hz"), "current_psd": ("motor_names", "A^2/Hz"),
                "flow_psd": ("motor_names", "(m^3/s)^2/Hz")}
        data = {f"{name}_density" if name in ("branch", "shunt") else name:
                (("frequency",) + design + ((_axis(names),) if names else ()), np.asarray(getattr(self, name)),
                 {"units": unit}) for name, (names, unit) in spec.items()}
        coords = {"frequency": ("frequency", self.f, {"units": "Hz"})}
        coords.update({_axis(n): list(getattr(self, n)) for n in dict.fromkeys(n for n, _ in spec.values() if n)})
        return xr.Dataset(data, coords=coords)


def _axis(names: str) -> str:
    """The xarray dimension labelled by the attribute ``names`` (``"road_names"`` -> ``"road"``)."""
    return names.removesuffix("_names")


def _mechanical_densities(mech: MechanicalModel, s: np.ndarray, hy: np.ndarray, psd: np.ndarray):
    """Road input and tyre damping per tyre, suspension damping: the mechanics' balance."""
    nr = len(mech.road_names)
    ones = np.ones(hy.shape[1:-2])  # the design axis D
    eye = np.eye(nr)
    sx = s.reshape(s.shape + (1,) * (hy.ndim - 2))  # broadcasts against (nfreq,) + D + (r,)
    c_s = np.array(np.broadcast_to(mech.damping, ones.shape + mech.damping.shape[-2:]), dtype=float)
    road_in, tyre_d = [], []
    for j, d, kt, ct in tyre_stations(mech):
        kt, ct = np.asarray(kt)[..., None], np.asarray(ct)[..., None]
        rel = eye[j] - hy[..., d, :]  # ξ_j − y_w, (nfreq,) + D + (r,)
        force = (kt + ct * sx) * rel
        road_vel = sx * eye[j] * ones[..., None]
        road_in.append(cross_density(road_vel, force, psd))
        tyre_d.append(ct[..., 0] * cross_density(sx * rel, sx * rel, psd))
        c_s[..., d, d] -= ct[..., 0]
    c_s = 0.5 * (c_s + np.swapaxes(c_s, -1, -2))
    hv = sx[..., None, :] * hy
    cv = np.einsum("...ab,...br->...ar", c_s, hv)
    susp = cross_density(hv, cv, psd).sum(axis=-1)
    return np.stack(road_in, axis=-1), np.stack(tyre_d, axis=-1), susp


def power_spectra(system: CoupledSystem, f: FrequencyGrid | np.ndarray, psd: np.ndarray,
                  response: FrequencyResponse | None = None) -> PowerSpectra:
    """Power densities of every element for a road input PSD matrix.

    Parameters
    ----------
    system : CoupledSystem
        With or without a hydraulic network; one design or a batch (design axis ``D``).
    f : FrequencyGrid or array_like
        The frequency grid (frequencies in Hz, shape ``(nfreq,)``, > 0).
    psd : array_like
        One-sided road displacement PSD matrix per Hz, ``(nfreq, n_road, n_road)`` in m²/Hz
        (e.g. :func:`hiirs.road.input_psd_matrix`), the same for every design.
    response : FrequencyResponse, optional
        ``frequency_response(system, grid)`` if already computed.

    Returns
    -------
    PowerSpectra
        Densities ``(nfreq,) + D + (k,)`` (see :class:`PowerSpectra`).
    """
    grid = as_grid(f)
    f = grid.f
    if f[0] <= 0:
        raise ConfigError("f", f, "a 1-D array of finite frequencies > 0 in Hz")
    psd = np.asarray(psd, dtype=np.complex128)
    mech = system.mechanics
    nr = len(mech.road_names)
    if psd.shape != (f.size, nr, nr):
        raise ModelError(f"psd: shape {psd.shape}, expected {(f.size, nr, nr)}")
    s = grid.s
    resp = response if response is not None else frequency_response(system, grid)
    if resp.s.shape != s.shape or not np.allclose(resp.s, s, rtol=1e-12, atol=0):
        raise ModelError("response was computed at other frequencies than f")
    hy = resp.displacement  # (nfreq,) + D + (n, r)
    lead = hy.shape[:-2]  # (nfreq,) + D
    road_in, tyre_d, susp = _mechanical_densities(mech, s, hy, psd)
    net = system.network
    if net is None:
        z = np.zeros(lead + (0,))
        return PowerSpectra(*(readonly(a) for a in (f, road_in, tyre_d, susp, z, z, z, z, z, z,
                                                    z, z)),
                            mech.road_names, (), (), (), (), (), ())
    sx = s.reshape(s.shape + (1,) * (hy.ndim - 1))
    q_port = sx * np.einsum("...pn,...nr->...pr", system.displacement_map, hy)
    npt = len(net.ports)
    p_nodes = resp.node_pressure
    hyd_in = cross_density(p_nodes[..., :npt, :], q_port, psd)
    i_in = [net.node_index(b.inlet) for b in net.branches]
    i_out = [net.node_index(b.outlet) for b in net.branches]
    br = (cross_density(p_nodes[..., i_in, :], resp.branch_inlet_flow, psd)
          - cross_density(p_nodes[..., i_out, :], resp.branch_outlet_flow, psd))
    i_sh = [net.node_index(x.node) for x in net.shunts]
    sh = cross_density(p_nodes[..., i_sh, :], resp.shunt_flow, psd)
    motors = [(k, b) for k, b in enumerate(net.branches) if _is_motor(b.element)]
    cols = {name: [] for name in ("harv", "inter", "loss", "i_psd", "q_psd")}
    for k, b in motors:
        el = b.element
        q = resp.branch_inlet_flow[..., k, :]
        q_psd = cross_density(q, q, psd)
        gain = el.flow_to_speed * el.speed_to_current
        i_psd = gain ** 2 * q_psd
        harv = el.load_resistance * i_psd
        inter = el.internal_resistance * i_psd
        for name, v in (("harv", harv), ("inter", inter), ("loss", br[..., k] - harv - inter),
                        ("i_psd", i_psd), ("q_psd", q_psd)):
            cols[name].append(np.broadcast_to(v, lead))
    per_motor = [np.stack(c, axis=-1) if c else np.zeros(lead + (0,)) for c in cols.values()]
    bcat = tuple(element_type(b.element).energy_category for b in net.branches)
    scat = tuple(element_type(x.element).energy_category for x in net.shunts)
    return PowerSpectra(
        *(readonly(a) for a in (f, road_in, tyre_d, susp, hyd_in, br, sh, *per_motor)),
        mech.road_names, tuple(net.ports), tuple(b.name for b in net.branches),
        tuple(x.name for x in net.shunts), tuple(b.name for _, b in motors), bcat, scat)
