"""Entry point of the ``hiirs`` command."""

from __future__ import annotations

import argparse
import importlib
import os
import shlex
import sys

from hiirs import __version__
from hiirs.cli.common import check_inputs, config_parent
from hiirs.errors import HiirsError
from hiirs.output.provenance import set_command, set_current
from hiirs.output.signals import exit_code, handle_termination

__all__ = ["main", "entry", "COMMANDS"]

#: command modules under hiirs.cli, each with NAME, HELP, register(sub, parent), run(args)
COMMANDS = ("cmd_config", "cmd_frf", "cmd_power", "cmd_reproduce", "cmd_calibrate", "cmd_road", "cmd_road_profile", "cmd_modes", "cmd_locus", "cmd_sweep", "cmd_report")
COMMANDS += ("cmd_validate_linear",)
COMMANDS += ("cmd_simulate",)
COMMANDS += ("cmd_export",)
COMMANDS += ("cmd_circuit",)


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line (``hiirs frf: error: ...``, exit code 2); ``-h`` shows the usage."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} -h)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="hiirs",
        description="Frequency-domain models of hydraulically interconnected regenerative suspensions.")
    parser.add_argument("--version", action="version", version=f"hiirs {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    parent = config_parent()
    runners = {}
    for modname in COMMANDS:
        mod = importlib.import_module(f"hiirs.cli.{modname}")
        mod.register(sub, parent)
        runners[mod.NAME] = mod.run
    parser.set_defaults(_runners=runners)
    return parser


def _file_backend() -> None:
    """Draw with Agg in the command-line process (figures go to files only).

    Left alone when ``MPLBACKEND`` names a backend, or when pyplot already has open
    figures in this process (``main`` called from an interactive session).
    """
    if os.environ.get("MPLBACKEND"):
        return
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None and pyplot.get_fignums():
        return
    import matplotlib

    matplotlib.use("Agg")


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code (0 ok, 1 analysis failure, 2 bad input).

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code.
    """
    _file_backend()
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    set_command(["hiirs", *argv])
    set_current(None)
    try:
        with handle_termination():
            check_inputs(args)
            return int(args._runners[args.command](args) or 0)
    except HiirsError as exc:
        sys.stderr.write(f"hiirs {args.command}: error: {_one_line(exc)}\n")
        return 2
    except MemoryError:
        sys.stderr.write(f"hiirs {args.command}: error: out of memory; ask for a smaller computation "
                         "(fewer points, designs or time steps) or lower --memory-limit\n")
        return 2
    except OSError as exc:
        if isinstance(exc, BrokenPipeError):  # output piped into a command that stopped reading
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 1
        where = f" {exc.filename!r}" if exc.filename else ""
        sys.stderr.write(f"hiirs {args.command}: error: cannot write or read{where}: {exc.strerror or exc}\n")
        return 2
    except KeyboardInterrupt as exc:
        code = exit_code(exc)
        sys.stderr.write(f"hiirs {args.command}: interrupted{_resume_hint(exc, argv)}\n")
        _STATE["interrupted"] = True
        return code
    finally:
        set_current(None)


#: whether the last run of :func:`main` was interrupted (read by :func:`entry`)
_STATE = {"interrupted": False}


def entry() -> None:
    """The ``hiirs`` console command: :func:`main`, then exit with its code.

    After an interrupt the process ends at once (``os._exit``, streams flushed): the
    shutdown hooks of a stopped worker pool would otherwise write tracebacks after the
    one line that was printed. Every output was already written atomically or not at all.
    """
    _STATE["interrupted"] = False
    code = main()
    if _STATE["interrupted"]:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def _resume_hint(exc: BaseException, argv: list[str]) -> str:
    """``; 3 finished chunks kept in X; resume with: hiirs sweep ... --resume`` for a sweep."""
    kept = getattr(exc, "kept", None)
    if kept is None:
        return ""
    n, parts = kept
    cmd = ["hiirs", *argv] + ([] if "--resume" in argv else ["--resume"])
    return f"; {n} finished chunk(s) kept in {parts}; resume with: {shlex.join(cmd)}"


if __name__ == "__main__":  # pragma: no cover
    entry()
