"""Modal quantities and mode labels (paper Eq. 40).

For an eigenvalue ``lambda``: natural frequency ``f_n = |lambda| / (2 pi)`` (Hz)
and damping ratio ``zeta = -Re(lambda) / |lambda|`` (negative for a growing mode;
the paper prints ``|Re lambda|``, which coincides for stable modes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from hiirs.errors import ConfigError, ModelError
from hiirs.modal._arrays import complex_to_dict, frozen

__all__ = [
    "Mode",
    "HALF_CAR_DOFS",
    "modal_quantities",
    "normalise_shape",
    "label_mode",
    "assign_labels",
    "modes_from_result",
]

#: Degree-of-freedom names of the half car (wheels left/right, body heave, roll).
HALF_CAR_DOFS = ("y_wl", "y_wr", "y_b", "theta")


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
    return mag / (2.0 * math.pi), zeta


def normalise_shape(shape: np.ndarray) -> np.ndarray:
    """Scale a mode shape so that its largest-magnitude component is exactly 1.

    Parameters
    ----------
    shape : array_like of complex, shape (m,)

    Returns
    -------
    numpy.ndarray of complex128, shape (m,)
        ``shape / shape[j]`` with ``j = argmax |shape|`` (first one on ties); the
        entry ``j`` is set to exactly ``1 + 0j``.

    Raises
    ------
    ModelError
        If the shape is empty, zero or not finite.
    """
    v = np.asarray(shape, dtype=complex).ravel()
    if v.size == 0 or not np.all(np.isfinite(v)) or not np.any(v != 0):
        raise ModelError(f"shape: got {v!r}, expected a finite non-zero vector")
    j = int(np.argmax(np.abs(v)))
    out = v / v[j]
    out[j] = 1.0 + 0.0j
    return out


def label_mode(shape: np.ndarray, dof_names: Sequence[str], index: int) -> str:
    """Label a mode from its shape.

    With the half-car names :data:`HALF_CAR_DOFS` present (any order), the
    component of largest magnitude decides: ``y_b`` -> ``"bounce"``, ``theta`` ->
    ``"roll"``; a wheel -> ``"wheel hop synchronous"`` if
    ``Re(y_wr / y_wl) >= 0`` else ``"wheel hop oppositional"``. Components are
    compared in their own units (m and rad), as in the paper's Table 3. Without
    these names the label is ``"mode {index}"``.

    Parameters
    ----------
    shape : array_like of complex, shape (m,)
    dof_names : sequence of str, length m
    index : int
        1-based mode number used for generic labels.

    Returns
    -------
    str
    """
    v = np.asarray(shape, dtype=complex).ravel()
    names = tuple(dof_names)
    if len(names) != v.size:
        raise ModelError(f"dof_names: got {len(names)} names for a shape of length {v.size}, expected equal lengths")
    if not set(HALF_CAR_DOFS) <= set(names):
        return f"mode {index}"
    pos = {name: names.index(name) for name in HALF_CAR_DOFS}
    sub = np.array([v[pos[name]] for name in HALF_CAR_DOFS])
    dom = HALF_CAR_DOFS[int(np.argmax(np.abs(sub)))]
    if dom == "y_b":
        return "bounce"
    if dom == "theta":
        return "roll"
    wl, wr = sub[0], sub[1]
    ref, other = (wl, wr) if abs(wl) >= abs(wr) else (wr, wl)
    return "wheel hop synchronous" if (other / ref).real >= 0 else "wheel hop oppositional"


_CHARACTERS = ("bounce", "roll", "wheel hop synchronous", "wheel hop oppositional")


def assign_labels(shapes: Sequence[np.ndarray], dof_names: Sequence[str]) -> tuple[str, ...]:
    """Label a set of modes together, each label used at most once per set.

    Each shape gets four scores, relative to its largest component: ``|y_b|``
    (bounce), ``|θ|`` (roll), ``|y_wl + y_wr|/2`` (wheel hop synchronous) and
    ``|y_wl − y_wr|/2`` (wheel hop oppositional), components in their own units as in
    the paper's Table 3. The labels are assigned to maximise the total score (linear sum
    assignment), so that two modes never share a label; a mode left over when there are
    more than four gets the label of :func:`label_mode` with a number
    (``"wheel hop synchronous 2"``). Without the half-car names every mode is
    ``"mode k"``.

    Parameters
    ----------
    shapes : sequence of array_like of complex, each of shape (m,)
        Mode shapes (any normalisation).
    dof_names : sequence of str, length m

    Returns
    -------
    tuple of str
        One label per shape, in order.
    """
    from scipy.optimize import linear_sum_assignment

    names = tuple(dof_names)
    if not set(HALF_CAR_DOFS) <= set(names):
        return tuple(f"mode {k + 1}" for k in range(len(shapes)))
    pos = [names.index(n) for n in HALF_CAR_DOFS]
    scores = np.zeros((len(shapes), 4))
    for k, shape in enumerate(shapes):
        v = np.asarray(shape, dtype=complex).ravel()
        if v.size != len(names):
            raise ModelError(f"shapes[{k}]: length {v.size}, expected {len(names)} (one per DOF name)")
        wl, wr, yb, th = (v[i] for i in pos)
        scores[k] = [abs(yb), abs(th), abs(wl + wr) / 2, abs(wl - wr) / 2]
        top = np.max(np.abs(v))
        if top > 0:
            scores[k] /= top
    rows, cols = linear_sum_assignment(-scores)
    labels: list[str | None] = [None] * len(shapes)
    for r, c in zip(rows, cols):
        labels[r] = _CHARACTERS[c]
    used: dict[str, int] = {lab: 1 for lab in labels if lab is not None}
    for k, lab in enumerate(labels):
        if lab is None:
            base = label_mode(shapes[k], names, k + 1)
            used[base] = used.get(base, 0) + 1
            labels[k] = f"{base} {used[base]}" if used[base] > 1 else base
    return tuple(labels)  # type: ignore[arg-type]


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


def modes_from_result(result: object, dof_indices: Sequence[int], dof_names: Sequence[str]) -> tuple[Mode, ...]:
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
        Their names, e.g. :data:`HALF_CAR_DOFS`.

    Returns
    -------
    tuple of Mode
        In the order of ``result.eigenvalues``, labelled together by
        :func:`assign_labels` (no two modes share a label); generic labels are
        numbered from 1.

    Raises
    ------
    ConfigError
        If indices and names disagree in length or indices are out of range.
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
    n = vecs.shape[1] if vecs.ndim == 2 else 0
    bad = [i for i in idx if not 0 <= i < n]
    if bad or len(set(idx)) != len(idx):
        raise ConfigError("dof_indices", tuple(idx), f"distinct integers in [0, {n})")
    shapes = [normalise_shape(vecs[k, idx]) for k in range(ev.size)]
    labels = assign_labels(shapes, names)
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
