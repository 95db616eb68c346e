"""Numba's on-disk cache of hiirs's compiled kernels, kept consistent with their sources.

Numba stamps a cached function with the modification time and size of *its own* source
file only. A compiled function keeps the machine code of the functions it calls, so when
a callee's file changes and the caller's does not (an edited kernel, a ``git pull`` on an
editable install), the cached caller still runs the old callee: stale code, possibly on
arrays laid out the new way. :func:`guard` closes that gap: it keeps a digest of every
kernel source file beside the cache, and when any of them changed it removes the cached
kernels of all of them before numba loads one (each module with cached kernels calls it
first). A fresh install has no cache and is unaffected; a cache numba keeps elsewhere
(``NUMBA_CACHE_DIR``, or a user-wide one for a read-only install, whose files change all
at once) is not touched.
"""

from __future__ import annotations

import hashlib
import os
from functools import cache
from pathlib import Path

from hiirs.numerics.ode.methods import COMPILED_METHOD

__all__ = ["KERNEL_SOURCES", "KERNEL_CONSTANTS", "compile_notice", "engine_cached", "engine_ready", "guard", "refresh",
           "sources_digest"]

_ROOT = Path(__file__).resolve().parents[1]
#: the modules with numba-cached kernels, relative to the package
KERNEL_SOURCES = ("laws/kernels.py", "laws/kernels_energy.py", "laws/kernels_orifice.py",
                  "numerics/ode/compiled_dense.py", "numerics/ode/compiled_loop.py",
                  "numerics/ode/compiled_newton.py", "numerics/ode/compiled_passengers.py",
                  "numerics/ode/compiled_slots.py", "numerics/ode/compiled_sparse.py")
#: numba-free modules whose constants the kernels bake in when they compile (a change is a change of the kernels)
KERNEL_CONSTANTS = ("numerics/ode/road_kinds.py",)
_STAMP = _ROOT / "numerics" / "__pycache__" / "numba-kernels.sha256"


def sources_digest(root: Path = _ROOT) -> str:
    """The SHA-256 of the kernel sources and the constants they bake in, in the order of
    :data:`KERNEL_SOURCES` and :data:`KERNEL_CONSTANTS`.

    Parameters
    ----------
    root : pathlib.Path, optional
        The package folder (this installation's by default).

    Returns
    -------
    str
        Hexadecimal digest.
    """
    h = hashlib.sha256()
    for rel in KERNEL_SOURCES + KERNEL_CONSTANTS:
        h.update(rel.encode())
        h.update((root / rel).read_bytes())
    return h.hexdigest()


def _cached_files(root: Path) -> list[Path]:
    """Numba's index and data files of the kernel modules in their ``__pycache__`` folders."""
    out = []
    for rel in KERNEL_SOURCES:
        src = root / rel
        folder = src.parent / "__pycache__"
        if folder.is_dir():
            out += [p for p in folder.iterdir()
                    if p.name.startswith(src.stem + ".") and p.suffix in (".nbi", ".nbc")]
    return out


def refresh(root: Path = _ROOT, stamp: Path = _STAMP) -> bool:
    """Remove the kernels' cached files when the sources' digest differs from the one
    recorded, then record it. An unwritable tree is left as it is (numba then caches
    elsewhere).

    Parameters
    ----------
    root : pathlib.Path, optional
        The package folder (this installation's by default).
    stamp : pathlib.Path, optional
        The file that records the digest of the sources the cache was made from.

    Returns
    -------
    bool
        Whether cached files were removed.
    """
    digest = sources_digest(root)
    try:
        if stamp.read_text().strip() == digest:
            return False
    except OSError:
        pass
    removed = False
    try:
        for p in _cached_files(root):
            p.unlink(missing_ok=True)
            removed = True
        stamp.parent.mkdir(exist_ok=True)
        tmp = stamp.with_name(f"{stamp.name}.{os.getpid()}.tmp")
        tmp.write_text(digest + "\n")
        tmp.replace(stamp)
    except OSError:
        pass
    return removed


def engine_cached(root: Path = _ROOT) -> bool:
    """Whether the compiled step loop has a cached build here (else its first run compiles it,
    about a minute). True where numba caches elsewhere (``NUMBA_CACHE_DIR``): not known.

    Parameters
    ----------
    root : pathlib.Path, optional
        The package folder (this installation's by default).

    Returns
    -------
    bool
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return True
    folder = root / "numerics" / "ode" / "__pycache__"
    return folder.is_dir() and any(folder.glob("compiled_loop.advance-*.nbi"))


def engine_ready(root: Path = _ROOT, stamp: Path = _STAMP) -> bool:
    """Whether the compiled step loop will load from a cache made of the present sources:
    :func:`refresh` (what :func:`guard` does before the first kernel loads), then
    :func:`engine_cached`. ``make test`` and the test suite ask it before compiling the
    engine once for their workers.

    Parameters
    ----------
    root, stamp : pathlib.Path, optional
        As for :func:`refresh`.

    Returns
    -------
    bool
    """
    refresh(root, stamp)
    return engine_cached(root)


def compile_notice(method: str, *, linear: bool = False) -> str:
    """The line to show before a run that compiles the engine, or ``""`` when it will not.

    Parameters
    ----------
    method : str
        The run's method.
    linear : bool, optional
        Linear laws (the numpy path: nothing compiles).

    Returns
    -------
    str
    """
    if linear or method != COMPILED_METHOD or engine_cached():
        return ""
    return (f"compiling the {COMPILED_METHOD} engine (its first run here, about a minute; later runs load it "
            "from numba's cache)")


@cache
def guard() -> None:
    """:func:`refresh` once per process, before the first cached kernel is loaded."""
    refresh()
