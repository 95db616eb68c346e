"""Mode labels from the shape and from where the mode's energy sits.

A mechanical model says which of its DOFs play which role
(:attr:`hiirs.mechanics.MechanicalModel.dof_roles`: ``"heave"``, ``"roll"``,
``"pitch"``, ``"wheel"``). The labeller never looks at DOF names. Each mode is labelled
on its own, in three steps:

1. **Hydraulics.** With a hydraulic network the eigenvalue's participation splits as
   ``yᵀB'(λ)y = 2λ yᵀMy + yᵀCy + yᵀH'(λ)y`` (``H`` the circuit's part of ``B``; ``B`` is
   complex symmetric, so ``y`` is also the left eigenvector). A mode whose circuit part
   ``|yᵀH'y|`` is at least :data:`HYDRAULIC_SHARE` of ``|2λ yᵀMy| + |yᵀCy| + |yᵀH'y|`` is a
   *hydraulic* mode: its frequency is the circuit's, the vehicle follows. Its label is
   ``"hydraulic "`` followed by the character of its shape (``"hydraulic warp"``).
2. **Body or wheels.** The kinetic energy ``m_i |v_i|²`` of the components (``m_i`` the
   diagonal of ``M``; 1 without a mass matrix, i.e. components compared in their own
   units) summed over the body DOFs and over the wheels: the larger decides.
3. **Shape.** A body mode is the body DOF with the most kinetic energy: heave ->
   ``"bounce"`` (``"heave"`` on a body that also pitches), roll -> ``"roll"``, pitch ->
   ``"pitch"``. A wheel mode is named from the wheels' motion:

   ==================================  ==============================================
   wheels                              label, by the largest score
   ==================================  ==============================================
   one                                 ``wheel hop``
   two                                 ``wheel hop synchronous`` ``|a + b|``,
                                       ``wheel hop oppositional`` ``|a - b|``
   four on two axles, one axle with    ``<axle> wheel hop in-phase`` ``|l + r|``,
   at least :data:`ONE_AXLE_SHARE` of  ``<axle> wheel hop anti-phase`` ``|l - r|``
   the wheels' kinetic energy
   four on two axles, both moving      ``wheel hop in-phase`` ``|FL + FR + RL + RR|``,
                                       ``wheel hop in-phase, axles opposed``
                                       ``|FL + FR - RL - RR|``,
                                       ``wheel hop anti-phase`` ``|FL - FR + RL - RR|``,
                                       ``warp`` ``|FL - FR - RL + RR|``
   ==================================  ==============================================

No label is ever given or changed because of another mode: two modes of the same
character share the base label, then numbered ``" (1)"``, ``" (2)"``, … in order of
frequency (:func:`assign_labels`). Scores and energies that agree to
:data:`SCORE_RESOLUTION` (relative) are ties, broken by the order of the tables above, so
that a label does not follow the last bits of a shape.
"""
from __future__ import annotations

import re

from typing import Sequence

import numpy as np

from hiirs.errors import ModelError
from hiirs.mechanics.model import DOF_ROLES

__all__ = ["base_label", "component_roles", "component_positions", "label_mode", "assign_labels", "hydraulic_shares",
           "label_inputs", "HYDRAULIC_SHARE", "ONE_AXLE_SHARE"]

#: Scores (relative to the largest of their kind) that differ by less are ties.
SCORE_RESOLUTION = 1e-6
#: Share of the circuit in a mode's participation from which the mode is hydraulic: twice
#: the mechanics' (inertia and damping). Vehicle modes of the presets sit at 0.02-0.56; a
#: wheel hop's share grows with the line length (fluid inertia), to 0.65 at 1.5 m lines.
HYDRAULIC_SHARE = 2.0 / 3.0
#: Share of the wheels' kinetic energy from which a four-wheel mode belongs to one axle.
ONE_AXLE_SHARE = 0.8
#: Label of each body role (the half car's bounce is ``"heave"`` on a body that pitches).
_BODY_LABELS = (("heave", "bounce"), ("roll", "roll"), ("pitch", "pitch"))


def component_roles(mechanics, dof_indices: Sequence[int] | None = None) -> tuple[str | None, ...]:
    """The role of each degree of freedom of a mechanical model, for the labeller.

    Parameters
    ----------
    mechanics : MechanicalModel
        Model whose :attr:`~hiirs.mechanics.MechanicalModel.dof_roles` are read.
    dof_indices : sequence of int, optional
        DOFs to report, in this order; default every DOF in model order.

    Returns
    -------
    tuple of (str or None)
        One entry per DOF: its role (one of :data:`hiirs.mechanics.DOF_ROLES`) or
        ``None`` if it plays none.
    """
    roles: list[str | None] = [None] * mechanics.n_dof
    for role in DOF_ROLES:
        for i in mechanics.role_indices(role):
            if roles[i] is None:
                roles[i] = role
    idx = range(mechanics.n_dof) if dof_indices is None else dof_indices
    return tuple(roles[int(i)] for i in idx)


