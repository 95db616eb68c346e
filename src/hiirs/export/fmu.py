"""The physical model as an FMI 2.0 Model Exchange FMU (``hiirs export fmu``).

The FMU holds ``modelDescription.xml`` (:mod:`hiirs.export.fmu_xml`), the C sources
(``fmu_model.c``, shipped with hiirs, and the generated ``model_data.h``,
:mod:`hiirs.export.fmu_source`) and their shared library for this platform, compiled by
the system's ``gcc`` at export time: no Python at run time. Its derivatives are the
assembly's (:meth:`hiirs.system.assemble.Assembly.derivative`), nonlinear laws included.
The build happens in a temporary folder beside the target, and the FMU is written
atomically: a failed export leaves nothing behind.
"""

from __future__ import annotations

import hashlib
import io
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
import uuid
import zipfile
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from hiirs.config import Config
from hiirs.config.physical import model_from_options as physical_model
from hiirs.errors import ConfigError, ModelError
from hiirs.export.fmu_source import model_data
from hiirs.export.fmu_tables import FmuTables, fmu_tables
from hiirs.export.fmu_xml import model_description
from hiirs.output.files import OutputPathError, atomic_write_bytes
from hiirs.system.physical import PhysicalModel

__all__ = ["FmuInfo", "export_fmu", "export_fmu_from_config", "fmu_platform", "physical_model"]

#: the compiler and its flags (no fast-math: the FMU's arithmetic is the assembly's)
COMPILER = "gcc"
CFLAGS = ("-shared", "-fPIC", "-O2", "-std=gnu11", "-fvisibility=hidden")
#: seconds the compiler may take
COMPILE_TIMEOUT = 600.0


@dataclass(frozen=True)
class FmuInfo:
    """What :func:`export_fmu` wrote.

    Parameters
    ----------
    path : str
    guid, identifier : str
    n_states, n_inputs, n_outputs : int
    laws : str
        ``"nonlinear"`` or ``"linear"``.
    """

    path: str
    guid: str
    identifier: str
    n_states: int
    n_inputs: int
    n_outputs: int
    laws: str


def fmu_platform() -> str:
    """The FMI 2.0 platform folder of this machine (``linux64``).

    Returns
    -------
    str

    Raises
    ------
    ConfigError
        On a platform other than Linux on x86-64.
    """
    machine = platform.machine().lower()
    if sys.platform.startswith("linux") and machine in ("x86_64", "amd64") and sys.maxsize > 2 ** 32:
        return "linux64"
    raise ConfigError("platform", f"{sys.platform}/{machine}", "Linux on x86-64 (binaries/linux64)")


def _compiler() -> str:
    found = shutil.which(COMPILER)
    if found is None:
        raise ConfigError("PATH", COMPILER, "a C compiler 'gcc' on PATH: the FMU's binary is built at export time")
    return found


def _identifier(name: str) -> str:
    """A C identifier for the model (the binary's name)."""
    text = re.sub(r"[^A-Za-z0-9_]", "_", name or "model")
    return "hiirs_" + text


def _date() -> str:
    """Now in UTC, ISO 8601 (``SOURCE_DATE_EPOCH`` where set, for reproducible builds)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    stamp = float(epoch) if epoch and epoch.isdigit() else time.time()
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(stamp))


def _compile(folder: Path, identifier: str, plat: str) -> Path:
    """``sources/`` compiled to ``binaries/<plat>/<identifier>.so``."""
    out = folder / "binaries" / plat / f"{identifier}.so"
    out.parent.mkdir(parents=True)
    cmd = [_compiler(), *CFLAGS, "-o", str(out), str(folder / "sources" / "fmu_model.c"), "-lm"]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=COMPILE_TIMEOUT, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise ModelError(f"FMU export: the C compiler did not run ({exc})") from None
    if done.returncode != 0:
        first = (done.stderr.strip().splitlines() or ["no message"])[0]
        raise ModelError(f"FMU export: gcc failed ({first})")
    return out


def _zip(folder: Path) -> bytes:
    """The folder's files as a zip archive (sorted, deflated)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted(p for p in folder.rglob("*") if p.is_file()):
            z.write(f, f.relative_to(folder).as_posix())
    return buf.getvalue()


