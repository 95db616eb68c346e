"""Safe output files: atomic replacement of regular files only, the umask honoured.

Every file hiirs writes goes through :func:`atomic_open`:

* the content goes to a temporary file beside the target and is renamed into place on
  success, so a reader sees the old file or the complete new one, never half of it;
* only a regular file (or a new path) is replaced: a FIFO, a device, a socket or a
  folder at the path is refused with :class:`OutputPathError` (exit code 2 on the
  command line), never replaced by a file;
* a symbolic link is written *through*: its target is replaced and the link kept;
* a new file gets the mode ``0666 & ~umask`` (``0644`` under umask 022); a replaced
  file keeps its mode;
* ``-`` is standard output (for CSV and JSON);
* an error names the file the user asked for, never the temporary file.
"""

from __future__ import annotations

import os
import signal
import stat
import sys
import tempfile
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

from hiirs.errors import ConfigError

__all__ = ["STDOUT", "OutputPathError", "check_input_path", "check_output_path", "atomic_open", "atomic_write_bytes",
           "atomic_write_text", "json_default", "new_file_mode", "remove_stale"]

#: the path that means standard output
STDOUT = "-"


class OutputPathError(ConfigError):
    """An output path that cannot be written safely (a FIFO, a device, a folder ...)."""


def new_file_mode() -> int:
    """The mode of a new file under the process umask (``0o644`` under umask 022).

    Returns
    -------
    int
    """
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"),
                       (stat.S_ISDIR, "a folder")):
        if test(mode):
            return name
    return "not a regular file"


def check_input_path(path: str | os.PathLike, key: str, *, allow_stdin: bool = False) -> Path | None:
    """Check that ``path`` is a regular file that can be read, before it is opened.

    Opening a FIFO blocks until a writer appears and a device can be endless, so only a
    regular file (or a symbolic link to one) is read.

    Parameters
    ----------
    path : str or path-like
        The input file.
    key : str
        The option that named it (for the message).
    allow_stdin : bool
        Accept ``-`` (standard input); returns ``None`` for it.

    Returns
    -------
    pathlib.Path or None
        The file, or ``None`` for standard input.

    Raises
    ------
    ConfigError
        For a missing path, a FIFO, device, socket or folder, or an unreadable file.
    """
    text = os.fspath(path)
    if text == STDOUT and allow_stdin:
        return None
    try:
        st = os.stat(text)
    except OSError as exc:
        raise ConfigError(key, text, f"a readable file ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ConfigError(key, text, f"a regular file (it is {_kind(st.st_mode)}; hiirs reads only regular files)")
    if not os.access(text, os.R_OK):
        raise ConfigError(key, text, "a readable file (permission denied)")
    return Path(text)


def check_output_path(path: str | os.PathLike, key: str = "--out", *, allow_stdout: bool = False,
                      create_parents: bool = True, probe: bool = True) -> Path | None:
    """Check that ``path`` can be written as a file, before any computation starts.

    Parameters
    ----------
    path : str or path-like
        The output file.
    key : str
        The option that named it (for the message).
    allow_stdout : bool
        Accept ``-`` (standard output); returns ``None`` for it.
    create_parents : bool
        Whether missing parent folders will be created (then an ancestor that is a file
        is refused); otherwise the parent must exist.
    probe : bool
        Make an empty folder in the nearest existing folder and remove it, to see that the
        file system lets anything be made there; False where the caller has just probed that
        folder (the other files of one output folder).

    Returns
    -------
    pathlib.Path or None
        The file that will be replaced (a symbolic link resolved to its target), or
        ``None`` for standard output.

    Raises
    ------
    OutputPathError
        For ``-`` where standard output is not allowed, a FIFO, device, socket or
        folder at the path, a parent that is not a folder, or a read-only folder.
    """
    text = os.fspath(path)
    if text == STDOUT:
        if allow_stdout:
            return None
        raise OutputPathError(key, text, "a file path ('-' for standard output is only for CSV and JSON)")
    if not text or text.endswith(("/", os.sep)):
        raise OutputPathError(key, text, "a file path (not a folder)")
    target = Path(os.path.realpath(text)) if os.path.islink(text) else Path(text)
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    except NotADirectoryError:
        st = None
    except OSError as exc:
        raise OutputPathError(key, text, f"a writable path ({exc.strerror})") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise OutputPathError(key, text, f"a regular file or a new path (it is {_kind(st.st_mode)}; "
                                         "hiirs never replaces it)")
    parent = target.parent
    found = parent                               # the nearest folder that exists
    while not found.exists():
        if not create_parents:
            raise OutputPathError(key, text, f"a path in an existing folder ({str(parent)!r} does not exist)")
        if found.parent == found:
            break
        found = found.parent
    if found.exists() and not found.is_dir():
        raise OutputPathError(key, text, f"a path inside a folder ({str(found)!r} is a file)")
    if found.exists() and not os.access(found, os.W_OK | os.X_OK):
        raise OutputPathError(key, text, f"a path in a writable folder ({str(found)!r} is not writable)")
    refused = _refused_in(found) if probe and found.is_dir() else None
    if refused is not None:
        raise OutputPathError(key, text, f"a path in a writable folder (nothing can be made in {str(found)!r}: "
                                         f"{refused})")
    return target


def _refused_in(folder: Path) -> str | None:
    """Why nothing can be made in ``folder``, or None: an empty folder is made in it and removed.

    ``os.access`` answers from the permission bits; for root it says yes where the file
    system refuses (``/proc``, a security module's label on a container's volume), and the
    refusal would come only when the results are written, after the computation.
    """
    held = _hold_interrupts()                    # the probe is removed even if a signal arrives
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".hiirs-probe-", dir=folder))
    except OSError as exc:
        return exc.strerror or str(exc)
    finally:
        _release_interrupts(held)
    return None


