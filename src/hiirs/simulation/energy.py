"""Energy balance of a time-domain simulation: road work against dissipation and storage.

With ``p_ref`` the reference pressure of the assembly (0 for the linear laws, the charge
pressure for the nonlinear ones) the assembled equations
(:mod:`hiirs.system.assemble`) give, exactly, at every instant,

``Σ ξ̇_j F_j = Σ c_t (ξ̇_j − ẏ_d)² + ẏᵀ C_s ẏ + Σ_e D_e(p, x) + d/dt (T + V_s + V_t + E_oil + Σ_e E_e)``

* ``F_j = k_t (ξ_j − y_d) + c_t (ξ̇_j − ẏ_d)``: the tyre force, so the left side is the
  **road work** rate (road velocity times tyre force);
* ``c_t (ξ̇ − ẏ_d)²`` tyre damping, ``ẏᵀ C_s ẏ`` the suspension dampers (``C_s`` the
  damping matrix less the tyre dampers, as :func:`hiirs.energy.power_spectra`);
* ``D_e`` the dissipation of every element's law, by energy category
  (:meth:`~hiirs.laws.base.LinearLaw.dissipation`: ``pipelines``, ``valves``,
  ``leakage``, ``accumulator_valves``, ``motor_losses``, ``internal_resistance``,
  ``load_resistance`` — the electrical energy in the load);
* stored: kinetic ``T = ½ ẏᵀ M ẏ``, springs ``V_s = ½ yᵀ K_s y`` (``K_s = K`` less the
  tyres), tyres ``V_t = Σ ½ k_t (ξ_j − y_d)²``, the oil of every node
  ``E_oil = Σ ½ C_n (p_n − p_ref)²`` (chambers, line ends, compliances), and each law's
  ``E_e`` (``gas``: the accumulators' polytropic work; ``lines``: inertances and internal
  capacitances; ``motor_shaft``: ``½ J ω²``).

The port power ``(W ẏ)ᵀ (p_ports − p_ref)`` leaves the mechanics and enters the
circuit, so it cancels. The rates are integrated with the states
(:func:`augment`: quadrature states of the same implicit method, on the steps it takes
for the states), so the integrals are as exact as the trajectory; the stored energies
are evaluated from the states at the output times. :meth:`EnergyRecord.balance` forms
the balance over any window of the outputs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import sparse

from hiirs.errors import ModelError
from hiirs.system.assemble import Assembly
from hiirs.laws.base import readonly
from hiirs.laws.groups import by_batch_key
from hiirs.simulation.energy_result import DISSIPATION_ORDER, STORAGE_CATEGORIES, EnergyRecord, TimeEnergyBalance

__all__ = ["EnergyTerms", "EnergyRecord", "TimeEnergyBalance", "energy_terms", "augment", "energy_record",
           "DISSIPATION_ORDER", "STORAGE_CATEGORIES"]

#: the state scale of a quadrature state: large, so that it takes no part in step control
_QUADRATURE_SCALE = 1e30


@dataclass(frozen=True, eq=False)
class _LinearForms:
    """Every linear law's dissipation forms on one stacked vector ``w = z[index] − offset``.

    Parameters
    ----------
    index, offset : numpy.ndarray
        Where each entry of the stacked ``w`` comes from in ``z`` and what is subtracted
        (``x0`` of a state, ``p_ref`` of a pressure).
    matrix : scipy.sparse.csr_matrix
        The block-diagonal forms.
    starts : numpy.ndarray
        Start of each form's block in ``w``.
    rows : numpy.ndarray
        Position of each form's rate in the rate vector.
    nonlinear : tuple
        ``(law, p_rows, x_rows, rows)`` per group of like nonlinear laws
        (:func:`~hiirs.laws.groups.law_group`): the group's law, the pressure and
        state rows it reads, ``(n_t, k)`` and ``(n_s, k)``, and the rates it gives,
        ``(n_cat, k)``; a group's dissipation is one call.
    """

    index: np.ndarray
    offset: np.ndarray
    matrix: sparse.csr_matrix
    starts: np.ndarray
    rows: np.ndarray
    nonlinear: tuple


def _stack_forms(assembly: Assembly, first_row: int) -> _LinearForms:
    index, offset, blocks, starts, rows, nonlinear = [], [], [], [], [], []
    row, size = first_row, 0
    ps = assembly.pressure_slice
    nonlinear_rows = {}
    for sl in assembly.slots:
        law = sl.law
        n_cat = len(law.dissipation_categories)
        if not law.is_linear:
            nonlinear_rows[sl.name] = np.arange(row, row + n_cat)
            row += n_cat
            continue
        idx = np.concatenate([np.arange(sl.states.start, sl.states.stop), ps.start + sl.nodes])
        off = np.concatenate([law.x0, np.full(law.n_terminals, assembly.reference_pressure)])
        for form in law.dissipation_forms:
            index.append(idx)
            offset.append(off)
            blocks.append(sparse.csr_matrix(form))
            starts.append(size)
            rows.append(row)
            size += idx.size
            row += 1
    # the assembly's groups of like laws (by_batch_key of its nonlinear slots, in that order)
    for members, (law, p_rows, x_rows, _, _) in zip(by_batch_key(assembly.nonlinear), assembly._groups, strict=True):
        nonlinear.append((law, p_rows, x_rows, np.stack([nonlinear_rows[sl.name] for sl in members], axis=1)))
    cat = (lambda a, dt: np.concatenate(a).astype(dt) if a else np.zeros(0, dtype=dt))  # noqa: E731
    matrix = sparse.block_diag(blocks, format="csr") if blocks else sparse.csr_matrix((0, 0))
    return _LinearForms(cat(index, np.intp), cat(offset, np.float64), matrix, np.array(starts, dtype=np.intp),
                        np.array(rows, dtype=np.intp), tuple(nonlinear))


@dataclass(frozen=True, eq=False)
class EnergyTerms:
    """The power and energy terms of an assembled system.

    Parameters
    ----------
    assembly : Assembly
        The assembled system.
    rate_names : tuple of (str, str)
        ``(category, source)`` of every integrated rate: first ``("road_work", road)``
        per tyre, then the dissipations.
    stored_names : tuple of (str, str)
        ``(category, source)`` of every stored energy.
    tyres : tuple of (int, float, float)
        ``(dof index, k_t, c_t)`` behind every road input.
    suspension_damping : numpy.ndarray
        ``C_s``, the damping matrix less the tyre dampers (symmetric), N·s/m.
    spring_stiffness : numpy.ndarray
        ``K_s``, the stiffness matrix less the tyres (symmetric), N/m.
    forms : _LinearForms
        The dissipation forms of every linear law, stacked (one sparse product per call).
    """

    assembly: Assembly
    rate_names: tuple[tuple[str, str], ...]
    stored_names: tuple[tuple[str, str], ...]
    tyres: tuple[tuple[int, float, float], ...]
    suspension_damping: np.ndarray
    spring_stiffness: np.ndarray
    forms: _LinearForms

    def _split(self, z: np.ndarray, u: np.ndarray) -> tuple:
        n = self.assembly.n_dof
        r = len(self.tyres)
        y, v = z[:n], z[n:2 * n]
        tyres = self.tyres
        rel = np.stack([u[j] - y[d] for j, (d, _, _) in enumerate(tyres)])
        relv = np.stack([u[r + j] - v[d] for j, (d, _, _) in enumerate(tyres)])
        kt = np.array([k for _, k, _ in tyres]).reshape((-1,) + (1,) * (z.ndim - 1))
        ct = np.array([c for _, _, c in tyres]).reshape(kt.shape)
        return y, v, rel, relv, kt, ct

    def _law_inputs(self, sl, z: np.ndarray) -> tuple:
        asm = self.assembly
        p = z[asm.pressure_slice][sl.nodes]
        if sl.law.is_linear:
            return p - asm.reference_pressure, z[sl.states], 0.0
        return p, z[sl.states], asm.reference_pressure

    def rates(self, z: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Every rate of :attr:`rate_names` in W, at states ``z`` and input ``u = [ξ, ξ̇]``.

        Parameters
        ----------
        z : numpy.ndarray
            ``(n_z,)`` or ``(n_z, nt)`` states of the assembly.
        u : numpy.ndarray
            ``(2 r,)`` or ``(2 r, nt)``.

        Returns
        -------
        numpy.ndarray
            ``(n_rates,)`` or ``(n_rates, nt)``.
        """
        mech = self.assembly.system.mechanics
        r = len(mech.road_names)
        _, v, rel, relv, kt, ct = self._split(z, u)
        out = np.empty((len(self.rate_names),) + z.shape[1:])
        out[:r] = u[r:2 * r] * (kt * rel + ct * relv)
        out[r:2 * r] = ct * relv ** 2
        out[2 * r] = np.einsum("i...,ij,j...->...", v, self.suspension_damping, v)
        fm = self.forms
        if fm.rows.size:
            w = z[fm.index] - fm.offset.reshape((-1,) + (1,) * (z.ndim - 1))
            out[fm.rows] = np.add.reduceat(w * (fm.matrix @ w), fm.starts, axis=0)
        zz = z if z.ndim > 1 else z[:, None]     # the groups' fields broadcast on a sample axis
        for law, p_rows, x_rows, rows in fm.nonlinear:          # every law of a group at once
            out[rows] = law.dissipation(zz[p_rows], zz[x_rows]).reshape(rows.shape + z.shape[1:])
        return out

    def stored(self, z: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Every stored energy of :attr:`stored_names` in J.

        Parameters
        ----------
        z : numpy.ndarray
            ``(n_z,)`` or ``(n_z, nt)``.
        u : numpy.ndarray
            ``(2 r,)`` or ``(2 r, nt)``.

        Returns
        -------
        numpy.ndarray
            ``(n_stored,)`` or ``(n_stored, nt)``.
        """
        asm = self.assembly
        mech = asm.system.mechanics
        y, v, rel, _, kt, _ = self._split(z, u)
        quad = lambda a, m: 0.5 * np.einsum("i...,ij,j...->...", a, m, a)[None]  # noqa: E731
        dp = z[asm.pressure_slice] - asm.reference_pressure
        shape = (-1,) + (1,) * (z.ndim - 1)
        out = [quad(v, np.asarray(mech.mass)), quad(y, self.spring_stiffness), 0.5 * kt * rel ** 2,
               0.5 * asm.node_capacitance.reshape(shape) * dp ** 2]
        for sl in asm.slots:
            if sl.law.storage_category:
                out.append(np.asarray(sl.law.stored_energy(*self._law_inputs(sl, z)), dtype=np.float64)[None])
        return np.concatenate(out, axis=0)


def energy_terms(assembly: Assembly) -> EnergyTerms:
    """The energy terms of an assembled system.

    Parameters
    ----------
    assembly : Assembly
        From :func:`hiirs.system.assemble.assemble`.

    Returns
    -------
    EnergyTerms

    Raises
    ------
    ModelError
        For a stiffness or damping matrix that is not symmetric (it would not derive
        from a potential / a dissipation function).
    """
    mech = assembly.system.mechanics
    c_s = np.array(mech.damping, dtype=np.float64)
    k_s = np.array(mech.stiffness, dtype=np.float64)
    tyres = tuple(mech.tyre(name) for name in mech.road_names)
    for d, kt, ct in tyres:
        k_s[d, d] -= kt
        c_s[d, d] -= ct
    for label, m in (("stiffness", k_s), ("damping", c_s)):
        if not np.allclose(m, m.T, rtol=1e-12, atol=1e-12 * np.abs(m).max()):
            raise ModelError(f"energy balance: the {label} matrix is not symmetric")
    rates = [("road_work", name) for name in mech.road_names]
    rates += [("tyre_damping", name) for name in mech.road_names] + [("suspension_damping", "suspension")]
    stored = [("kinetic", "body and wheels"), ("springs", "springs")]
    stored += [("tyres", name) for name in mech.road_names]
    stored += [("oil", node) for node in assembly.system.network.all_nodes]
    for sl in assembly.slots:
        rates += [(cat, sl.name) for cat in sl.law.dissipation_categories]
        if sl.law.storage_category:
            stored.append((sl.law.storage_category, sl.name))
    return EnergyTerms(assembly, tuple(rates), tuple(stored), tyres, readonly(0.5 * (c_s + c_s.T)),
                       readonly(0.5 * (k_s + k_s.T)), _stack_forms(assembly, 2 * len(tyres) + 1))


def augment(terms: EnergyTerms, rhs: Callable, jac: object, road: Callable) -> tuple:
    """The system extended by the cumulative energies (quadrature states, zero at the start).

    Parameters
    ----------
    terms : EnergyTerms
        The rates to integrate.
    rhs : callable
        ``rhs(t, z)`` of the assembly.
    jac : callable, sparse matrix, array or None
        Its Jacobian as given to ``solve_ivp`` (``None`` for an explicit method).
    road : callable
        ``road(t) -> [ξ, ξ̇]``.

    Returns
    -------
    tuple
        ``(rhs, jac, z0, scale)`` of the extended system: the quadrature rows of the
        Jacobian are left zero (they feed nothing back) and their scale is so large that
        they take no part in step control.
    """
    asm = terms.assembly
    nz, ne = asm.z0.size, len(terms.rate_names)

    def extended(t, ze):
        z = ze[:nz]
        return np.concatenate([rhs(t, z), terms.rates(z, road(t))])

    def grow(m):
        if sparse.issparse(m):
            return sparse.block_diag((m, sparse.csc_matrix((ne, ne))), format="csc")
        out = np.zeros((nz + ne, nz + ne))
        out[:nz, :nz] = m
        return out

    if jac is None:
        new_jac = None
    elif callable(jac):
        new_jac = lambda t, ze: grow(jac(t, ze[:nz]))  # noqa: E731
    else:
        new_jac = grow(jac)
    z0 = np.concatenate([asm.z0, np.zeros(ne)])
    scale = np.concatenate([asm.scale, np.full(ne, _QUADRATURE_SCALE)])
    return extended, new_jac, z0, scale


def energy_record(terms: EnergyTerms, t: np.ndarray, ze: np.ndarray, road: Callable) -> EnergyRecord:
    """The record of an extended run (:func:`augment`) at its output times.

    Parameters
    ----------
    terms : EnergyTerms
        The terms that were integrated.
    t : numpy.ndarray
        ``(nt,)`` output times, s.
    ze : numpy.ndarray
        ``(n_z + n_rates, nt)`` extended states at ``t``.
    road : callable
        ``road(t) -> [ξ, ξ̇]`` (array ``t``).

    Returns
    -------
    EnergyRecord
    """
    nz = terms.assembly.z0.size
    return EnergyRecord(readonly(t), terms.rate_names, readonly(ze[nz:].T), terms.stored_names,
                        readonly(terms.stored(ze[:nz], road(t)).T))
