"""Output folders written as a whole: built beside the target, then moved into place.

A report is many files. :func:`atomic_folder` hands out a temporary folder beside the
target; on a clean exit its files are moved into the target (a new target folder is the
temporary folder renamed, in one step), and when the block raises (an interrupt
included) the temporary folder is removed and the target is left as it was. Every file
name is checked again before the first file is moved, so a move never stops half way
for a FIFO or a folder in the way. :func:`check_output_folder` checks the target before
anything is computed.
"""

from __future__ import annotations

import os
import shutil
import stat
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from hiirs.output.files import OutputPathError, check_output_path, new_file_mode

__all__ = ["REPORT_SUFFIXES", "check_output_folder", "atomic_folder"]

#: the kinds of file a report folder holds: an entry of the folder with one of these
#: suffixes may be replaced and must be a regular file
REPORT_SUFFIXES = (".csv", ".png", ".json", ".md", ".html", ".txt", ".parquet")


def check_output_folder(path: str | os.PathLike, key: str = "--out",
                        suffixes: tuple[str, ...] = REPORT_SUFFIXES, names: tuple[str, ...] = ()) -> Path:
    """Check that ``path`` can receive the files of a report, before any computation starts.

    Parameters
    ----------
    path : str or path-like
        The output folder (created if missing).
    key : str
        The option that named it.
    suffixes : tuple of str
        Entries of an existing folder with these suffixes may be replaced, so each must be
        a regular file (or a link to one).
    names : tuple of str
        Further file names that will be written into the folder.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    OutputPathError
        For ``-``, a path that is a file, an unwritable parent, or an entry in the way.
    """
    text = os.fspath(path)
    if text in ("", "-"):
        raise OutputPathError(key, text, "an output folder")
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise OutputPathError(key, text, "a folder (it is a file)")
    try:
        check_output_path(out / (names[0] if names else "results.json"), key)
    except OutputPathError as exc:
        if out.exists():                         # a file of the folder in the way: it is named
            raise
        raise OutputPathError(key, text, exc.expected) from None   # the folder cannot be made
    if out.is_dir():
        with os.scandir(out) as entries:
            present = [e.name for e in entries]
        for name in present:
            if name.endswith(suffixes) or name in names:
                check_output_path(out / name, key, probe=False)     # the folder was probed above
    return out


def _move_into(tmp: Path, out: Path, key: str) -> None:
    """Move every file of ``tmp`` into the existing folder ``out`` (checked first, all of them)."""
    moves = []
    for k, src in enumerate(sorted(tmp.iterdir())):         # one probe of the folder serves every file
        target = check_output_path(out / src.name, key, create_parents=False, probe=k == 0)
        try:
            mode = stat.S_IMODE(os.stat(target).st_mode)
        except FileNotFoundError:
            mode = None
        moves.append((src, target, mode))
    for src, target, mode in moves:
        if mode is not None:
            os.chmod(src, mode)
        os.replace(src, target)


@contextmanager
def atomic_folder(path: str | os.PathLike, key: str = "--out") -> Iterator[Path]:
    """A temporary folder beside ``path`` whose files replace those of ``path`` on a clean exit.

    Parameters
    ----------
    path : str or path-like
        The output folder; created (by renaming the temporary folder) if missing, else its
        files of the same names are replaced and its other files kept.
    key : str
        The option that named it, for error messages.

    Yields
    ------
    pathlib.Path
        Write the files here (with :func:`hiirs.output.atomic_open` or any other way).
    """
    out = check_output_folder(path, key)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent))
    except OSError as exc:        # named as given, not as the hidden folder beside it
        raise OutputPathError(key, str(path), f"a folder that can be created ({exc.strerror or exc} in "
                                              f"{str(out.parent)!r})") from None
    try:
        os.chmod(tmp, new_file_mode() | ((new_file_mode() & 0o444) >> 2))   # rwx where rw-, like mkdir
        yield tmp
        if out.is_dir():
            _move_into(tmp, out, key)
            tmp.rmdir()
        else:
            os.rename(tmp, out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
