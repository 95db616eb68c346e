"""Prescribed wheel elevations at sample times (a CSV file), evaluable at any time.

:class:`WheelSeries` interpolates the samples by a cubic spline (``ξ`` and ``ξ̇`` both
continuous) and holds the end values outside the record; :func:`read_wheel_csv` reads
them from a CSV file with a header naming a time column and one column per wheel.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import interpolate

from hiirs.config.units import to_si
from hiirs.errors import ConfigError
from hiirs.output.provenance import split_column
from hiirs.laws.base import readonly
from hiirs.numerics.ode.road_kinds import BREAKPOINTS, cubic_table
from hiirs.simulation.inputs import _Evaluable, _names

__all__ = ["WheelSeries", "read_wheel_csv", "TIME_COLUMNS"]


@dataclass(frozen=True, eq=False)
class WheelSeries(_Evaluable):
    """Prescribed wheel elevations at sample times, a cubic spline between them.

    Before the first and after the last sample each wheel holds its end value (rate 0).

    Parameters
    ----------
    t : array_like
        ``(N,)`` strictly increasing, finite times in s (N >= 4).
    elevation : array_like
        ``(N, r)`` finite elevations in m.
    wheel_names : sequence of str
    """

    t: np.ndarray
    elevation: np.ndarray
    wheel_names: tuple[str, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "wheel_names", _names(self.wheel_names))
        t = np.asarray(self.t, dtype=np.float64)
        z = np.asarray(self.elevation, dtype=np.float64)
        if t.ndim != 1 or t.size < 4:
            raise ConfigError("t", t.shape, "at least 4 sample times")
        if z.shape != (t.size, len(self.wheel_names)):
            raise ConfigError("elevation", z.shape, f"shape ({t.size}, {len(self.wheel_names)})")
        if not np.all(np.isfinite(t)):
            row = int(np.flatnonzero(~np.isfinite(t))[0])
            raise ConfigError("t", f"{float(t[row])!r} (data row {row})", "finite times in s")
        bad = np.flatnonzero(np.diff(t) <= 0)
        if bad.size:
            raise ConfigError("t", f"{float(t[bad[0] + 1])!r} after {float(t[bad[0]])!r} (data row {bad[0] + 1})",
                              "strictly increasing times")
        if not np.all(np.isfinite(z)):
            row, col = np.argwhere(~np.isfinite(z))[0]
            raise ConfigError(self.wheel_names[col], f"{float(z[row, col])!r} (data row {row})",
                              "finite elevations in m")
        object.__setattr__(self, "t", readonly(t))
        object.__setattr__(self, "elevation", readonly(z))
        spline = interpolate.make_interp_spline(t, z, k=3, axis=0)
        object.__setattr__(self, "_spline", spline)
        object.__setattr__(self, "_dspline", spline.derivative())

    @property
    def max_step(self) -> float:
        """The shortest sample interval, s: no step passes over a sample."""
        return float(np.min(np.diff(self.t)))

    @property
    def span(self) -> tuple[float, float]:
        """First and last sample time, s."""
        return float(self.t[0]), float(self.t[-1])

    def compiled_forcing(self) -> tuple[np.ndarray, np.ndarray]:
        """The compiled loop's form: the spline's cubics between its distinct knots (Taylor
        coefficients at each left end), of ``ξ`` and ``ξ̇``, held at the ends
        (:mod:`hiirs.numerics.ode.road_kinds`).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``[BREAKPOINTS, x_0 … x_N]`` and the coefficients ``(N, 4, 2r)``.
        """
        x = np.unique(self._spline.t)              # the distinct knots
        left = x[:-1]                              # each cubic's Taylor coefficients at its left end
        c = np.stack([self._spline(left, 3) / 6.0, self._spline(left, 2) / 2.0, self._spline(left, 1),
                      self._spline(left)])         # (4, N, r), highest power first
        return np.concatenate(([BREAKPOINTS], x)), cubic_table(c)

    def _evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        tt = np.clip(t, self.t[0], self.t[-1])
        inside = ((t >= self.t[0]) & (t <= self.t[-1]))[:, None]
        return self._spline(tt), np.where(inside, self._dspline(tt), 0.0)


#: accepted names of the time column
TIME_COLUMNS = ("t", "time")


def read_wheel_csv(path: str | os.PathLike, wheel_names: Sequence[str], key: str = "--csv") -> WheelSeries:
    """Read wheel elevations from a CSV file with a header row.

    Lines starting with ``#`` are comments. The header names a time column (``t`` or
    ``time``) and one column per wheel (the vehicle's wheel names); a unit may follow in
    brackets as hiirs writes it (``t [s]``, ``left [mm]``), else s and m are assumed.
    Other columns are ignored.

    Parameters
    ----------
    path : str or path-like
    wheel_names : sequence of str
        The vehicle's ``road_names``.
    key : str
        The option that named the file, for messages.

    Returns
    -------
    WheelSeries

    Raises
    ------
    ConfigError
        For a missing column, a row of the wrong length, a value that is not a number,
        non-finite values or times that do not increase (naming the column and row).
    """
    from hiirs.output.files import check_input_path

    check_input_path(path, key)  # a FIFO or a device would block or never end
    try:
        with open(path, encoding="utf-8") as f:
            lines = [(k, ln) for k, ln in enumerate(f.read().splitlines(), start=1)
                     if ln.strip() and not ln.lstrip().startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(key, os.fspath(path), f"a readable UTF-8 CSV file ({exc})") from None
    if not lines:
        raise ConfigError(key, os.fspath(path), "a CSV file with a header row")
    header = [split_column(h) for h in lines[0][1].split(",")]
    names = [h[0] for h in header]
    tcol = next((i for i, n in enumerate(names) if n in TIME_COLUMNS), None)
    if tcol is None:
        raise ConfigError(key, os.fspath(path), f"a time column named one of {list(TIME_COLUMNS)}; found {names}")
    missing = [w for w in wheel_names if w not in names]
    if missing:
        raise ConfigError(key, os.fspath(path), f"a column for every wheel {list(wheel_names)}; missing {missing}")
    cols = [tcol] + [names.index(w) for w in wheel_names]
    units = ["s"] + ["m"] * len(wheel_names)
    scale = [to_si(f"{key} column {names[c]!r}", f"1 {header[c][1]}", u) if header[c][1] else 1.0
             for c, u in zip(cols, units)]
    rows = []
    for k, line in lines[1:]:
        cells = line.split(",")
        if len(cells) != len(header):
            raise ConfigError(key, f"line {k} of {os.fspath(path)}", f"{len(header)} comma-separated values")
        try:
            rows.append([float(cells[c]) for c in cols])
        except ValueError:
            raise ConfigError(key, f"line {k} of {os.fspath(path)}", "numbers in the time and wheel columns") from None
    data = np.array(rows, dtype=np.float64).reshape(-1, len(cols)) * np.array(scale)
    try:
        return WheelSeries(data[:, 0], data[:, 1:], tuple(wheel_names))
    except ConfigError as exc:
        column = names[tcol] if exc.key == "t" else exc.key
        raise ConfigError(f"{key} {os.fspath(path)} column {column!r}", exc.value, exc.expected) from None
