"""Square-root balanced truncation of an exported linear model (scipy only).

The Gramians solve ``A P + P Aᵀ + B Bᵀ = 0`` and ``Aᵀ Q + Q A + Cᵀ W² C = 0``
(:func:`scipy.linalg.solve_continuous_lyapunov`, on ``A`` balanced by a diagonal state
scaling). ``W`` weighs each output by the inverse of its H2 norm ``sqrt(c_i P c_iᵀ)``, so
that accelerations, travels, loads and pressures count alike whatever their units. With
``P = L_c L_cᵀ``, ``Q = L_o L_oᵀ`` (symmetric eigen-factorisations, negative round-off
clipped) and ``L_oᵀ L_c = U Σ Vᵀ``, the Hankel singular values are ``Σ`` and the model of
order ``N`` is ``T⁻ A T``, ``T⁻ B``, ``C T``, ``D`` with ``T = L_c V_N Σ_N^{-1/2}``,
``T⁻ = Σ_N^{-1/2} U_Nᵀ L_oᵀ``. It is stable and ``‖W (G − G_N)‖_∞ ≤ 2 Σ_{k>N} σ_k``
(Glover's bound, on the weighted outputs).
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

from hiirs.errors import ModelError
from hiirs.export.model import Channel, LinearModel

__all__ = ["hankel_singular_values", "balanced_truncation"]


def _factor(g: np.ndarray) -> np.ndarray:
    """``L`` with ``L Lᵀ = g`` for a symmetric positive semi-definite ``g`` (round-off clipped)."""
    w, v = linalg.eigh(0.5 * (g + g.T))
    return v * np.sqrt(np.clip(w, 0.0, None))[None, :]


def _gramian_factors(model: LinearModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(L_c, L_o, output weights, state scaling)`` of the scaled model."""
    if not np.all(np.linalg.eigvals(model.a).real < 0):
        raise ModelError("balanced truncation needs a stable model (every eigenvalue of A in the left half-plane)")
    _, (scale, _) = linalg.matrix_balance(model.a, permute=False, separate=True)
    a = model.a * scale[None, :] / scale[:, None]
    b = model.b / scale[:, None]
    c = model.c * scale[None, :]
    p = linalg.solve_continuous_lyapunov(a, -b @ b.T)
    norms = np.sqrt(np.clip(np.einsum("in,nm,im->i", c, p, c), 0.0, None))
    weights = np.divide(1.0, norms, out=np.ones_like(norms), where=norms > 0)
    cw = c * weights[:, None]
    q = linalg.solve_continuous_lyapunov(a.T, -cw.T @ cw)
    return _factor(p), _factor(q), weights, scale


def hankel_singular_values(model: LinearModel) -> np.ndarray:
    """The Hankel singular values of the output-weighted model, largest first.

    Parameters
    ----------
    model : LinearModel
        A stable model.

    Returns
    -------
    numpy.ndarray
    """
    lc, lo, _, _ = _gramian_factors(model)
    return linalg.svdvals(lo.T @ lc)


def balanced_truncation(model: LinearModel, order: int) -> LinearModel:
    """The balanced truncation of ``model`` to ``order`` states.

    Parameters
    ----------
    model : LinearModel
        A stable model.
    order : int
        States kept, ``1 ≤ order ≤`` the number of nonzero Hankel singular values.

    Returns
    -------
    LinearModel
        States ``balanced[k]``; ``metadata["reduction"]`` holds the order, the full order, the
        Hankel singular values, the error bound ``2 Σ_{k>N} σ_k`` and the output weights.
    """
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 1:
        raise ModelError(f"order: got {order!r}, expected a positive integer")
    lc, lo, weights, scale = _gramian_factors(model)
    u, sv, vt = linalg.svd(lo.T @ lc)
    rank = int(np.count_nonzero(sv > sv[0] * 1e-14))
    if order > rank:
        raise ModelError(f"order: got {order}, expected at most {rank} (the nonzero Hankel singular values)")
    root = 1.0 / np.sqrt(sv[:order])
    t = (lc @ vt[:order].T) * root[None, :]
    ti = root[:, None] * (u[:, :order].T @ lo.T)
    a = model.a * scale[None, :] / scale[:, None]
    b = model.b / scale[:, None]
    c = model.c * scale[None, :]
    ar, br, cr = ti @ a @ t, ti @ b, c @ t
    bound = 2.0 * float(sv[order:].sum())
    ev = np.linalg.eigvals(ar)
    meta = dict(model.metadata)
    meta.update({"order": order, "max_real_eigenvalue": float(ev.real.max()), "stable": bool(ev.real.max() < 0),
                 "reduction": {"method": "square-root balanced truncation", "order": order,
                               "full_order": int(model.a.shape[0]), "hankel_singular_values": sv.tolist(),
                               "error_bound": bound,
                               "error_bound_meaning": "H-infinity norm of the output-weighted error W (G - G_r)",
                               "output_weights": {o.name: float(w) for o, w in zip(model.outputs, weights)}}})
    states = tuple(Channel(f"balanced[{k + 1}]", "1", "balanced state (no physical unit)") for k in range(order))
    return LinearModel(ar, br, cr, model.d, model.inputs, model.outputs, states, meta)
