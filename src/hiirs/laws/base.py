"""What a time-domain law is: states, terminal flows, node capacitance, and its linearisation.

A law describes one network element in the time domain. It has ``n_terminals`` (2 for
a series element: inlet, outlet; 1 for a shunt) and ``n_states`` internal states ``x``.
Given the pressures ``p`` of its terminal nodes it gives

* the flows ``q`` each terminal node sends into the element (``[Q_in, −Q_out]`` for a
  series element, the drawn flow for a shunt; the sign convention of
  :func:`hiirs.network.plan.admittance_parameters`), and
* the state derivatives ``ẋ``;

and it adds the lumped capacitance ``capacitance[j]`` (m³/Pa) to the node of terminal
``j`` (a line's end volumes, a compliance): the simulator owns the node pressures.

Linearised at its operating point ``(p0, x0)`` a law has the admittance matrix
(:func:`law_admittance`)

``Y(s) = ∂q/∂p + ∂q/∂x (sI − ∂ẋ/∂x)⁻¹ ∂ẋ/∂p + s diag(capacitance)``,

which must equal the admittance parameters of the element's ``transfer(s)`` (series) or
its ``admittance(s)`` (shunt): the test that the frequency-domain model is the
linearisation of the time-domain law.

**Energy.** Every law also says where the power it absorbs goes: the power
``Σ_j (p_j − p_ref) q_j`` its terminals put in is its dissipation rate
(``dissipation(p, x)``, one entry per name in ``dissipation_categories``, W) plus the rate
of change of its stored energy (``stored_energy(p, x, reference)``, J, zero at the
operating point, under ``storage_category``). A linear law stores ``½ δxᵀ S δx``
(``storage``); its dissipation is then the quadratic form
``absorbed − δxᵀ S ẋ`` of ``w = [δx, p]``, split into named ``parts`` (a motor's load
and internal resistance) and a remainder under ``category``.
:mod:`hiirs.simulation.energy` sums them into the time-domain energy balance.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from hiirs.numerics.arrays import as_s
from hiirs.errors import ModelError

__all__ = ["Law", "LinearLaw", "StateLimit", "batch_column", "law_admittance", "readonly"]


def readonly(a: object, dtype: type = np.float64) -> np.ndarray:
    """A read-only contiguous copy of ``a``.

    Parameters
    ----------
    a : array_like
        Values.
    dtype : type
        Element type of the copy.

    Returns
    -------
    numpy.ndarray
    """
    arr = np.array(a, dtype=dtype, copy=True)
    arr.setflags(write=False)
    return arr


def batch_column(values: object) -> float | np.ndarray:
    """One field of a batch of laws: a ``(k, 1)`` column, or a float when every law has
    the same value (the arithmetic on it is then Python's scalar, not an array's).

    Parameters
    ----------
    values : array_like
        ``(k,)`` the field of each law.

    Returns
    -------
    float or numpy.ndarray
    """
    v = np.asarray(values, dtype=np.float64)
    return float(v[0]) if np.all(v == v[0]) else v[:, None]


@dataclass(frozen=True)
class StateLimit:
    """A bound a state must respect (the simulator stops with ``ModelError`` beyond it).

    Parameters
    ----------
    state : int
        Index of the state within the law.
    low, high : float
        The admissible open interval.
    message_low, message_high : str
        What happened when the state leaves it below / above.
    """

    state: int
    low: float
    high: float
    message_low: str
    message_high: str


class Law(Protocol):
    """The interface of a time-domain law (see the module docstring)."""

    n_terminals: int
    n_states: int
    capacitance: np.ndarray
    p0: np.ndarray
    x0: np.ndarray
    is_linear: bool
    limits: tuple[StateLimit, ...]
    scale: np.ndarray
    dissipation_categories: tuple[str, ...]
    storage_category: str

    def evaluate(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Terminal flows ``q`` and ``ẋ`` for terminal pressures ``p`` and states ``x``.

        Parameters
        ----------
        p : numpy.ndarray
            ``(n_terminals,)`` or ``(n_terminals, m)`` in Pa: a trailing axis holds ``m``
            points evaluated at once (the integrator's stages).
        x : numpy.ndarray
            ``(n_states,)`` or ``(n_states, m)``.

        Returns
        -------
        q, xdot : numpy.ndarray
            ``(n_terminals, ...)`` and ``(n_states, ...)``, the trailing shape of ``p``.
        """
        ...

    def jacobian(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(∂q/∂p, ∂q/∂x, ∂ẋ/∂p, ∂ẋ/∂x)`` at ``(p, x)``.

        Parameters
        ----------
        p : numpy.ndarray
            ``(n_terminals,)`` in Pa.
        x : numpy.ndarray
            ``(n_states,)``.
        """
        ...


@dataclass(frozen=True, eq=False)
class LinearLaw:
    """A linear law ``ẋ = A x + B p``, ``q = C x + D p`` (deviations from the operating point).

    Parameters
    ----------
    a, b, c, d : array_like
        ``(n_x, n_x)``, ``(n_x, n_t)``, ``(n_t, n_x)``, ``(n_t, n_t)``.
    capacitance : array_like
        ``(n_t,)`` capacitance added to each terminal's node, m³/Pa.
    x0 : array_like
        ``(n_x,)`` states at the operating point (``A x0 = 0`` need not hold: the law
        is written for the deviation ``x − x0``).
    limits : tuple of StateLimit
        Bounds of the states (none for a linear law).
    scale : array_like or None
        ``(n_x,)`` typical magnitude of each state (for the integrator's absolute
        tolerance; ``None``: ones).
    category : str
        Energy category of the dissipation not named in ``parts`` (the element type's
        ``energy_category``).
    storage : array_like or None
        ``(n_x, n_x)`` symmetric ``S``: the law stores ``½ δxᵀ S δx`` (``None``: nothing).
    storage_category : str
        Name of what it stores (``"gas"``, ``"lines"``, ``"motor_shaft"``; empty for nothing).
    parts : tuple of (str, array_like)
        Named parts of the dissipation, each a ``(n_x + n_t, n_x + n_t)`` quadratic form
        of ``w = [δx, p]``.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    capacitance: np.ndarray
    x0: np.ndarray

    is_linear = True
    limits: tuple[StateLimit, ...] = ()
    scale: np.ndarray | None = None
    category: str = ""
    storage: np.ndarray | None = None
    storage_category: str = ""
    parts: tuple[tuple[str, np.ndarray], ...] = ()

    def __post_init__(self) -> None:
        nt = np.asarray(self.d).shape[0]
        nx = np.asarray(self.x0).size
        shapes = {"a": (nx, nx), "b": (nx, nt), "c": (nt, nx), "d": (nt, nt), "capacitance": (nt,)}
        for name, shape in shapes.items():
            arr = np.asarray(getattr(self, name), dtype=np.float64)
            if arr.size != int(np.prod(shape)):
                raise ModelError(f"linear law: {name} of shape {arr.shape}, expected {shape}")
            object.__setattr__(self, name, readonly(arr.reshape(shape)))
        object.__setattr__(self, "x0", readonly(np.asarray(self.x0, dtype=np.float64).reshape(nx)))
        scale = np.ones(nx) if self.scale is None else np.asarray(self.scale, dtype=np.float64).reshape(nx)
        object.__setattr__(self, "scale", readonly(scale))
        store = np.zeros((nx, nx)) if self.storage is None else np.asarray(self.storage, dtype=np.float64)
        if store.shape != (nx, nx):
            raise ModelError(f"linear law: storage of shape {store.shape}, expected {(nx, nx)}")
        object.__setattr__(self, "storage", readonly(0.5 * (store + store.T)))
        n = nx + nt
        absorbed = np.zeros((n, n))
        absorbed[nx:, :nx], absorbed[nx:, nx:] = self.c, self.d
        absorbed[:nx, :nx], absorbed[:nx, nx:] = -self.storage @ self.a, -self.storage @ self.b
        rest = 0.5 * (absorbed + absorbed.T)
        parts = []
        for name, form in self.parts:
            f = np.asarray(form, dtype=np.float64)
            if f.shape != (n, n):
                raise ModelError(f"linear law: dissipation part {name!r} of shape {f.shape}, expected {(n, n)}")
            parts.append((name, readonly(0.5 * (f + f.T))))
            rest = rest - parts[-1][1]
        object.__setattr__(self, "parts", tuple(parts))
        object.__setattr__(self, "_forms", (readonly(rest),) + tuple(f for _, f in parts))

    @property
    def dissipation_categories(self) -> tuple[str, ...]:
        """``(category, *names of parts)``."""
        return (self.category,) + tuple(name for name, _ in self.parts)

    @property
    def dissipation_forms(self) -> tuple[np.ndarray, ...]:
        """The symmetric quadratic forms ``F`` of ``w = [δx, p]``, one per category (W = wᵀ F w)."""
        return self._forms

    def _w(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=np.float64)
        dx = x - self.x0.reshape((-1,) + (1,) * (x.ndim - 1))
        return np.concatenate([dx, np.asarray(p, dtype=np.float64)], axis=0)

    def dissipation(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Dissipation rates ``wᵀ F w`` in W, one per :attr:`dissipation_categories`.

        Parameters
        ----------
        p : numpy.ndarray
            ``(n_terminals, ...)`` terminal pressures (deviations), Pa.
        x : numpy.ndarray
            ``(n_states, ...)`` states.

        Returns
        -------
        numpy.ndarray
            ``(n_categories, ...)``.
        """
        w = self._w(p, x)
        return np.stack([np.einsum("i...,ij,j...->...", w, f, w) for f in self._forms])

    def stored_energy(self, p: np.ndarray, x: np.ndarray, reference: float = 0.0) -> np.ndarray:
        """``½ δxᵀ S δx`` in J.

        Parameters
        ----------
        p : numpy.ndarray
            ``(n_terminals, ...)`` terminal pressures (unused).
        x : numpy.ndarray
            ``(n_states, ...)`` states.
        reference : float
            Unused (the law acts on deviations).

        Returns
        -------
        numpy.ndarray
            ``x.shape[1:]``.
        """
        x = np.asarray(x, dtype=np.float64)
        dx = x - self.x0.reshape((-1,) + (1,) * (x.ndim - 1))
        return 0.5 * np.einsum("i...,ij,j...->...", dx, self.storage, dx)

    @property
    def n_terminals(self) -> int:
        """Number of terminal nodes."""
        return self.d.shape[0]

    @property
    def n_states(self) -> int:
        """Number of internal states."""
        return self.x0.size

    @property
    def p0(self) -> np.ndarray:
        """Terminal pressures of the operating point (zero: the law acts on deviations)."""
        return np.zeros(self.n_terminals)

    def evaluate(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Terminal flows and state derivatives.

        Parameters
        ----------
        p : numpy.ndarray
            ``(n_terminals, ...)`` terminal pressures (deviations), Pa.
        x : numpy.ndarray
            ``(n_states, ...)`` states (the trailing shape of ``p``).

        Returns
        -------
        q, xdot : numpy.ndarray
        """
        x = np.asarray(x)
        dx = x - self.x0.reshape(self.x0.shape + (1,) * (x.ndim - 1))
        return self.c @ dx + self.d @ p, self.a @ dx + self.b @ p

    def jacobian(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The constant matrices ``(D, C, B, A)``.

        Parameters
        ----------
        p : numpy.ndarray
            Terminal pressures (unused).
        x : numpy.ndarray
            States (unused).

        Returns
        -------
        tuple of numpy.ndarray
            ``(∂q/∂p, ∂q/∂x, ∂ẋ/∂p, ∂ẋ/∂x)``.
        """
        return self.d, self.c, self.b, self.a


def law_admittance(law: Law, s: np.ndarray) -> np.ndarray:
    """The admittance matrix of a law linearised at its operating point, ``s.shape + (n_t, n_t)``.

    Parameters
    ----------
    law : Law
        Any law (linear or not; a nonlinear one is linearised at ``(p0, x0)``).
    s : array_like
        Laplace variable in rad/s (complex), any shape.

    Returns
    -------
    numpy.ndarray
        Complex; for a series element ``[[y_ii, y_io], [y_oi, y_oo]]`` as
        :func:`hiirs.network.plan.admittance_parameters`, for a shunt ``(1, 1)``.
    """
    s = as_s(s)
    dq_dp, dq_dx, dx_dp, dx_dx = (np.asarray(m, dtype=np.float64) for m in law.jacobian(law.p0, law.x0))
    y = np.broadcast_to(dq_dp, s.shape + dq_dp.shape).astype(np.complex128)
    if law.n_states:
        eye = np.eye(law.n_states)
        resolvent = np.linalg.solve(s[..., None, None] * eye - dx_dx, np.broadcast_to(dx_dp, s.shape + dx_dp.shape))
        y = y + dq_dx @ resolvent
    return y + s[..., None, None] * np.diag(law.capacitance)
