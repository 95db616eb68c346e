"""An LTI model ``x' = A x + B u``, ``y = C x + D u`` with named, unit-carrying inputs, outputs and states."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hiirs.errors import ModelError
from hiirs.laws.base import readonly
from hiirs.numerics.grid import hz_to_s

__all__ = ["Channel", "LinearModel"]


@dataclass(frozen=True)
class Channel:
    """One input, output or state.

    Parameters
    ----------
    name : str
    unit : str
        SI unit (``"m/s^2"``, ``"Pa"``, ``"1"``).
    description : str
    """

    name: str
    unit: str
    description: str = ""

    def to_dict(self) -> dict:
        """The channel as a JSON-ready dict.

        Returns
        -------
        dict
        """
        return {"name": self.name, "unit": self.unit, "description": self.description}


@dataclass(frozen=True, eq=False)
class LinearModel:
    """``x' = A x + B u``, ``y = C x + D u`` with named, unit-carrying channels (read-only arrays).

    Parameters
    ----------
    a, b, c, d : numpy.ndarray
        ``(n, n)``, ``(n, m)``, ``(p, n)``, ``(p, m)``.
    inputs, outputs, states : tuple of Channel
    metadata : dict
        JSON-ready: conventions, line model, eliminated states, reduction.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    inputs: tuple[Channel, ...]
    outputs: tuple[Channel, ...]
    states: tuple[Channel, ...]
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in "abcd":
            object.__setattr__(self, name, readonly(np.asarray(getattr(self, name), dtype=np.float64)))
        n, m, p = len(self.states), len(self.inputs), len(self.outputs)
        for name, shape in zip("abcd", ((n, n), (n, m), (p, n), (p, m))):
            if getattr(self, name).shape != shape:
                raise ModelError(f"state space: {name.upper()} has shape {getattr(self, name).shape}, expected {shape}")

    @property
    def eigenvalues(self) -> np.ndarray:
        """The eigenvalues of ``A`` (the poles), 1/s."""
        return np.linalg.eigvals(self.a)

    def output_index(self, name: str) -> int:
        """The row of an output by name.

        Parameters
        ----------
        name : str

        Returns
        -------
        int
        """
        names = [o.name for o in self.outputs]
        if name not in names:
            raise ModelError(f"unknown output {name!r}; known: {names[:8]}{' ...' if len(names) > 8 else ''}")
        return names.index(name)

    def frequency_response(self, f: np.ndarray, block: int | None = None) -> np.ndarray:
        """``C (jω − A)⁻¹ B + D`` at frequencies ``f``, shape ``(nf, p, m)``.

        Parameters
        ----------
        f : array_like
            Frequencies in Hz.
        block : int, optional
            Frequencies solved together (default: as many as fit in about 64 MB).

        Returns
        -------
        numpy.ndarray
            Complex.
        """
        s = hz_to_s(np.asarray(f, dtype=np.float64).ravel())
        eye = np.eye(self.a.shape[0])
        block = max(1, int(4e6 // max(eye.size, 1))) if block is None else int(block)
        out = np.empty((s.size,) + self.d.shape, dtype=np.complex128)
        for k in range(0, s.size, block):
            sk = s[k:k + block]
            x = np.linalg.solve(sk[:, None, None] * eye - self.a, np.broadcast_to(self.b, (sk.size,) + self.b.shape))
            out[k:k + block] = self.c @ x + self.d
        return out

    def road_transfer(self, f: np.ndarray) -> np.ndarray:
        """The response per metre of each road elevation, ``(nf, p, n_wheel)``: a rate input
        ``road_rate[w]`` folded in as ``s`` times its column.

        Parameters
        ----------
        f : array_like
            Frequencies in Hz.

        Returns
        -------
        numpy.ndarray
            Complex.
        """
        h = self.frequency_response(f)
        s = hz_to_s(np.asarray(f, dtype=np.float64).ravel())
        names = [i.name for i in self.inputs]
        roads = [k for k, n in enumerate(names) if n.startswith("road[")]
        out = h[:, :, roads].copy()
        for j, k in enumerate(roads):
            rate = "road_rate[" + names[k][len("road["):]
            if rate in names:
                out[:, :, j] += s[:, None] * h[:, :, names.index(rate)]
        return out

    def to_scipy(self):
        """The model as a :class:`scipy.signal.StateSpace`.

        Returns
        -------
        scipy.signal.StateSpace
        """
        from scipy import signal

        return signal.StateSpace(np.array(self.a), np.array(self.b), np.array(self.c), np.array(self.d))

    def to_control(self):
        """The model as a python-control ``StateSpace`` (needs ``pip install control``); its signal
        names are the channels' with ``.`` written ``_`` (python-control refuses dots).

        Returns
        -------
        control.StateSpace
        """
        try:
            import control
        except ImportError:
            raise ModelError("python-control is not installed (pip install control)") from None
        names = {}
        for group, chans in (("inputs", self.inputs), ("outputs", self.outputs), ("states", self.states)):
            safe = [c.name.replace(".", "_") for c in chans]        # python-control refuses '.' in names
            names[group] = safe if len(set(safe)) == len(safe) else len(safe)
        return control.ss(np.array(self.a), np.array(self.b), np.array(self.c), np.array(self.d), **names)