def _provenance(model: PhysicalModel, t: FmuTables, provenance: dict | None) -> dict:
    from hiirs import __version__

    prov = {"hiirs_version": __version__, "configuration": model.name}
    prov.update(provenance or {})
    prov.update({"laws": "linear" if t.linear else "nonlinear",
                 "charge_pressure_pa": "none" if model.charge_pressure is None else repr(model.charge_pressure),
                 "line_segments": model.line.segments, "start": "static operating point" if not t.linear
                 else "rest (deviations from the operating point)"})
    return {k: ("" if v is None else " ".join(v) if isinstance(v, (list, tuple)) else v) for k, v in prov.items()}


def _build_dir(target: Path, key: str):
    """A temporary folder beside ``target`` (in the system's where its folder is still to be made)."""
    parent = target.parent if target.parent.is_dir() else None
    try:
        return tempfile.TemporaryDirectory(prefix=f".{target.name}.", dir=parent)
    except OSError as exc:
        raise OutputPathError(key, os.fspath(target), f"a path in a writable folder ({exc.strerror})") from None


def export_fmu(model: PhysicalModel, path: str | os.PathLike, *, outputs: list[str] | None = None,
               provenance: dict | None = None, key: str = "--out") -> FmuInfo:
    """Write the FMI 2.0 Model Exchange FMU of ``model`` to ``path``.

    Parameters
    ----------
    model : PhysicalModel
        Linear or nonlinear laws (its assembly is what the FMU integrates).
    path : str or path-like
        The ``.fmu`` file.
    outputs : list of str, optional
        Output names or groups (default every output).
    provenance : dict, optional
        Where the model came from (``Provenance.to_dict()``): written to the model description.
    key : str
        The option that named ``path``, for messages.

    Returns
    -------
    FmuInfo

    Raises
    ------
    ConfigError
        For an unknown output, a model the FMU cannot express, no ``gcc`` or another platform.
    """
    plat = fmu_platform()
    _compiler()
    t = fmu_tables(model, outputs)
    identifier = _identifier(model.name)
    draft = model_data(t, "", identifier)
    guid = "{" + str(uuid.uuid5(uuid.NAMESPACE_OID, hashlib.sha256(draft.encode()).hexdigest())) + "}"
    prov = _provenance(model, t, provenance)
    laws = "linear" if t.linear else "nonlinear"
    xml = model_description(t, guid=guid, identifier=identifier, model_name=f"hiirs.{model.name or 'model'}",
                            description=f"hiirs physical model of {model.name!r}, {laws} laws "
                                        f"(configuration sha256 {prov.get('config_sha256', 'unknown')})",
                            version=prov["hiirs_version"], date=_date(), provenance=prov)
    target = Path(path)
    with _build_dir(target, key) as tmp:
        folder = Path(tmp)
        (folder / "sources").mkdir()
        source = resources.files("hiirs.export").joinpath("fmu_model.c").read_text(encoding="utf-8")
        (folder / "sources" / "fmu_model.c").write_text(source, encoding="utf-8")
        (folder / "sources" / "model_data.h").write_text(model_data(t, guid, identifier), encoding="utf-8")
        (folder / "modelDescription.xml").write_text(xml, encoding="utf-8")
        _compile(folder, identifier, plat)
        atomic_write_bytes(target, _zip(folder), key=key)
    return FmuInfo(os.fspath(path), guid, identifier, len(t.states), len(t.inputs), len(t.outputs), laws)


def export_fmu_from_config(cfg: Config, path: str | os.PathLike, *, linear: bool = False,
                           charge_pressure: str | float | None = None, outputs: list[str] | None = None,
                           key: str = "--out") -> FmuInfo:
    """The FMU of a configuration's physical model (:func:`physical_model`, :func:`export_fmu`),
    stamped with the current command's provenance (else the configuration's).

    Parameters
    ----------
    cfg : Config
    path : str or path-like
        The ``.fmu`` file.
    linear : bool
    charge_pressure : str or float, optional
    outputs : list of str, optional
    key : str

    Returns
    -------
    FmuInfo
    """
    from hiirs.output.provenance import current, from_config

    if not os.fspath(path).endswith(".fmu"):
        raise ConfigError(key, os.fspath(path), "a file name ending in .fmu")
    fmu_platform()
    _compiler()
    model = physical_model(cfg, linear=linear, charge_pressure=charge_pressure)
    prov = current() or from_config(cfg)
    return export_fmu(model, path, outputs=outputs, provenance=prov.to_dict(), key=key)
