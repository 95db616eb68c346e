"""Tables for the Python data ecosystem: pandas, xarray and Parquet, all optional.

pandas, xarray and pyarrow are not needed by hiirs itself; ``pip install hiirs[io]``
installs them. :func:`require` imports one when a method needs it and otherwise raises
:class:`MissingDependencyError` (a :class:`~hiirs.errors.HiirsError` and an
:class:`ImportError`) with a one-line message naming the extra. :func:`write_parquet`
writes a table through the output layer's atomic write, with its units and the current
provenance in the file's metadata.
"""

from __future__ import annotations

import importlib
import io
import json
import os
from collections.abc import Mapping

from hiirs.errors import HiirsError
from hiirs.output.files import atomic_write_bytes, check_output_path
from hiirs.output.provenance import current

__all__ = ["EXTRA", "MissingDependencyError", "require", "check_parquet", "write_parquet"]

#: the optional-dependency extra that installs pandas, xarray and pyarrow
EXTRA = "io"

_PIP = {"pandas": "pandas", "xarray": "xarray", "pyarrow": "pyarrow"}


class MissingDependencyError(HiirsError, ImportError):
    """An optional package (pandas, xarray, pyarrow) that a method needs is not installed."""


def require(module: str, what: str):
    """Import an optional package, or fail with one line naming ``pip install hiirs[io]``.

    Parameters
    ----------
    module : {"pandas", "xarray", "pyarrow"}
        The package.
    what : str
        What needs it, for the message (``"FrequencyResponse.to_xarray()"``).

    Returns
    -------
    module
        The imported package.

    Raises
    ------
    MissingDependencyError
        When the package cannot be imported.
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingDependencyError(f"{what} needs {_PIP.get(module, module)}, which is not installed; "
                                     f"install it with: pip install 'hiirs[{EXTRA}]'") from None


def check_parquet(path: str | os.PathLike, key: str = "--parquet") -> None:
    """Check, before computing, that a Parquet file can be written: pyarrow and the path.

    Parameters
    ----------
    path : str or path-like
        The Parquet file.
    key : str
        The option that named it.

    Raises
    ------
    MissingDependencyError
        Without pyarrow or pandas.
    OutputPathError
        For a path that cannot be written (see :func:`hiirs.output.check_output_path`).
    """
    require("pyarrow", f"{key} (Parquet output)")
    require("pandas", f"{key} (Parquet output)")
    check_output_path(path, key)


def write_parquet(frame, path: str | os.PathLike, *, units: Mapping[str, str | None] | None = None,
                  key: str = "--parquet") -> None:
    """Write a :class:`pandas.DataFrame` as Parquet, atomically, with units and provenance.

    The file's key-value metadata gets ``hiirs-units`` (column -> unit, JSON) and, when a
    command is running, ``hiirs-provenance`` (:func:`hiirs.output.current`).

    Parameters
    ----------
    frame : pandas.DataFrame
        The table (its index is written as well).
    path : str or path-like
        The Parquet file (parent folders are created).
    units : mapping, optional
        Unit of each column.
    key : str
        The option that named the path, for error messages.
    """
    pa = require("pyarrow", f"{key} (Parquet output)")
    pq = importlib.import_module("pyarrow.parquet")
    check_output_path(path, key)
    tbl = pa.Table.from_pandas(frame)
    meta = dict(tbl.schema.metadata or {})
    if units:
        meta[b"hiirs-units"] = json.dumps(dict(units), sort_keys=True).encode("utf-8")
    prov = current()
    if prov is not None:
        meta[b"hiirs-provenance"] = json.dumps(prov.to_dict(), sort_keys=True).encode("utf-8")
    tbl = tbl.replace_schema_metadata(meta)
    buf = io.BytesIO()
    pq.write_table(tbl, buf)
    atomic_write_bytes(path, buf.getvalue(), key=key)
