"""The command line imports only what the command being run needs (no timing: imports).

Each run is a fresh interpreter running ``hiirs.cli.main`` as ``python -m`` does; the
modules it imported are those in ``sys.modules`` when it exits (``-X importtime`` does
not report the modules loaded through :func:`importlib.import_module`). ``hiirs --help``
imports no numpy, pint, scipy or matplotlib and no analysis; ``hiirs config show``
imports pint, numpy and the configuration's modules, but no scipy, matplotlib, dask or
analysis."""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from hiirs.cli.main import COMMANDS, chosen_command
from hiirs.numerics.lazy import lazy_module

SRC = Path(__file__).resolve().parents[1] / "src"
#: third-party packages a command's start may not import unless it needs them
HEAVY = ("numpy", "scipy", "pint", "matplotlib", "dask", "distributed", "pandas", "numba", "starlette", "uvicorn",
         "plotly")
#: hiirs parts that compute: none is imported to show help or a configuration
ANALYSES = ("analysis", "modal", "energy", "simulation", "statlin", "sweep", "calibration", "report", "export",
            "comfort", "spectra", "road")


#: runs the console command with sys.argv[1:], then writes the imported modules' names on stderr
_RUN = ("import atexit, runpy, sys\n"
        "atexit.register(lambda: sys.stderr.write('\\nMODULES ' + ' '.join(sorted(sys.modules)) + '\\n'))\n"
        "sys.argv[0] = 'hiirs'\n"
        "runpy.run_module('hiirs.cli.main', run_name='__main__', alter_sys=True)\n")


def _env() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    env["PYTHONPATH"] = os.pathsep.join([str(SRC), *filter(None, [env.get("PYTHONPATH")])])
    return env


def _imported(*argv: str) -> tuple[set[str], str]:
    """Modules imported by ``hiirs *argv`` in a fresh interpreter, and its standard output."""
    proc = subprocess.run([sys.executable, "-c", _RUN, *argv], env=_env(), capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    line = next(x for x in proc.stderr.splitlines() if x.startswith("MODULES "))
    names = set(line.split()[1:])
    assert "hiirs.cli" in names
    return names, proc.stdout


def _packages(names: set[str]) -> set[str]:
    return {n.split(".")[0] for n in names}


def _hiirs_parts(names: set[str]) -> set[str]:
    return {n.split(".")[1] for n in names if n.startswith("hiirs.")}


@pytest.mark.parametrize("argv", [("--help",), ("--version",)])
def test_help_imports_no_numerics(argv):
    names, out = _imported(*argv)
    assert not _packages(names) & set(HEAVY)
    assert {n for n in names if n.startswith("hiirs")} <= {"hiirs", "hiirs.errors", "hiirs.cli"}
    if argv == ("--help",):
        assert all(name in out for name in COMMANDS)


def test_explore_help_imports_no_web_server():
    """``hiirs explore --help`` imports its command's module, not starlette, uvicorn or plotly."""
    names, out = _imported("explore", "--help")
    assert "--port" in out and "hiirs.cli.cmd_explore" in names
    assert not _packages(names) & {"starlette", "uvicorn", "plotly"}
    assert not {n for n in names if n.startswith("hiirs.explore")}


def test_config_show_imports_the_configuration_only():
    names, out = _imported("config", "show")
    assert {"pint", "numpy"} <= _packages(names)
    assert {"hiirs.config.loader", "hiirs.cli.cmd_config"} <= names
    assert not _packages(names) & {"scipy", "matplotlib", "dask", "distributed", "pandas", "numba"}
    assert not _hiirs_parts(names) & set(ANALYSES)
    assert not names & {"hiirs.system.response", "hiirs.config.physical", "hiirs.system.physical"}
    assert not {n for n in names if n.startswith("hiirs.cli.cmd_")} - {"hiirs.cli.cmd_config"}
    from hiirs.config import load_config

    assert out == load_config().toml


def test_a_command_s_help_imports_its_module_only():
    names, out = _imported("frf", "-h")
    assert "--f-min" in out
    assert {n for n in names if n.startswith("hiirs.cli.cmd_")} == {"hiirs.cli.cmd_frf"}


def test_the_command_table_is_the_modules_names_and_help():
    for name, (modname, text) in COMMANDS.items():
        mod = importlib.import_module(f"hiirs.cli.{modname}")
        assert (mod.NAME, mod.HELP) == (name, text), f"COMMANDS in hiirs/cli/main.py differs from {modname}"


@pytest.mark.parametrize("argv, command", [
    (["config", "show"], "config"), (["--version"], None), (["-h", "frf"], "frf"), (["nope", "frf"], None),
    ([], None), (["--", "road", "--speed", "36"], "road")])
def test_the_command_is_the_first_word(argv, command):
    assert chosen_command(argv) == command


def test_pint_works_and_dask_and_scipy_import_after_a_command():
    script = ("import contextlib, io, sys\n"
              "from hiirs.cli.main import main\n"
              "with contextlib.redirect_stdout(io.StringIO()):\n"
              "    assert main(['config', 'show']) == 0\n"
              "import os, dask.base, pint, scipy.special\n"
              "from hiirs.config.units import to_si\n"
              "assert to_si('k', '1.2 MPa', 'Pa') == 1.2e6 and 'MPLBACKEND' not in os.environ\n")
    proc = subprocess.run([sys.executable, "-c", script], env=_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]


def test_a_lazy_module_imports_on_first_attribute():
    assert lazy_module("os") is os
    lazy = lazy_module("hiirs.numerics.lazy_probe_missing")
    with pytest.raises(ModuleNotFoundError):
        lazy.anything
    special = lazy_module("scipy.special")
    assert special.ndtr(0.0) == 0.5 and "ndtr" in vars(special)
