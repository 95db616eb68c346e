"""Entry point of the ``hiirs`` command.

Starting is cheap: the command table below names each command's module, and only the
module of the command being run is imported (with what it needs: numpy, pint, scipy,
matplotlib, the analyses). ``hiirs --help`` imports none of them; the other commands
appear in it as their one-line help. docs/startup.md has the measured import times.
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import shlex
import sys
from contextlib import contextmanager

from hiirs import __version__
from hiirs.errors import HiirsError

__all__ = ["main", "entry", "build_parser", "COMMANDS"]

#: every command, in the order of ``hiirs --help``: name -> (its module under hiirs.cli, one-line
#: help, equal to the module's HELP). Each module has NAME, HELP, register(sub, parent), run(args).
COMMANDS: dict[str, tuple[str, str]] = {
    "config": ("cmd_config", "show the effective configuration"),
    "frf": ("cmd_frf", "frequency response to every road input"),
    "power": ("cmd_power", "mean harvested power and where the vibration energy goes"),
    "reproduce": ("cmd_reproduce", "run every analysis of the paper and write the reproduction report"),
    "calibrate": ("cmd_calibrate", "fit unstated parameters to the paper's tables or to your own measurements"),
    "road": ("cmd_road", "RMS body accelerations, deflections and tyre loads on a random road"),
    "road-profile": ("cmd_road_profile", "synthesise a random two-track ISO 8608 road profile (CSV)"),
    "modes": ("cmd_modes", "natural frequencies, damping ratios and mode shapes with an argument-principle "
                           "certificate"),
    "locus": ("cmd_locus", "root locus: the certified modes tracked as one parameter varies"),
    "sweep": ("cmd_sweep", "evaluate many designs from a sweep specification (TOML) into a CSV"),
    "report": ("cmd_report", "design report of any configuration against its traditional car"),
    "validate-linear": ("cmd_validate_linear", "where the linear model holds: frequency model against the "
                                               "nonlinear time-domain simulation"),
    "simulate": ("cmd_simulate", "time-domain simulation: time series, PNG traces and a JSON summary"),
    "export": ("cmd_export", "export the linear model (state space) or the physical model (FMU) for other tools"),
    "circuit": ("cmd_circuit", "draw the configured hydraulic circuit (SVG or PNG)"),
    "optimise": ("cmd_optimise", "comfort–energy front of the circuit: NSGA-II on the statistical linearisation, "
                                 "verified by simulation"),
    "explore": ("cmd_explore", "interactive design explorer in the browser: controls, live plots, simulations"),
}


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line (``hiirs frf: error: ...``, exit code 2); ``-h`` shows the usage.

    A word that starts with ``-`` and a digit is a value (``--region -120,-0.05,1,160``,
    ``--sine 1 -0.01``): argparse takes only plain negative numbers so, and no option of
    hiirs looks like a number.
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?\d")

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} -h)\n")

    def parse_known_args(self, args=None, namespace=None):
        """As argparse's, recording in the result the innermost parser the words went through
        (``hiirs export statespace``'s, say): a command's parser returns before the parser that
        chose it, and argparse copies its result's names into its caller's."""
        parsed, extras = super().parse_known_args(args, namespace)
        if not hasattr(parsed, _INNERMOST):
            setattr(parsed, _INNERMOST, self)
        return parsed, extras

    def parse_args(self, args=None, namespace=None):
        """As argparse's, with words no option takes reported by the command they were given to
        (``hiirs frf: error: unrecognized arguments: --foo``, see ``hiirs frf -h``)."""
        parsed, extras = self.parse_known_args(args, namespace)
        innermost = vars(parsed).pop(_INNERMOST, self)
        if extras:
            innermost.error(f"unrecognized arguments: {' '.join(extras)}")
        return parsed


#: the name under which a parse records its innermost parser (removed before a command sees it)
_INNERMOST = "_hiirs_innermost_parser"


def chosen_command(argv: list[str]) -> str | None:
    """The command named on a command line: its first word that is not an option.

    The ``hiirs`` parser itself has no option that takes a value, so that word is the command.

    Parameters
    ----------
    argv : list of str

    Returns
    -------
    str or None
        None when no word is a command of :data:`COMMANDS`.
    """
    word = next((a for a in argv if not a.startswith("-")), None)
    return word if word in COMMANDS else None


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The ``hiirs`` parser, complete for the command ``argv`` names (every command without ``argv``).

    Parameters
    ----------
    argv : list of str, optional
        The command line; only its command's module is imported. The other commands are
        listed with their one-line help and take no options.

    Returns
    -------
    argparse.ArgumentParser
        Its defaults hold ``_runners``: command name -> ``run(args)`` of each complete command.
    """
    full = set(COMMANDS) if argv is None else {chosen_command(argv)} - {None}
    parser = _Parser(
        prog="hiirs",
        description="Frequency-domain models of hydraulically interconnected regenerative suspensions.")
    parser.add_argument("--version", action="version", version=f"hiirs {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    runners = {}
    if full:
        _import_pint_without_dask()
        from hiirs.cli.common import config_parent

        parent = config_parent()
    for name, (modname, text) in COMMANDS.items():
        if name in full:
            mod = importlib.import_module(f"hiirs.cli.{modname}")
            mod.register(sub, parent)
            runners[name] = mod.run
        else:
            sub.add_parser(name, help=text, description=text)
    parser.set_defaults(_runners=runners)
    return parser


def _import_pint_without_dask() -> None:
    """Import pint with dask and scipy hidden from it (unless pint is imported already).

    When they are installed pint imports ``dask.base`` at once, for quantities that wrap
    dask arrays, and scipy, for ``Quantity.to_preferred``; hiirs uses neither, and the
    two imports cost 0.3 to 0.5 s of every command's start. They are hidden only while
    pint's modules run (an imported one is left alone): a command imports them later.
    """
    if "pint" in sys.modules:
        return
    hidden = [name for name in ("dask", "scipy") if name not in sys.modules]
    for name in hidden:
        sys.modules[name] = None
    try:
        import pint  # noqa: F401
    except ImportError:  # pragma: no cover - the command reports a missing dependency itself
        pass
    finally:
        for name in hidden:
            if sys.modules.get(name, 0) is None:
                del sys.modules[name]


@contextmanager
def _file_backend():
    """Draw with Agg in the command-line process (figures go to files only).

    Left alone when ``MPLBACKEND`` names a backend, or when pyplot already has open
    figures in this process (``main`` called from an interactive session). When
    matplotlib is not imported yet, ``MPLBACKEND=Agg`` is set while the command runs
    (matplotlib reads it when a command imports it), so that starting imports no matplotlib.
    """
    if os.environ.get("MPLBACKEND"):
        yield
        return
    if "matplotlib" in sys.modules:
        pyplot = sys.modules.get("matplotlib.pyplot")
        if pyplot is None or not pyplot.get_fignums():
            sys.modules["matplotlib"].use("Agg")
        yield
        return
    os.environ["MPLBACKEND"] = "Agg"
    try:
        yield
    finally:
        os.environ.pop("MPLBACKEND", None)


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
    argv = list(sys.argv[1:] if argv is None else argv)
    with _file_backend():
        args = build_parser(argv).parse_args(argv)
        return _run(args, argv)


def _run(args: argparse.Namespace, argv: list[str]) -> int:
    """Run the parsed command; errors as one line on standard error (see :func:`main`)."""
    from hiirs.cli.common import check_inputs
    from hiirs.output.provenance import set_command, set_current
    from hiirs.output.signals import exit_code, handle_termination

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
    except ValueError as exc:
        if not _linear_algebra_failure(exc):
            raise
        sys.stderr.write(f"hiirs {args.command}: error: a linear solve of the analysis failed ({_one_line(exc)}): "
                         "a configuration value beyond the range where the model's arithmetic holds?\n")
        return 1
    except KeyboardInterrupt as exc:
        code = exit_code(exc)
        sys.stderr.write(f"hiirs {args.command}: interrupted{_resume_hint(exc, argv)}\n")
        _STATE["interrupted"] = True
        return code
    finally:
        set_current(None)


def _linear_algebra_failure(exc: BaseException) -> bool:
    """Whether ``exc`` is numpy's ``LinAlgError`` (a singular matrix, an SVD that did not converge),
    without importing numpy here: a command that never imported it cannot have raised it."""
    linalg = sys.modules.get("numpy.linalg")
    return linalg is not None and isinstance(exc, linalg.LinAlgError)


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
