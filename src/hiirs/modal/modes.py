"""Vibration modes and their modal quantities (paper Eq. 40).

For an eigenvalue ``lambda``: natural frequency ``f_n = |lambda| / (2 pi)`` (Hz)
and damping ratio ``zeta = -Re(lambda) / |lambda|`` (negative for a growing mode;
the paper prints ``|Re lambda|``, which coincides for stable modes). The labels come
from the roles of the degrees of freedom (:mod:`hiirs.modal.labels`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from hiirs.errors import ConfigError, ModelError
from hiirs.modal._arrays import complex_to_dict, frozen
from hiirs.modal.labels import assign_labels, component_roles, label_mode
from hiirs.numerics.grid import rad_to_hz

__all__ = [
    "Mode",
    "component_roles",
    "modal_quantities",
    "normalise_shape",
    "label_mode",
    "assign_labels",
    "modes_from_result",
    "modal_assurance",
    "match_modes",
]


def modal_quantities(eigenvalue: complex) -> tuple[float, float]:
    """Natural frequency (Hz) and damping ratio of an eigenvalue (Eq. 40).

    Parameters
    ----------
    eigenvalue : complex
        ``lambda`` in 1/s.

    Returns
    -------
    (float, float)
        ``|lambda| / (2 pi)`` and ``-Re(lambda) / |lambda|`` (NaN for ``lambda = 0``).
    """
    lam = complex(eigenvalue)
    mag = abs(lam)
    zeta = -lam.real / mag if mag > 0 else math.nan
    return float(rad_to_hz(mag)), zeta


#: Components whose magnitudes differ by less than this (relative) count as tied.
TIE_TOLERANCE = 1e-9


def normalise_shape(shape: np.ndarray) -> np.ndarray:
    """Scale a mode shape so that its largest-magnitude component is exactly 1.

    Parameters
    ----------
    shape : array_like of complex, shape (m,)

    Returns
    -------
    numpy.ndarray of complex128, shape (m,)
        ``shape / shape[j]`` with ``j`` the first component whose magnitude is within
        :data:`TIE_TOLERANCE` (relative) of the largest; the entry ``j`` is set to
        exactly ``1 + 0j`` and a tied component a rounding above 1 to magnitude 1, so
        the largest magnitude is exactly 1.

    Raises
    ------
    ModelError
        If the shape is empty, zero or not finite.
    """
    v = np.asarray(shape, dtype=complex).ravel()
    if v.size == 0 or not np.all(np.isfinite(v)) or not np.any(v != 0):
        raise ModelError(f"shape: got {v!r}, expected a finite non-zero vector")
    mag = np.abs(v)
    # components tied with the largest within rounding (a symmetric car's wheels) give
    # the first of them, so that the shape does not follow the last bits; any of them
    # left a rounding above 1 is set to magnitude 1
    j = int(np.flatnonzero(mag >= (1.0 - TIE_TOLERANCE) * mag.max())[0])
    out = v / v[j]
    over = np.abs(out) > 1.0
    out[over] /= np.abs(out[over])
    out[j] = 1.0 + 0.0j
    return out


@dataclass(frozen=True)
class Mode:
    """One vibration mode.

    Attributes
    ----------
    eigenvalue : complex
        1/s.
    frequency_hz : float
        ``|lambda| / (2 pi)``.
    damping_ratio : float
        ``-Re(lambda) / |lambda|``.
    shape : numpy.ndarray of complex128, shape (m,), read-only
        Mechanical part of the eigenvector, largest-magnitude component exactly 1.
    label : str
    dof_names : tuple of str, length m
    multiplicity : int
        Algebraic multiplicity of the eigenvalue.
    """

    eigenvalue: complex
    frequency_hz: float
    damping_ratio: float
    shape: np.ndarray
    label: str
    dof_names: tuple[str, ...]
    multiplicity: int = 1

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation (complex numbers as ``{"re", "im"}``)."""
        return {
            "eigenvalue": complex_to_dict(self.eigenvalue),
            "frequency_hz": float(self.frequency_hz),
            "damping_ratio": float(self.damping_ratio),
            "shape": {name: complex_to_dict(z) for name, z in zip(self.dof_names, self.shape)},
            "label": self.label,
            "dof_names": list(self.dof_names),
            "multiplicity": int(self.multiplicity),
        }


