"""Singular points of a coupled system's matrices on the negative real axis.

Each network element declares where its own matrix is not analytic
(:meth:`singular_points` of the element: a line's essential singularities and
series-impedance zeros, the motor's impedance zero, an accumulator's pole). This module
only collects them over the network, attributes each point to the elements that produce
it and sorts them; the real-axis search excludes their neighbourhoods.
"""

from __future__ import annotations

import math
from hiirs.elements.declaration import SingularPoint
from hiirs.errors import ConfigError

__all__ = ["SingularPoint", "singular_points", "count_singularities"]


def singular_points(system, s_min: float) -> tuple[SingularPoint, ...]:
    """Singular points of the system matrices on ``[s_min, 0)``, as declared by each element.

    Parameters
    ----------
    system : CoupledSystem
        With or without a network (none without).
    s_min : float
        Most negative point of interest (< 0).

    Returns
    -------
    tuple of SingularPoint
        Sorted by decreasing ``s`` (closest to 0 first); points produced by several
        elements (equal within 1e-12 relative) are listed once with every source.

    Raises
    ------
    ConfigError
        If ``s_min`` is not a finite number < 0.
    """
    if not (isinstance(s_min, (int, float)) and math.isfinite(s_min) and s_min < 0):
        raise ConfigError("real_interval", s_min, "a lower end that is finite and < 0")
    net = system.network
    if net is None:
        return ()
    raw: list[tuple[float, str, str]] = []
    for name, element in ([(b.name, b.element) for b in net.branches]
                          + [(sh.name, sh.element) for sh in net.shunts]):
        raw += [(float(p.s), p.kind, name) for p in element.singular_points(s_min)]
    raw.sort(key=lambda t: (t[1], -t[0]))         # by kind, then closest to 0 first
    out: list[list] = []
    for s, kind, name in raw:                    # a kind's equal points are neighbours now
        item = out[-1] if out else None
        if item is not None and item[1] == kind and abs(item[0] - s) <= 1e-12 * max(abs(s), 1.0):
            if name not in item[2]:
                item[2].append(name)
        else:
            out.append([s, kind, [name]])
    out.sort(key=lambda t: (-t[0], t[1]))
    return tuple(SingularPoint(s, kind, ", ".join(names)) for s, kind, names in out)


def count_singularities(system, region) -> tuple[tuple[complex, float], ...]:
    """The singular points near a modal region and their order, for its mode count.

    Each point is shared by the elements listed as its sources (every segment of a
    line), so the count function's phase turns about that many times faster near it
    (:func:`hiirs.modal.certificate.boundary_grid`).

    Parameters
    ----------
    system : CoupledSystem
    region : Rectangle

    Returns
    -------
    tuple of (complex, float)
        ``(s, number of sources)`` for every point on ``[min(region.re_min, -1), 0)``.
    """
    lo = min(float(region.re_min), -1.0)
    return tuple((complex(p.s), float(len(p.source.split(", ")))) for p in singular_points(system, lo))