def component_positions(mechanics) -> tuple[tuple[float, float] | None, ...]:
    """Where each wheel DOF meets the road (``None`` for other DOFs), for the labeller.

    Parameters
    ----------
    mechanics : MechanicalModel
        Its tyres (:meth:`~hiirs.mechanics.MechanicalModel.tyre`) tie each road input,
        and so each wheel position, to a wheel DOF.

    Returns
    -------
    tuple
        One entry per DOF: ``(x, y)`` in m or ``None``.
    """
    out: list[tuple[float, float] | None] = [None] * mechanics.n_dof
    wheels = set(mechanics.role_indices("wheel"))
    for road, pos in zip(mechanics.road_names, mechanics.wheel_positions):
        try:
            d = mechanics.tyre(road)[0]
        except ModelError:
            return (None,) * mechanics.n_dof
        if d in wheels:
            out[d] = pos
    return tuple(out)


def _axles(wheels: list[int], positions) -> dict[str, tuple[int, int]] | None:
    """``{"front": (left, right), "rear": (left, right)}`` of four wheels on two axles."""
    if positions is None or len(wheels) != 4 or any(positions[i] is None for i in wheels):
        return None
    xs = sorted({positions[i][0] for i in wheels})
    if len(xs) != 2:
        return None
    out = {}
    for axle, x in (("front", xs[1]), ("rear", xs[0])):
        pair = sorted((i for i in wheels if positions[i][0] == x), key=lambda i: -positions[i][1])
        if len(pair) != 2 or not positions[pair[0]][1] > 0 > positions[pair[1]][1]:
            return None
        out[axle] = (pair[0], pair[1])
    return out


def _positions(roles: Sequence[str | None], m: int, what: str) -> dict[str, list[int]]:
    roles = tuple(roles)
    if len(roles) != m:
        raise ModelError(f"roles: got {len(roles)} roles for {what} of length {m}, expected equal lengths")
    pos: dict[str, list[int]] = {r: [] for r in DOF_ROLES}
    for i, r in enumerate(roles):
        if r is None:
            continue
        if r not in pos:
            raise ModelError(f"roles[{i}]: got {r!r}, expected one of {list(DOF_ROLES)} or None")
        pos[r].append(i)
    return pos


def _argmax(scores: Sequence[float]) -> int:
    """Index of the largest score, ties (to :data:`SCORE_RESOLUTION` of the largest) to the first."""
    a = np.asarray(scores, dtype=float)
    top = float(np.max(a))
    return int(np.flatnonzero(a >= top - SCORE_RESOLUTION * max(top, np.finfo(float).tiny))[0])


def _body_label(v: np.ndarray, pos: dict[str, list[int]], w: np.ndarray) -> str:
    body = [(role, label, i) for role, label in _BODY_LABELS for i in pos[role]]
    role, label, _ = body[_argmax([w[i] * abs(v[i]) ** 2 for _, _, i in body])]
    if role == "heave" and pos["pitch"]:
        return "heave"
    return label


def _wheel_label(v: np.ndarray, wheels: list[int], axles, w: np.ndarray) -> str:
    if axles is None:
        if len(wheels) == 2:
            a, b = wheels
            return ("wheel hop synchronous", "wheel hop oppositional")[_argmax([abs(v[a] + v[b]), abs(v[a] - v[b])])]
        return "wheel hop"
    (fl, fr), (rl, rr) = axles["front"], axles["rear"]
    e_f, e_r = w[fl] * abs(v[fl]) ** 2 + w[fr] * abs(v[fr]) ** 2, w[rl] * abs(v[rl]) ** 2 + w[rr] * abs(v[rr]) ** 2
    for axle, (l, r), e in (("front", (fl, fr), e_f), ("rear", (rl, rr), e_r)):
        if e >= ONE_AXLE_SHARE * (e_f + e_r) * (1.0 - SCORE_RESOLUTION):
            return f"{axle} wheel hop " + ("in-phase", "anti-phase")[_argmax([abs(v[l] + v[r]), abs(v[l] - v[r])])]
    scores = [abs(v[fl] + v[fr] + v[rl] + v[rr]), abs(v[fl] + v[fr] - v[rl] - v[rr]),
              abs(v[fl] - v[fr] + v[rl] - v[rr]), abs(v[fl] - v[fr] - v[rl] + v[rr])]
    return ("wheel hop in-phase", "wheel hop in-phase, axles opposed", "wheel hop anti-phase",
            "warp")[_argmax(scores)]