class _Unclosable:
    """Standard output handed out by :func:`atomic_open` for ``-`` (flushed, not closed)."""

    def __init__(self, stream) -> None:
        self._stream = stream

    def write(self, data) -> int:
        """Write to the stream.

        Parameters
        ----------
        data : str or bytes

        Returns
        -------
        int
        """
        return self._stream.write(data)

    def flush(self) -> None:
        """Flush the stream."""
        self._stream.flush()


@contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "w", *, key: str = "--out") -> Iterator[IO]:
    """Open a temporary file beside ``path``; on a clean exit it replaces ``path``.

    Readers see either the old file or the complete new one; the temporary file is
    removed when the block raises (an interrupt included), and nothing is left at
    ``path``. See the module docstring for FIFOs, devices, links, modes and ``-``.

    Parameters
    ----------
    path : str or path-like
        File to write (parent folders are created); ``-`` is standard output.
    mode : {"w", "wb"}
        Text (UTF-8) or binary.
    key : str
        The option that named the path, for error messages.

    Yields
    ------
    file object
        Write to it; it is flushed, synced and renamed into place on exit.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"mode: got {mode!r}, expected 'w' or 'wb'")
    target = check_output_path(path, key, allow_stdout=True)
    if target is None:
        stream = sys.stdout if mode == "w" else sys.stdout.buffer
        out = _Unclosable(stream)
        yield out
        out.flush()
        return
    shown = os.fspath(path)
    held = _hold_interrupts()
    try:
        f, tmp = _open_temporary(target, mode, shown)
    except BaseException:
        _release_interrupts(held)
        raise
    try:
        with f:
            _release_interrupts(held)   # an interrupt held until now lands here: f is closed, tmp removed
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError) and not isinstance(exc, ConfigError) and exc.filename == tmp:
            raise OSError(exc.errno, exc.strerror, shown) from None
        raise


#: Signals held while the temporary file is made and handed to its ``with`` block.
_HELD = (signal.SIGINT, signal.SIGTERM)


def _hold_interrupts():
    """Record SIGINT and SIGTERM instead of acting on them (main thread only); what to restore.

    Between ``mkstemp`` creating the file and its name being bound, or ``os.fdopen`` making
    the file object and the ``with`` block taking it, an interrupt would leave the temporary
    file behind or abandon the object (a ResourceWarning at collection). A signal arriving
    meanwhile is recorded by a Python handler (a per-thread mask would not do: another
    thread of the process, a pool's manager thread, receives it) and raised again by
    :func:`_release_interrupts` once the ``with`` block owns the file.
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    pending: list[int] = []
    old = {}
    for sig in _HELD:
        current = signal.getsignal(sig)
        if current is not None:       # None: a handler not installed from Python, left alone
            old[sig] = signal.signal(sig, lambda s, _frame: pending.append(s))
    return old, pending


def _release_interrupts(held) -> None:
    """Restore the handlers :func:`_hold_interrupts` replaced and raise the first signal it recorded."""
    if held is None:
        return
    old, pending = held
    for sig, handler in old.items():
        signal.signal(sig, handler)
    if pending:
        signal.raise_signal(pending[0])


def _open_temporary(target: Path, mode: str, shown: str):
    """A new temporary file beside ``target`` with ``target``'s permissions, open, and its name."""
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, shown) from None
    try:
        try:
            old = os.stat(target).st_mode & 0o7777
        except OSError:
            old = new_file_mode()
        os.fchmod(fd, old)
        return os.fdopen(fd, mode, **({"encoding": "utf-8", "newline": "\n"} if mode == "w" else {})), tmp
    except BaseException:
        os.close(fd)
        os.unlink(tmp)
        raise