def modes_from_result(result: object, dof_indices: Sequence[int], dof_names: Sequence[str],
                      roles: Sequence[str | None] | None = None,
                      positions: Sequence[tuple[float, float] | None] | None = None, *,
                      mass: np.ndarray | None = None,
                      hydraulic_shares: Sequence[float] | None = None) -> tuple[Mode, ...]:
    """Build :class:`Mode` objects from an eigen-solution.

    Parameters
    ----------
    result : NEPResult
        Output of :func:`hiirs.modal.solve_nep` (anything with ``eigenvalues`` (k,),
        ``eigenvectors`` (k, n) and optionally ``multiplicities`` (k,)).
    dof_indices : sequence of int, length m
        Positions of the mechanical DOFs in the eigenvector (the matrix may be
        augmented with hydraulic unknowns).
    dof_names : sequence of str, length m
        Their names (``mechanics.dof_names``).
    roles : sequence of (str or None), length m, optional
        Their roles (:func:`component_roles`), from which the labels are derived;
        default None: no roles, every mode is labelled ``"mode k"``.
    positions : sequence of ((float, float) or None), length m, optional
        Wheel positions per DOF (:func:`hiirs.modal.labels.component_positions`), for the
        labels of a four-wheeled car; default None (unknown).
    mass : array_like, shape (m, m), optional
        Mass matrix of the mechanical DOFs (in the order of ``dof_indices``), for the
        kinetic energies the labels compare; default None (components in own units).
    hydraulic_shares : sequence of float, optional
        The circuit's share of each mode's participation
        (:func:`hiirs.modal.labels.hydraulic_shares`); default None (none).

    Returns
    -------
    tuple of Mode
        In the order of ``result.eigenvalues``, each labelled from its own shape and
        energy by :func:`assign_labels` (modes of one character numbered by frequency);
        generic labels are numbered from 1.

    Raises
    ------
    ConfigError
        If indices, names and roles disagree in length or indices are out of range.
    ModelError
        If a mechanical shape is zero.
    """
    ev = np.asarray(result.eigenvalues, dtype=complex)  # type: ignore[attr-defined]
    vecs = np.asarray(result.eigenvectors, dtype=complex)  # type: ignore[attr-defined]
    mult = np.asarray(getattr(result, "multiplicities", np.ones(ev.size, dtype=int)))
    idx = [int(i) for i in dof_indices]
    names = tuple(str(x) for x in dof_names)
    if len(idx) != len(names):
        raise ConfigError("dof_names", names, f"{len(idx)} names, one per entry of dof_indices")
    role_list = (None,) * len(idx) if roles is None else tuple(roles)
    if len(role_list) != len(idx):
        raise ConfigError("roles", role_list, f"{len(idx)} roles, one per entry of dof_indices")
    n = vecs.shape[1] if vecs.ndim == 2 else 0
    bad = [i for i in idx if not 0 <= i < n]
    if bad or len(set(idx)) != len(idx):
        raise ConfigError("dof_indices", tuple(idx), f"distinct integers in [0, {n})")
    shapes = [normalise_shape(vecs[k, idx]) for k in range(ev.size)]
    labels = assign_labels(shapes, role_list, None if positions is None else [positions[i] for i in idx],
                           mass=mass, hydraulic_shares=hydraulic_shares, eigenvalues=ev)
    modes = []
    for k, lam in enumerate(ev):
        f, z = modal_quantities(lam)
        shape = shapes[k]
        modes.append(
            Mode(
                eigenvalue=complex(lam),
                frequency_hz=f,
                damping_ratio=z,
                shape=frozen(shape, complex),
                label=labels[k],
                dof_names=names,
                multiplicity=int(mult[k]),
            )
        )
    return tuple(modes)


def _shape_matrix(modes, what: str) -> np.ndarray:
    rows = [np.asarray(m.shape if isinstance(m, Mode) else m, dtype=complex).ravel() for m in modes]
    if not rows or len({r.size for r in rows}) != 1:
        raise ModelError(f"{what}: got {len(rows)} shapes of lengths {sorted({r.size for r in rows})}, "
                         "expected one or more of one length")
    return np.array(rows)


def modal_assurance(a: Sequence, b: Sequence, weight: np.ndarray | None = None) -> np.ndarray:
    """Modal assurance criterion between two sets of mode shapes (same DOFs).

    ``MAC_ij = |a_iᴴ W b_j|² / ((a_iᴴ W a_i)(b_jᴴ W b_j))``: 1 for the same shape, 0 for
    ``W``-orthogonal shapes, independent of normalisation and complex scale.

    Parameters
    ----------
    a, b : sequence of Mode or array_like of complex, each of shape (m,)
        The shapes (e.g. ``analysis.modes`` of two cars with the same DOFs).
    weight : array_like, shape (m, m), optional
        ``W``, e.g. the mass matrix (energy-weighted); default identity.

    Returns
    -------
    numpy.ndarray of float, shape (len(a), len(b))

    Raises
    ------
    ModelError
        If the shapes are empty or of different lengths.
    """
    x, y = _shape_matrix(a, "a"), _shape_matrix(b, "b")
    if x.shape[1] != y.shape[1]:
        raise ModelError(f"b: shapes of length {y.shape[1]}, expected {x.shape[1]} (those of a)")
    w = np.eye(x.shape[1]) if weight is None else np.asarray(weight, dtype=float)
    if w.shape != (x.shape[1], x.shape[1]):
        raise ModelError(f"weight: got shape {w.shape}, expected {(x.shape[1], x.shape[1])}")
    cross = np.conj(x) @ w @ y.T
    na = np.real(np.einsum("ij,jk,ik->i", np.conj(x), w, x))
    nb = np.real(np.einsum("ij,jk,ik->i", np.conj(y), w, y))
    return np.abs(cross) ** 2 / np.outer(na, nb)


def match_modes(a: Sequence, b: Sequence, weight: np.ndarray | None = None,
                min_mac: float = 0.9) -> tuple[tuple[int, int, float], ...]:
    """Pair the modes of two analyses by shape (largest total MAC), not by label.

    Parameters
    ----------
    a, b : sequence of Mode or array_like
        As :func:`modal_assurance`.
    weight : array_like, shape (m, m), optional
        As :func:`modal_assurance`.
    min_mac : float, optional
        Pairs below this MAC are left out (no like in the other set); default 0.9.

    Returns
    -------
    tuple of (int, int, float)
        ``(i, j, MAC_ij)`` in increasing ``i``.
    """
    from scipy.optimize import linear_sum_assignment

    mac = modal_assurance(a, b, weight)
    rows, cols = linear_sum_assignment(-mac)
    return tuple((int(i), int(j), float(mac[i, j])) for i, j in zip(rows, cols) if mac[i, j] >= min_mac)