def label_mode(shape: np.ndarray, roles: Sequence[str | None], index: int,
               positions: Sequence[tuple[float, float] | None] | None = None, *,
               mass: np.ndarray | None = None, hydraulic_share: float = 0.0) -> str:
    """Label one mode from its shape and where its energy sits (module docstring).

    Parameters
    ----------
    shape : array_like of complex, shape (m,)
        Mode shape (any normalisation).
    roles : sequence of (str or None), length m
        Role of each component (:func:`component_roles`), ``None`` for none.
    index : int
        1-based mode number used for the generic label ``"mode {index}"`` (no roles).
    positions : sequence of ((float, float) or None), length m, optional
        Wheel positions per component (:func:`component_positions`); with four wheels on
        two axles they give the axle characters. Default None: unknown.
    mass : array_like, shape (m, m) or (m,), optional
        Mass matrix (or its diagonal) of the components, for the kinetic energies; default
        None: every component weighs 1 (compared in its own units, m and rad).
    hydraulic_share : float, optional
        The circuit's share of the mode's participation (:func:`hydraulic_shares`); from
        :data:`HYDRAULIC_SHARE` on the label is ``"hydraulic <character>"``. Default 0.

    Returns
    -------
    str
    """
    v = np.asarray(shape, dtype=complex).ravel()
    pos = _positions(roles, v.size, "a shape")
    w = np.ones(v.size) if mass is None else np.asarray(mass, dtype=float)
    w = np.abs(np.diagonal(w)) if w.ndim == 2 else np.abs(w.ravel())
    if w.size != v.size:
        raise ModelError(f"mass: got {w.size} entries for a shape of length {v.size}, expected equal lengths")
    wheels = pos["wheel"]
    body = [i for role, _ in _BODY_LABELS for i in pos[role]]
    if not wheels and not body:
        return f"mode {index}"
    e_body = sum(w[i] * abs(v[i]) ** 2 for i in body)
    e_wheel = sum(w[i] * abs(v[i]) ** 2 for i in wheels)
    if body and (not wheels or e_body >= e_wheel * (1.0 - SCORE_RESOLUTION)):
        base = _body_label(v, pos, w)
    else:
        base = _wheel_label(v, wheels, _axles(wheels, None if positions is None else tuple(positions)), w)
    return f"hydraulic {base}" if hydraulic_share >= HYDRAULIC_SHARE else base


_REPEAT = re.compile(r" \((\d+)\)$")


def base_label(label: str) -> str:
    """A label without the number of its repeat: ``"roll (2)"`` -> ``"roll"``.

    A metric or target that names a mode by its base label (``bounce_frequency_hz``) takes
    the lowest-frequency mode of that base label, ``"bounce (1)"``, where the label repeats.

    Parameters
    ----------
    label : str

    Returns
    -------
    str
    """
    return _REPEAT.sub("", label)


