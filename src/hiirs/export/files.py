"""A :class:`~hiirs.export.statespace.LinearModel` as ``.npz``, MATLAB ``.mat`` or JSON, and back.

Every format holds ``A``, ``B``, ``C``, ``D``, the names, units and descriptions of the
inputs, outputs and states, the metadata and the provenance of the command:

* ``.npz``: arrays ``A B C D``, string arrays ``input_names``, ``input_units`` … and
  ``metadata`` (a JSON string);
* ``.mat`` (:func:`scipy.io.savemat`, MATLAB 5): the same names (cell arrays of char),
  ``ss(A, B, C, D)`` in MATLAB;
* ``.json``: the document of ``schemas/statespace.schema.json``.
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from hiirs.errors import ConfigError, HiirsError
from hiirs.export.model import Channel, LinearModel
from hiirs.output import SCHEMA_VERSION, atomic_open, atomic_write_bytes, current, json_default
from hiirs.output.files import check_input_path

__all__ = ["FORMATS", "write_statespace", "read_statespace", "load_statespace"]

#: file suffix -> format
FORMATS = {".npz": "npz", ".mat": "mat", ".json": "json"}
_GROUPS = ("input", "output", "state")
_KIND = "hiirs.statespace"


def _format(path, key: str) -> str:
    suffix = Path(str(path)).suffix.lower()
    if suffix not in FORMATS:
        raise ConfigError(key, str(path), f"a file ending in one of {', '.join(FORMATS)}")
    return FORMATS[suffix]


def _document(model: LinearModel) -> dict:
    prov = current()
    doc = {"schema_version": SCHEMA_VERSION, "kind": _KIND, "metadata": model.metadata,
           "A": model.a, "B": model.b, "C": model.c, "D": model.d}
    for g, chans in zip(_GROUPS, (model.inputs, model.outputs, model.states)):
        doc[g + "s"] = [c.to_dict() for c in chans]
    if prov is not None:
        doc["provenance"] = prov.to_dict()
    return doc


def write_statespace(model: LinearModel, path, key: str = "--out") -> None:
    """Write the model atomically; the format follows the suffix (``.npz``, ``.mat``, ``.json``).

    Parameters
    ----------
    model : LinearModel
    path : str or path-like
    key : str
        The option that named the path (for messages).
    """
    fmt = _format(path, key)
    doc = _document(model)
    if fmt == "json":
        with atomic_open(path, "w", key=key) as f:
            f.write(json.dumps(doc, indent=1, sort_keys=True, default=json_default) + "\n")
        return
    arrays = {k: np.asarray(doc[k]) for k in "ABCD"}
    for g in _GROUPS:
        for field in ("name", "unit", "description"):
            values = [c[field] for c in doc[g + "s"]]
            arrays[f"{g}_{field}s"] = np.array(values, dtype=object if fmt == "mat" else str)
    arrays["metadata"] = json.dumps({"metadata": doc["metadata"], "provenance": doc.get("provenance"),
                                     "schema_version": SCHEMA_VERSION, "kind": _KIND}, default=json_default)
    buf = io.BytesIO()
    if fmt == "npz":
        np.savez(buf, **arrays)
    else:
        from scipy.io import savemat

        savemat(buf, arrays, do_compression=True, oned_as="column")
    atomic_write_bytes(path, buf.getvalue(), key=key)


def _channels(names, units, descriptions) -> tuple[Channel, ...]:
    def flat(v) -> list[str]:
        return [str(np.asarray(x).ravel()[0]) if np.size(x) else "" for x in np.asarray(v, dtype=object).ravel()]
    return tuple(Channel(n, u, d) for n, u, d in zip(flat(names), flat(units), flat(descriptions)))


def _from_json(path) -> LinearModel:
    doc = json.loads(Path(path).read_text("utf-8"))
    chans = [tuple(Channel(c["name"], c["unit"], c.get("description", "")) for c in doc[g + "s"]) for g in _GROUPS]
    mats = [np.array(doc[k], dtype=np.float64).reshape(-1, len(chans[j])) for k, j in zip("ABCD", (2, 0, 2, 0))]
    return LinearModel(*mats, *chans, doc.get("metadata", {}))


def _from_arrays(path, fmt: str) -> LinearModel:
    if fmt == "npz":
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    else:
        from scipy.io import loadmat

        data = loadmat(path)
    chans = [_channels(data[f"{g}_names"], data[f"{g}_units"], data[f"{g}_descriptions"]) for g in _GROUPS]
    meta = json.loads(str(np.asarray(data["metadata"]).ravel()[0]))
    mats = [np.asarray(data[k], dtype=np.float64).reshape(-1, len(chans[j])) for k, j in zip("ABCD", (2, 0, 2, 0))]
    return LinearModel(*mats, *chans, meta.get("metadata", {}))


def read_statespace(path) -> LinearModel:
    """Read a model written by :func:`write_statespace` (or ``hiirs export statespace``).

    Parameters
    ----------
    path : str or path-like
        A ``.npz``, ``.mat`` or ``.json`` file: a regular file (a FIFO or a device is refused
        before it is opened).

    Returns
    -------
    LinearModel

    Raises
    ------
    ConfigError
        Naming ``path``: not a readable regular file, or not a state space of this form (a
        missing or malformed entry, or a matrix that is not finite).
    """
    fmt = _format(path, "path")
    check_input_path(path, "path")
    try:
        model = _from_json(path) if fmt == "json" else _from_arrays(path, fmt)
    except (ValueError, KeyError, IndexError, TypeError, AttributeError, OSError, HiirsError) as exc:
        what = f"{type(exc).__name__}: {exc}" if not isinstance(exc, KeyError) else f"no entry {exc}"
        raise ConfigError("path", str(path), f"a state space written by hiirs export statespace ({what})") from None
    for name in "ABCD":
        if not np.all(np.isfinite(getattr(model, name.lower()))):
            raise ConfigError("path", str(path), f"a state space with finite matrices ({name} is not)")
    return model


def load_statespace(path, kind: str = "scipy"):
    """An exported model as a :class:`scipy.signal.StateSpace` (or python-control's).

    Parameters
    ----------
    path : str or path-like
        A ``.npz``, ``.mat`` or ``.json`` file of ``hiirs export statespace``.
    kind : {"scipy", "control", "hiirs"}
        ``"control"`` needs python-control; ``"hiirs"`` gives the
        :class:`~hiirs.export.statespace.LinearModel` with names, units and metadata.

    Returns
    -------
    scipy.signal.StateSpace or control.StateSpace or LinearModel
    """
    if kind not in ("scipy", "control", "hiirs"):
        raise ConfigError("kind", kind, "'scipy', 'control' or 'hiirs'")
    model = read_statespace(path)
    return {"scipy": model.to_scipy, "control": model.to_control, "hiirs": lambda: model}[kind]()
