"""Road inputs of a time-domain simulation: every wheel's elevation ``ξ`` and ``ξ̇`` at any time.

Each input is a frozen value with ``wheel_names`` (the vehicle's ``road_names``, in its
order), ``n_wheels`` and ``road(t) -> [ξ, ξ̇]`` — ``(2 r,)`` for a scalar time,
``(2 r, nt)`` for an array, as :class:`hiirs.simulation.simulate.RoadInput` — so that
:func:`hiirs.simulation.simulate.simulate` takes any of them:

* :class:`SynthesisedRoad`: the seeded ISO 8608 road under every wheel, coherent
  between the tracks and delayed by the wheelbase
  (:func:`hiirs.road.wheels.synthesize_wheel_tracks`), periodic with its duration;
* :class:`SineInput`: ``ξ_i = A sin(2π f t + φ_i)``, a phase per wheel
  (:meth:`SineInput.pattern`: in phase, or anti-phase between the two sides);
* :class:`BumpInput`: a half-cosine bump of height ``h`` and length ``L`` met at speed
  ``u``, each wheel ``τ_i = (x_front − x_i)/u`` after the foremost one;
* :class:`WheelSeries`: measured or prescribed wheel displacements read from a CSV file
  (:func:`read_wheel_csv`), interpolated by a cubic spline and held at its end values
  outside the record (:mod:`hiirs.simulation.wheel_series`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from hiirs import defaults
from hiirs.errors import ConfigError
from hiirs.numerics.ode.road_kinds import BUMP, SINE
from hiirs.road.coherence import CoherenceModel
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite
from hiirs.road.wheels import WheelTracks, synthesize_wheel_tracks

__all__ = ["SynthesisedRoad", "SineInput", "BumpInput", "side_phases", "wheelbase_delays"]


def _names(wheel_names: Sequence[str]) -> tuple[str, ...]:
    names = tuple(str(n) for n in wheel_names)
    if not names or len(set(names)) != len(names):
        raise ConfigError("wheel_names", wheel_names, "one or more distinct wheel names")
    return names


def _per_wheel(key: str, values: Sequence[float], n: int) -> tuple[float, ...]:
    out = tuple(float(v) for v in values)
    if len(out) != n or not all(math.isfinite(v) for v in out):
        raise ConfigError(key, values, f"{n} finite values, one per wheel")
    return out


def _stack(z: np.ndarray, zd: np.ndarray, scalar: bool) -> np.ndarray:
    """``(nt, r)`` elevations and rates -> ``(2 r,)`` or ``(2 r, nt)``."""
    u = np.concatenate([z, zd], axis=-1)
    return u[0] if scalar else u.T


class _Evaluable:
    """What every input shares: ``n_wheels``, ``max_step`` and ``__call__`` from ``_evaluate``."""

    @property
    def n_wheels(self) -> int:
        """Number of wheels."""
        return len(self.wheel_names)

    @property
    def max_step(self) -> float:
        """Largest integration step that resolves the input, s (``inf``: the input never
        stops, the dynamics limit the step)."""
        return math.inf

    def __call__(self, t) -> np.ndarray:
        """``u = [ξ, ξ̇]`` at times ``t`` in s.

        Parameters
        ----------
        t : float or array_like

        Returns
        -------
        numpy.ndarray
            ``(2 r,)`` for a scalar ``t``, ``(2 r, nt)`` for an array.
        """
        tt = np.asarray(t, dtype=np.float64)
        z, zd = self._evaluate(np.atleast_1d(tt))
        return _stack(z, zd, tt.ndim == 0)


def wheelbase_delays(positions: Sequence[tuple[float, float]], speed: float) -> tuple[float, ...]:
    """``τ_i = (x_front − x_i)/u``: when each wheel meets what the foremost wheel meets at 0.

    Parameters
    ----------
    positions : sequence of (float, float)
        ``(x, y)`` of each wheel in m (x forward).
    speed : float
        m/s.

    Returns
    -------
    tuple of float
        s.
    """
    u = check_positive_finite("speed", speed)
    x = np.array([p[0] for p in positions], dtype=np.float64)
    return tuple(float(v) for v in (x.max() - x) / u)


def side_phases(positions: Sequence[tuple[float, float]], phase: str) -> tuple[float, ...]:
    """Phase of each wheel: 0 everywhere (``"in"``), π on the side of negative ``y`` (``"anti"``).

    Parameters
    ----------
    positions : sequence of (float, float)
        ``(x, y)`` of each wheel in m (y to the left).
    phase : {"in", "anti"}

    Returns
    -------
    tuple of float
        rad.
    """
    if phase not in ("in", "anti"):
        raise ConfigError("--phase", phase, "'in' or 'anti'")
    return tuple(math.pi if phase == "anti" and p[1] < 0 else 0.0 for p in positions)


@dataclass(frozen=True, eq=False)
class SynthesisedRoad(_Evaluable):
    """The seeded ISO 8608 road under every wheel (coherent tracks, wheelbase delay).

    Parameters
    ----------
    road_class : str
        ISO 8608 class, for the record (the spectrum is ``spectrum``).
    spectrum : RoadSpectrum
    coherence : CoherenceModel
        Lateral coherence between tracks.
    wheel_names : sequence of str
    positions : sequence of (float, float)
        ``(x, y)`` of each wheel, m.
    speed : float
        m/s.
    duration : float
        Record length (its period), s: a whole number of ``dt``.
    seed : int
    band : tuple of float
        Synthesised harmonics, Hz.
    dt : float or None
        Sample step of the record, s (interpolated by a periodic cubic spline); None: the
        default ``simulation.output_step`` (:mod:`hiirs.defaults`).
    """

    road_class: str
    spectrum: RoadSpectrum
    coherence: CoherenceModel
    wheel_names: tuple[str, ...]
    positions: tuple[tuple[float, float], ...]
    speed: float
    duration: float
    seed: int
    band: tuple[float, float]
    dt: float | None = None
    tracks: WheelTracks = field(init=False, repr=False)

    def __post_init__(self) -> None:
        from hiirs.simulation.simulate import RoadInput

        if self.dt is None:
            object.__setattr__(self, "dt", float(defaults.get("simulation.output_step")))
        object.__setattr__(self, "wheel_names", _names(self.wheel_names))
        object.__setattr__(self, "positions", tuple((float(x), float(y)) for x, y in self.positions))
        tracks = synthesize_wheel_tracks(self.spectrum, self.coherence, self.positions, self.speed,
                                         self.duration, self.dt, self.seed, band=self.band)
        if tracks.elevation.shape[1] != len(self.wheel_names):
            raise ConfigError("wheel_names", self.wheel_names, f"{tracks.elevation.shape[1]} names, one per position")
        object.__setattr__(self, "tracks", tracks)
        object.__setattr__(self, "_record", RoadInput.from_tracks(tracks))

    @classmethod
    def from_config(cls, cfg, mechanics, road_class: str, speed: float, duration: float, seed: int,
                    dt: float | None = None) -> SynthesisedRoad:
        """The road of a configuration (its road settings and analysis band) under a vehicle.

        Parameters
        ----------
        cfg : Config
        mechanics : MechanicalModel
            Wheel names and positions.
        road_class : str
        speed : float
            m/s.
        duration : float
            s.
        seed : int
        dt : float or None
            Record step, s (None: the default ``simulation.output_step``).

        Returns
        -------
        SynthesisedRoad
        """
        from hiirs.road.settings import coherence_model, road_spectrum

        return cls(road_class, road_spectrum(cfg.road, road_class), coherence_model(cfg.road),
                   mechanics.road_names, mechanics.wheel_positions, speed, duration, seed,
                   tuple(cfg.analysis.band), dt)

    @property
    def record(self) -> object:
        """The periodic record this input evaluates (a
        :class:`~hiirs.simulation.simulate.RoadInput`)."""
        return self._record

    def compiled_forcing(self) -> tuple[np.ndarray, np.ndarray]:
        """The compiled loop's form: that of its :attr:`record` (:meth:`RoadInput.compiled_forcing`).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
        """
        return self.record.compiled_forcing()

    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u = self._record(t)                       # (2r, nt)
        r = self.n_wheels
        return u[:r].T, u[r:].T


@dataclass(frozen=True, eq=False)
class SineInput(_Evaluable):
    """``ξ_i(t) = A sin(2π f t + φ_i)`` under each wheel.

    Parameters
    ----------
    frequency : float
        Hz.
    amplitude : float
        m (zero to peak).
    phases : sequence of float
        ``φ_i`` in rad, one per wheel.
    wheel_names : sequence of str
    """

    frequency: float
    amplitude: float
    phases: tuple[float, ...]
    wheel_names: tuple[str, ...]

    def __post_init__(self) -> None:
        check_positive_finite("frequency", self.frequency)
        check_positive_finite("amplitude", self.amplitude)
        object.__setattr__(self, "wheel_names", _names(self.wheel_names))
        object.__setattr__(self, "phases", _per_wheel("phases", self.phases, len(self.wheel_names)))

    @classmethod
    def pattern(cls, frequency: float, amplitude: float, mechanics, phase: str = "in") -> SineInput:
        """Every wheel in phase (``"in"``: heave) or the two sides in anti-phase (``"anti"``: roll).

        Parameters
        ----------
        frequency, amplitude : float
            Hz, m.
        mechanics : MechanicalModel
            Wheel names and positions.
        phase : {"in", "anti"}

        Returns
        -------
        SineInput
        """
        return cls(frequency, amplitude, side_phases(mechanics.wheel_positions, phase), mechanics.road_names)

    def compiled_forcing(self) -> tuple[np.ndarray, np.ndarray]:
        """The compiled loop's form (:mod:`hiirs.numerics.ode.road_kinds`).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``[SINE, ω, A, φ...]`` and an empty table ``(1, 4, 2r)``.
        """
        return (np.array([SINE, self.angular_frequency, self.amplitude, *self.phases]),
                np.zeros((1, 4, 2 * self.n_wheels)))

    @property
    def angular_frequency(self) -> float:
        """``ω = 2π f`` in rad/s."""
        return 2.0 * math.pi * self.frequency

    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        w = self.angular_frequency
        arg = w * t[:, None] + np.asarray(self.phases)[None, :]
        return self.amplitude * np.sin(arg), self.amplitude * w * np.cos(arg)


@dataclass(frozen=True, eq=False)
class BumpInput(_Evaluable):
    """A half-cosine bump ``ξ = h (1 − cos(2π s/L))/2`` for ``0 ≤ s ≤ L``, met at speed ``u``.

    Wheel ``i`` is at ``s = u (t − start − τ_i)`` along the bump.

    Parameters
    ----------
    height, length : float
        m.
    speed : float
        m/s.
    delays : sequence of float
        ``τ_i`` in s, one per wheel (:func:`wheelbase_delays`).
    wheel_names : sequence of str
    start : float
        When the foremost wheel reaches the bump, s.
    """

    height: float
    length: float
    speed: float
    delays: tuple[float, ...]
    wheel_names: tuple[str, ...]
    start: float = 0.5

    def __post_init__(self) -> None:
        for key in ("height", "length", "speed"):
            check_positive_finite(key, getattr(self, key))
        if not (math.isfinite(self.start) and self.start >= 0):
            raise ConfigError("start", self.start, "a time >= 0 in s")
        object.__setattr__(self, "wheel_names", _names(self.wheel_names))
        object.__setattr__(self, "delays", _per_wheel("delays", self.delays, len(self.wheel_names)))

    @classmethod
    def at_speed(cls, height: float, length: float, speed: float, mechanics, start: float = 0.5) -> BumpInput:
        """A bump across the whole road, the rear wheels delayed by the wheelbase.

        Parameters
        ----------
        height, length : float
            m.
        speed : float
            m/s.
        mechanics : MechanicalModel
        start : float
            s.

        Returns
        -------
        BumpInput
        """
        return cls(height, length, speed, wheelbase_delays(mechanics.wheel_positions, speed),
                   mechanics.road_names, start)

    @property
    def max_step(self) -> float:
        """An eighth of the time a wheel takes over the bump, s: an integrator at rest
        before the bump would otherwise step over it."""
        return self.length / self.speed / 8.0

    @property
    def end(self) -> float:
        """When the last wheel leaves the bump, s."""
        return self.start + max(self.delays) + self.length / self.speed

    def compiled_forcing(self) -> tuple[np.ndarray, np.ndarray]:
        """The compiled loop's form (:mod:`hiirs.numerics.ode.road_kinds`).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``[BUMP, h, L, speed, start, 2π/L, τ...]`` and an empty table ``(1, 4, 2r)``.
        """
        return (np.array([BUMP, self.height, self.length, self.speed, self.start, self.wavenumber, *self.delays]),
                np.zeros((1, 4, 2 * self.n_wheels)))

    @property
    def wavenumber(self) -> float:
        """``2π/L`` in rad/m."""
        return 2.0 * math.pi / self.length

    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s = self.speed * (t[:, None] - self.start - np.asarray(self.delays)[None, :])
        on = (s >= 0.0) & (s <= self.length)
        k = self.wavenumber
        z = np.where(on, 0.5 * self.height * (1.0 - np.cos(k * s)), 0.0)
        zd = np.where(on, 0.5 * self.height * k * self.speed * np.sin(k * s), 0.0)
        return z, zd