def assign_labels(shapes: Sequence[np.ndarray], roles: Sequence[str | None],
                  positions: Sequence[tuple[float, float] | None] | None = None, *,
                  mass: np.ndarray | None = None, hydraulic_shares: Sequence[float] | None = None,
                  eigenvalues: Sequence[complex] | None = None) -> tuple[str, ...]:
    """Label a set of modes, each from its own shape and energy; repeats numbered by frequency.

    Each mode gets the label of :func:`label_mode`, whatever the other modes are. Modes
    whose labels coincide are numbered ``"roll (1)"``, ``"roll (2)"``, … in increasing
    frequency (``|eigenvalue|``; in the order given without eigenvalues or at equal
    frequency); a label held by one mode is not numbered. Without any role every mode is
    ``"mode k"``.

    Parameters
    ----------
    shapes : sequence of array_like of complex, each of shape (m,)
        Mode shapes (any normalisation).
    roles : sequence of (str or None), length m
        Role of each component (:func:`component_roles`), ``None`` for none.
    positions : sequence of ((float, float) or None), length m, optional
        Wheel positions per component (:func:`component_positions`). Default None.
    mass : array_like, shape (m, m) or (m,), optional
        Mass matrix of the components (:func:`label_mode`). Default None.
    hydraulic_shares : sequence of float, optional
        The circuit's share of each mode (:func:`hydraulic_shares`). Default None: 0.
    eigenvalues : sequence of complex, optional
        For the numbering by frequency. Default None: the order given.

    Returns
    -------
    tuple of str
        One label per shape, in order.
    """
    roles = tuple(roles)
    if positions is not None and len(tuple(positions)) != len(roles):
        raise ModelError(f"positions: got {len(tuple(positions))}, expected {len(roles)} (one per role)")
    k = len(shapes)
    share = np.zeros(k) if hydraulic_shares is None else np.asarray(hydraulic_shares, dtype=float).ravel()
    freq = np.arange(k, dtype=float) if eigenvalues is None else np.abs(np.asarray(eigenvalues, complex).ravel())
    if share.size != k or freq.size != k:
        raise ModelError(f"hydraulic_shares/eigenvalues: expected {k} values, one per shape")
    base = []
    for j, shape in enumerate(shapes):
        v = np.asarray(shape, dtype=complex).ravel()
        if v.size != len(roles):
            raise ModelError(f"shapes[{j}]: length {v.size}, expected {len(roles)} (one per role)")
        base.append(label_mode(v, roles, j + 1, positions, mass=mass, hydraulic_share=float(share[j])))
    out = list(base)
    for lab in set(base):
        same = [j for j in range(k) if base[j] == lab]
        if len(same) > 1 and not lab.startswith("mode "):
            for n, j in enumerate(sorted(same, key=lambda j: (freq[j], j)), start=1):
                out[j] = f"{lab} ({n})"
    return tuple(out)


def hydraulic_shares(b_prime: np.ndarray, mass: np.ndarray, damping: np.ndarray, s: np.ndarray,
                     shapes: np.ndarray) -> np.ndarray:
    """The circuit's share of each mode's participation ``yᵀB'(λ)y`` (module docstring).

    Parameters
    ----------
    b_prime : numpy.ndarray, shape S + (n, n)
        ``B'(λ)`` at each eigenvalue (``S`` any leading shape, e.g. ``(k,)``).
    mass, damping : numpy.ndarray, shape (n, n) or broadcastable to S + (n, n)
        ``M`` and ``C`` of the mechanics.
    s : numpy.ndarray of complex, shape S
        The eigenvalues.
    shapes : numpy.ndarray of complex, shape S + (n,)
        The mechanical eigenvectors (any normalisation).

    Returns
    -------
    numpy.ndarray of float, shape S
        ``|yᵀH'y| / (|2λ yᵀMy| + |yᵀCy| + |yᵀH'y|)`` with ``H' = B' − 2λM − C``, in [0, 1].
    """
    y = np.asarray(shapes, dtype=complex)
    lam = np.asarray(s, dtype=complex)[..., None, None]

    def quad(a):
        return np.einsum("...i,...ij,...j->...", y, a, y)

    inertia = quad(2.0 * lam * np.asarray(mass))
    damp = quad(np.broadcast_to(np.asarray(damping, dtype=complex), np.shape(b_prime)))
    hyd = quad(np.asarray(b_prime) - 2.0 * lam * np.asarray(mass) - np.asarray(damping))
    total = np.abs(inertia) + np.abs(damp) + np.abs(hyd)
    return np.where(total > 0, np.abs(hyd) / np.where(total > 0, total, 1.0), 0.0)


def label_inputs(system, s: np.ndarray, shapes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The mass matrix and the hydraulic shares of a (batched) system's modes, for the labels.

    ``B'`` by a central difference of :meth:`dynamic_stiffness` (step ``1e-6 max(|s|, 1)``),
    so that it runs on a system with a design axis (:mod:`hiirs.sweep.modal_batch`).

    Parameters
    ----------
    system : CoupledSystem
        One design or a batch (mechanics matrices ``(n, n)`` or ``(d, n, n)``).
    s : numpy.ndarray of complex, shape S
        Eigenvalues (``S = (k, d)`` for a batch of ``d`` designs).
    shapes : numpy.ndarray of complex, shape S + (n,)

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``M`` (as the mechanics hold it) and the shares, shape ``S`` (0 without a network).
    """
    mech = system.mechanics
    mass = np.asarray(mech.mass, dtype=float)
    s = np.asarray(s, dtype=complex)
    if system.network is None or s.size == 0:
        return mass, np.zeros(s.shape)
    h = 1e-6 * np.maximum(np.abs(s), 1.0)
    with np.errstate(all="ignore"):
        bp = (system.dynamic_stiffness(s + h) - system.dynamic_stiffness(s - h)) / (2.0 * h)[..., None, None]
    return mass, hydraulic_shares(bp, mass, np.asarray(mech.damping, dtype=float), s, shapes)
