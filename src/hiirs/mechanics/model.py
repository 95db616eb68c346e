"""A general linear mechanical model ``M ÿ + C ẏ + K y = K_r ξ + C_r ξ̇ + f_cyl``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.numerics.arrays import as_s
from hiirs.errors import ModelError
from hiirs.mechanics.cylinder import Cylinder

__all__ = ["Cylinder", "MechanicalModel", "StateSpace", "DOF_ROLES", "body_point_coefficients"]


#: The roles a degree of freedom may play; analyses find DOFs by role, never by name.
DOF_ROLES = ("heave", "roll", "pitch", "wheel")


def body_point_coefficients(x: float, y: float) -> dict[str, float]:
    """Rise of the body point above ``(x, y)`` per unit of each body DOF role.

    ``z(x, y) = z_b − y θ − x φ`` (x forward, y left, from the centre of gravity; roll
    positive lowers the left side, pitch positive lowers the nose): the one statement of
    the body's kinematic convention, used by the vehicle builder and the outputs.

    Parameters
    ----------
    x, y : float
        Position in m.

    Returns
    -------
    dict
        ``{"heave": 1, "roll": -y, "pitch": -x}``.
    """
    return {"heave": 1.0, "roll": -float(y), "pitch": -float(x)}


def _frozen(a, name: str, shape: tuple[int, ...]) -> np.ndarray:
    """Read-only float copy of shape ``shape`` or ``(n_design,) + shape``."""
    arr = np.array(a, dtype=np.float64)
    if arr.shape[arr.ndim - len(shape):] != shape or arr.ndim not in (len(shape), len(shape) + 1):
        raise ModelError(f"{name}: shape {arr.shape}, expected {shape} or (n_design,) + {shape}")
    if not np.all(np.isfinite(arr)):
        raise ModelError(f"{name}: expected finite numbers")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class StateSpace:
    """``ẋ = A x + B u``, ``z = C x + D u`` with ``x = [y, ẏ − M⁻¹ C_r ξ]``, ``u = ξ``.

    Outputs ``z`` are displacements then velocities of every degree of freedom.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray


@dataclass(frozen=True, eq=False)
class MechanicalModel:
    """Linear mechanical model with road inputs and cylinders.

    ``M ÿ + C ẏ + K y = K_r ξ + C_r ξ̇ + f_cyl`` with ``ξ`` the road displacements.

    Parameters
    ----------
    dof_names : tuple of str
        Names of the ``n`` degrees of freedom (SI: m or rad).
    mass, damping, stiffness : array_like
        ``(n, n)`` matrices M, C, K.
    road_stiffness, road_damping : array_like
        ``(n, r)`` matrices K_r, C_r mapping road displacement and velocity to forces.
    road_names : tuple of str
        Names of the ``r`` road inputs.
    cylinders : tuple of Cylinder
        Cylinders whose chambers couple the model to a hydraulic network.
    dof_roles : tuple of (str, str)
        ``(role, dof name)`` pairs, role one of :data:`DOF_ROLES` (``("heave", "y_b")``);
        a role may name several DOFs (every wheel). Analyses find the DOFs they need
        by role (:meth:`role_indices`).
    wheel_positions : tuple of (float, float)
        ``(x, y)`` in m (x forward, y left of the centre of gravity) of the wheel behind
        each road input, in the order of ``road_names``: where each wheel meets the road
        (the road model's lateral coherence and wheelbase delay).

    Notes
    -----
    Every matrix may carry a leading design axis (``(n_design, n, n)``): a batch of
    designs that share the DOFs, evaluated together.
    Equality is exact (arrays compared element by element, no tolerance).
    """

    dof_names: tuple[str, ...]
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    road_stiffness: np.ndarray
    road_damping: np.ndarray
    road_names: tuple[str, ...]
    cylinders: tuple[Cylinder, ...]
    dof_roles: tuple[tuple[str, str], ...]
    wheel_positions: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        n = len(self.dof_names)
        r = len(self.road_names)
        object.__setattr__(self, "dof_names", tuple(self.dof_names))
        object.__setattr__(self, "road_names", tuple(self.road_names))
        object.__setattr__(self, "cylinders", tuple(self.cylinders))
        object.__setattr__(self, "dof_roles", tuple((str(r), str(d)) for r, d in self.dof_roles))
        try:
            pos = tuple((float(x), float(y)) for x, y in self.wheel_positions)
        except (TypeError, ValueError):
            raise ModelError(f"wheel_positions: got {self.wheel_positions!r}, expected (x, y) pairs") from None
        if len(pos) != len(self.road_names) or not np.all(np.isfinite(pos)):
            raise ModelError(f"wheel_positions: got {self.wheel_positions!r}, expected one finite (x, y) "
                             f"per road input {list(self.road_names)}")
        object.__setattr__(self, "wheel_positions", pos)
        for role, dof in self.dof_roles:
            if role not in DOF_ROLES:
                raise ModelError(f"dof_roles: role {role!r}, expected one of {list(DOF_ROLES)}")
            if dof not in self.dof_names:
                raise ModelError(f"dof_roles: {dof!r} is not a degree of freedom; known: {list(self.dof_names)}")
        for name in ("mass", "damping", "stiffness"):
            object.__setattr__(self, name, _frozen(getattr(self, name), name, (n, n)))
        for name in ("road_stiffness", "road_damping"):
            object.__setattr__(self, name, _frozen(getattr(self, name), name, (n, r)))
        lead = {getattr(self, f).shape[:-2] for f in ("mass", "damping", "stiffness", "road_stiffness",
                                                       "road_damping")} - {()}
        if len(lead) > 1:
            raise ModelError(f"matrices have different design axes {sorted(lead)}")
        if not np.array_equal(self.mass, np.swapaxes(self.mass, -1, -2)):
            raise ModelError("mass: expected a symmetric matrix")
        try:
            np.linalg.cholesky(self.mass)
        except np.linalg.LinAlgError:
            raise ModelError("mass: expected a positive definite matrix") from None
        for c in self.cylinders:
            if c.kinematics.shape[-1:] != (n,):
                raise ModelError(f"cylinder {c.name!r}: kinematics of shape {c.kinematics.shape}, "
                                 f"expected ({n},)")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MechanicalModel):
            return NotImplemented
        return (self.dof_names == other.dof_names and self.road_names == other.road_names
                and self.cylinders == other.cylinders and self.dof_roles == other.dof_roles
                and self.wheel_positions == other.wheel_positions
                and all(np.array_equal(getattr(self, f), getattr(other, f))
                        for f in ("mass", "damping", "stiffness", "road_stiffness", "road_damping")))

    __hash__ = None  # type: ignore[assignment]

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return len(self.dof_names)

    @property
    def design_shape(self) -> tuple[int, ...]:
        """``()`` for one design, ``(n_design,)`` for a batch."""
        shapes = [getattr(self, f).shape[:-2] for f in ("mass", "damping", "stiffness",
                                                         "road_stiffness", "road_damping")]
        shapes += [c.kinematics.shape[:-1] for c in self.cylinders]
        return max(shapes, key=len)

    def role_indices(self, role: str) -> tuple[int, ...]:
        """Indices of the degrees of freedom that play a role, in DOF order.

        Parameters
        ----------
        role : str
            One of :data:`DOF_ROLES`.

        Returns
        -------
        tuple of int
            Possibly empty (a quarter car has no roll).

        Raises
        ------
        ModelError
            For an unknown role.
        """
        if role not in DOF_ROLES:
            raise ModelError(f"role: got {role!r}, expected one of {list(DOF_ROLES)}")
        names = {d for r, d in self.dof_roles if r == role}
        return tuple(k for k, d in enumerate(self.dof_names) if d in names)

    def role_index(self, role: str) -> int:
        """Index of the one degree of freedom that plays a body role (``"heave"`` …).

        Parameters
        ----------
        role : str
            One of :data:`DOF_ROLES`.

        Returns
        -------
        int

        Raises
        ------
        ModelError
            If no DOF, or more than one, plays that role.
        """
        idx = self.role_indices(role)
        if len(idx) != 1:
            raise ModelError(f"this model has {len(idx)} degrees of freedom with role {role!r}, "
                             f"expected one; roles: {list(self.dof_roles)}")
        return idx[0]

    def body_point_row(self, x: float, y: float) -> np.ndarray:
        """Vertical displacement of the body point above ``(x, y)`` per DOF, shape ``(n,)``.

        Parameters
        ----------
        x, y : float
            Position from the centre of gravity in m (x forward, y left).

        Returns
        -------
        numpy.ndarray
            Over the body DOFs the model declares (a roll or pitch it lacks contributes
            nothing; the point must then lie on the corresponding axis).

        Raises
        ------
        ModelError
            If the point is off an axis the body cannot rotate about, or without heave.
        """
        row = np.zeros(self.n_dof)
        for role, coef in body_point_coefficients(x, y).items():
            idx = self.role_indices(role)
            if not idx:
                if coef != 0 or role == "heave":
                    raise ModelError(f"body point ({x}, {y}): the model has no {role} DOF")
                continue
            row[idx[0]] = coef
        return row

    def has_role(self, role: str) -> bool:
        """Whether some degree of freedom plays ``role``.

        Parameters
        ----------
        role : str
            One of :data:`DOF_ROLES`.

        Returns
        -------
        bool
        """
        return bool(self.role_indices(role))

    def dof_index(self, name: str) -> int:
        """Index of a degree of freedom by name.

        Parameters
        ----------
        name : str
            One of :attr:`dof_names` (``"y_b"``, ``"theta"``, …).

        Returns
        -------
        int
            Row/column of the degree of freedom in the ``(n, n)`` matrices.

        Raises
        ------
        ModelError
            For an unknown name.
        """
        try:
            return self.dof_names.index(name)
        except ValueError:
            raise ModelError(f"unknown degree of freedom {name!r}; known: {list(self.dof_names)}") from None

    def tyre(self, road_name: str) -> tuple[int, float | np.ndarray, float | np.ndarray]:
        """The tyre behind a road input: the wheel it acts on and its stiffness and damping.

        A road input must act on one degree of freedom only (the wheel), through the tyre
        spring ``K_r[d, j] = k_t`` and damper ``C_r[d, j] = c_t``; the same ``k_t`` and
        ``c_t`` are part of ``K[d, d]`` and ``C[d, d]``. For a batch the wheel must be the
        same in every design.

        Parameters
        ----------
        road_name : str
            One of :attr:`road_names` (named after the strut whose wheel it drives).

        Returns
        -------
        (int, float or numpy.ndarray, float or numpy.ndarray)
            ``(dof index d, k_t in N/m, c_t in N·s/m)``; ``k_t`` and ``c_t`` are floats for
            one design and arrays of the design shape for a batch.

        Raises
        ------
        ModelError
            For an unknown road input, or one that acts on several degrees of freedom.
        """
        if road_name not in self.road_names:
            raise ModelError(f"unknown strut {road_name!r}; known: {list(self.road_names)}")
        j = self.road_names.index(road_name)
        kcol, ccol = self.road_stiffness[..., j], self.road_damping[..., j]
        acts = np.reshape((kcol != 0) | (ccol != 0), (-1, self.n_dof))
        rows = np.flatnonzero(np.any(acts, axis=0))
        if rows.size != 1:
            raise ModelError(f"road input {road_name!r} acts on {rows.size} degrees of freedom; "
                             "a tyre needs one wheel per road input")
        d = int(rows[0])
        kt, ct = kcol[..., d], ccol[..., d]
        if kt.ndim == 0:
            return d, float(kt), float(ct)
        return d, kt.copy(), ct.copy()

    def cylinder(self, name: str) -> Cylinder:
        """A cylinder by name.

        Parameters
        ----------
        name : str
            :attr:`Cylinder.name` (``"left"``, ``"right"``).

        Returns
        -------
        Cylinder

        Raises
        ------
        ModelError
            For an unknown name.
        """
        for c in self.cylinders:
            if c.name == name:
                return c
        raise ModelError(f"unknown cylinder {name!r}; known: {[c.name for c in self.cylinders]}")

    def dynamic_stiffness(self, s: np.ndarray) -> np.ndarray:
        """``s² M + s C + K``, shape ``s.shape + (n, n)``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        s = as_s(s)[..., None, None]
        return s * s * self.mass + s * self.damping + self.stiffness

    def road_forcing(self, s: np.ndarray) -> np.ndarray:
        """``K_r + s C_r``: force per unit road displacement, shape ``s.shape + (n, r)``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        s = as_s(s)[..., None, None]
        return self.road_stiffness + s * self.road_damping

    def state_space(self) -> StateSpace:
        """First-order form with the road displacements as inputs.

        Returns
        -------
        StateSpace
            ``A`` (2n, 2n), ``B`` (2n, r), ``C`` (2n, 2n) and ``D`` (2n, r); outputs are
            displacements then velocities.
        """
        if self.design_shape:
            raise ModelError("state_space: defined for one design, not a batch")
        n = self.n_dof
        minv = np.linalg.inv(self.mass)
        g = minv @ self.road_damping
        a = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-minv @ self.stiffness, -minv @ self.damping]])
        b = np.vstack([g, minv @ (self.road_stiffness - self.damping @ g)])
        c = np.eye(2 * n)
        d = np.vstack([np.zeros_like(g), g])
        return StateSpace(a, b, c, d)