def atomic_write_bytes(path: str | os.PathLike, data: bytes, *, key: str = "--out") -> None:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_open`).

    A PNG gets a text chunk with the provenance of the current command
    (:func:`hiirs.output.provenance.current`), when there is one.

    Parameters
    ----------
    path : str or path-like
        File to write (parent folders are created).
    data : bytes
        Content.
    key : str
        The option that named the path, for error messages.
    """
    from hiirs.output.provenance import current, png_with_provenance

    prov = current()
    if prov is not None:
        data = png_with_provenance(data, prov)
    with atomic_open(path, "wb", key=key) as f:
        f.write(data)


def remove_stale(folder: str | os.PathLike, owned, written) -> list[str]:
    """Remove the files a command owns in ``folder`` that its run has not just written.

    A command that writes a fixed set of names into a folder (``hiirs simulate``) writes
    fewer of them on some runs (no motor, no Parquet writer): the ones an earlier run left
    there would then stand beside this run's files as if they were its own. Called after
    the new files are in place, so that an interrupt before it leaves the earlier run's
    extra files (as it found them) and never a folder without this run's files. Only
    regular files are removed (not links, folders or anything else at those names); one
    that this user may not remove is left.

    Parameters
    ----------
    folder : str or path-like
    owned : iterable of str
        Every file name the command writes there.
    written : iterable of str
        The names this run wrote.

    Returns
    -------
    list of str
        The paths removed.
    """
    root, keep, removed = Path(folder), set(written), []
    for name in owned:
        path = root / name
        if name in keep:
            continue
        try:
            mode = os.lstat(path).st_mode
        except OSError:
            continue
        if stat.S_ISREG(mode):
            try:
                path.unlink()
            except (FileNotFoundError, PermissionError):   # gone meanwhile, or not this user's to remove
                continue
            removed.append(str(path))
    return removed


def atomic_write_text(path: str | os.PathLike, text: str, *, key: str = "--out") -> None:
    """Write UTF-8 ``text`` to ``path`` atomically (see :func:`atomic_open`).

    Parameters
    ----------
    path : str or path-like
        File to write (parent folders are created); ``-`` is standard output.
    text : str
        Content, encoded as UTF-8.
    key : str
        The option that named the path, for error messages.
    """
    with atomic_open(path, "w", key=key) as f:
        f.write(text)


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
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")
