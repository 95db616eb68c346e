"""Atomic file output: a file is either complete or absent, never half-written."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

__all__ = ["atomic_open", "atomic_write_text", "atomic_write_bytes", "json_default"]


@contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "w") -> Iterator[IO]:
    """Open a temporary file beside ``path``; on a clean exit it replaces ``path``.

    Readers see either the old file or the complete new one; the temporary file is
    removed when the block raises (an interrupt included), and nothing is left at
    ``path``.

    Parameters
    ----------
    path : str or path-like
        File to write (parent folders are created).
    mode : {"w", "wb"}
        Text (UTF-8) or binary.

    Yields
    ------
    file object
        Write to it; it is flushed, synced and renamed into place on exit.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"mode: got {mode!r}, expected 'w' or 'wb'")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, mode, **({"encoding": "utf-8"} if mode == "w" else {})) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_open`).

    Parameters
    ----------
    path : str or path-like
        File to write (parent folders are created).
    data : bytes
        Content.
    """
    with atomic_open(path, "wb") as f:
        f.write(data)


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write UTF-8 ``text`` to ``path`` atomically (see :func:`atomic_write_bytes`).

    Parameters
    ----------
    path : str or path-like
        File to write (parent folders are created).
    text : str
        Content, encoded as UTF-8.
    """
    atomic_write_bytes(path, text.encode("utf-8"))


def json_default(o):
    """``json.dumps`` fallback for numpy arrays and scalars and complex numbers.

    Parameters
    ----------
    o : object
        Object that :mod:`json` cannot serialise by itself.

    Returns
    -------
    object
        A list for an array, a Python scalar for a numpy scalar, ``{"re": x, "im": y}``
        for a complex number.

    Raises
    ------
    TypeError
        For any other object (as :func:`json.dumps` expects).
    """
    import numpy as np

    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.bool_):
        return bool(o)
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, (complex, np.complexfloating)):
        return {"re": float(o.real), "im": float(o.imag)}
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")
