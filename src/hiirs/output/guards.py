"""Resource guards: the memory a command is about to allocate, checked before it does.

Each command estimates the bytes of its largest allocation from its options and calls
:func:`check_memory` before computing anything; beyond the limit it refuses with a
message naming the option to change. The limit is ``--memory-limit`` (in GB) on the
command line, else the environment variable ``HIIRS_MEMORY_LIMIT_GB``, else half the
physical memory (at most 8 GB).
"""

from __future__ import annotations

import os

from hiirs.errors import ConfigError

__all__ = ["ResourceError", "memory_limit", "set_memory_limit", "check_memory", "format_bytes"]

_LIMIT: float | None = None
_GB = 1e9


class ResourceError(ConfigError):
    """A computation that would need more memory than the limit allows."""


def _physical() -> float:
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - platform dependent
        return 16 * _GB


def set_memory_limit(gb: float | None) -> None:
    """Set the memory limit of this process (``None``: back to the default).

    Parameters
    ----------
    gb : float or None
        Limit in GB (1e9 bytes), positive.
    """
    global _LIMIT
    if gb is not None and not (isinstance(gb, (int, float)) and gb > 0 and gb < 1e6):
        raise ConfigError("--memory-limit", gb, "a positive number of GB")
    _LIMIT = None if gb is None else float(gb) * _GB


def memory_limit() -> float:
    """The memory limit in bytes.

    Returns
    -------
    float
    """
    if _LIMIT is not None:
        return _LIMIT
    env = os.environ.get("HIIRS_MEMORY_LIMIT_GB")
    if env:
        try:
            v = float(env)
            if v > 0:
                return v * _GB
        except ValueError:
            pass
    return min(0.5 * _physical(), 8 * _GB)


def format_bytes(n: float) -> str:
    """``1.2 GB``, ``340 MB``, ``12 kB``.

    Parameters
    ----------
    n : float
        Bytes.

    Returns
    -------
    str
    """
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def check_memory(nbytes: float, what: str, key: str, value: object, fix: str) -> None:
    """Refuse a computation whose estimated memory exceeds :func:`memory_limit`.

    Parameters
    ----------
    nbytes : float
        Estimated bytes of the largest allocation.
    what : str
        What would be allocated (``"the frequency response"``).
    key : str
        The option or key to change (``"--points"``).
    value : object
        Its value as given.
    fix : str
        How to change it (``"fewer points"``).

    Raises
    ------
    ResourceError
        Beyond the limit; the message names ``key``, the estimate and the limit.
    """
    limit = memory_limit()
    if not nbytes <= limit:
        raise ResourceError(key, value, f"{fix}: {what} would need about {format_bytes(nbytes)}, above the "
                                        f"memory limit of {format_bytes(limit)} (--memory-limit GB or "
                                        "HIIRS_MEMORY_LIMIT_GB)")
