"""The energy terms (:mod:`hiirs.simulation.energy`) packed for the compiled integrator:
the tables of :func:`hiirs.laws.kernels_energy.energy_rates`, the energy run's passengers.

On ``x = [z; u]`` the rates are formed as :meth:`EnergyTerms.rates
<hiirs.simulation.energy.EnergyTerms.rates>` forms them: the differences ``w``
(``ξ_j − y_d``, ``ξ̇_j − ẏ_d``, a state less its offset), their combinations ``l = G w``
and the products ``l_a l_b`` summed into each rate; the nonlinear laws' groups as they are.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse

__all__ = ["packed_energy"]


class _Tables:
    """``w`` (rows of ``S`` and ``o``), ``l`` (rows of ``G``) and the pairs, grown row by row."""

    def __init__(self, n_x: int) -> None:
        self.n_x, self.s, self.o, self.g, self.pairs = n_x, [], [], [], []

    def w(self, entries: list, offset: float = 0.0) -> int:
        self.s.append(entries)
        self.o.append(offset)
        return len(self.s) - 1

    def l(self, entries: list) -> int:
        self.g.append(entries)
        return len(self.g) - 1

    def pair(self, rate: int, a: int, b: int) -> None:
        self.pairs.append((rate, a, b))

    def matrices(self) -> tuple:
        def csr(rows, n_cols):
            ptr = np.cumsum([0] + [len(r) for r in rows])
            idx = [c for r in rows for c, _ in r]
            val = [v for r in rows for _, v in r]
            return sparse.csr_matrix((np.array(val, dtype=np.float64), np.array(idx, dtype=np.intp), ptr),
                                     shape=(len(rows), n_cols))
        pairs = np.array(self.pairs, dtype=np.int64).reshape(-1, 3)
        return csr(self.s, self.n_x), np.array(self.o, dtype=np.float64), csr(self.g, len(self.s)), pairs


def _mechanics(tab: _Tables, terms: object, nz: int) -> None:
    """Road work, tyre damping and the suspension dampers."""
    n = terms.assembly.n_dof
    r = len(terms.tyres)
    for j, (d, kt, ct) in enumerate(terms.tyres):
        rel = tab.w([(nz + j, 1.0), (d, -1.0)])
        relv = tab.w([(nz + r + j, 1.0), (n + d, -1.0)])
        road_v = tab.l([(tab.w([(nz + r + j, 1.0)]), 1.0)])
        tab.pair(j, road_v, tab.l([(rel, kt), (relv, ct)]))
        tab.pair(r + j, tab.l([(relv, ct)]), tab.l([(relv, 1.0)]))
    c_s = terms.suspension_damping
    v = [tab.w([(n + i, 1.0)]) for i in range(n)]
    for i in range(n):
        row = [(v[k], float(c_s[i, k])) for k in np.flatnonzero(c_s[i])]
        if row:
            tab.pair(2 * r, tab.l([(v[i], 1.0)]), tab.l(row))


def _linear_laws(tab: _Tables, terms: object) -> None:
    """Every linear law's ``wᵀ M w``, its forms' blocks of ``EnergyTerms.forms``."""
    fm = terms.forms
    w = [tab.w([(int(i), 1.0)], float(o)) for i, o in zip(fm.index, fm.offset, strict=True)]
    m = fm.matrix.tocsr()
    ends = list(fm.starts[1:]) + [len(w)]
    for start, end, rate in zip(fm.starts, ends, fm.rows, strict=True):
        for k in range(start, end):
            cols = m.indices[m.indptr[k]:m.indptr[k + 1]]
            vals = m.data[m.indptr[k]:m.indptr[k + 1]]
            if cols.size:
                tab.pair(int(rate), tab.l([(w[k], 1.0)]), tab.l([(w[c], float(v)) for c, v in zip(cols, vals)]))


def packed_energy(terms: object) -> tuple | None:
    """The energy terms as the passengers of the compiled integrator.

    Parameters
    ----------
    terms : EnergyTerms
        From :func:`hiirs.simulation.energy.energy_terms`.

    Returns
    -------
    tuple or None
        ``(energy_rates_pointer, ints, floats, n_rates)``
        (:attr:`hiirs.numerics.ode.compiled.CompiledForm.passengers`), or None when a
        nonlinear law has no compiled dissipation.
    """
    from hiirs.laws import kernels_energy      # numba loads only when the engine is asked for

    nz = terms.assembly.z0.size
    tab = _Tables(nz + 2 * len(terms.tyres))
    _mechanics(tab, terms, nz)
    _linear_laws(tab, terms)
    packed = kernels_energy.pack(tab.matrices(), list(terms.forms.nonlinear))
    if packed is None:
        return None
    return (kernels_energy.energy_rates_pointer, *packed, len(terms.rate_names))
