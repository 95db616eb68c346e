"""hiirs.cli.common.import_meanwhile: a module imported in a thread while the command computes."""

from __future__ import annotations

import importlib
import sys

import pytest

from hiirs.cli.common import import_meanwhile


def _module(tmp_path, monkeypatch, name: str, body: str) -> None:
    (tmp_path / f"{name}.py").write_text(body, "utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, name, raising=False)


def test_the_module_is_imported_once_by_the_thread(tmp_path, monkeypatch):
    _module(tmp_path, monkeypatch, "hiirs_meanwhile_ok",
            "import builtins\nbuiltins.hiirs_meanwhile_runs += 1\n")   # counts its executions
    import builtins

    monkeypatch.setattr(builtins, "hiirs_meanwhile_runs", 0, raising=False)
    thread = import_meanwhile("hiirs_meanwhile_ok")
    thread.join()
    assert not thread.is_alive() and thread.daemon
    assert "hiirs_meanwhile_ok" in sys.modules
    assert importlib.import_module("hiirs_meanwhile_ok") is sys.modules["hiirs_meanwhile_ok"]
    assert builtins.hiirs_meanwhile_runs == 1       # the command's import took the thread's module


def test_a_failed_import_fails_again_where_the_command_imports(tmp_path, monkeypatch):
    _module(tmp_path, monkeypatch, "hiirs_meanwhile_bad", "raise RuntimeError('no plotting here')\n")
    import_meanwhile("hiirs_meanwhile_bad").join()   # swallowed in the thread
    assert "hiirs_meanwhile_bad" not in sys.modules
    with pytest.raises(RuntimeError, match="no plotting here"):
        importlib.import_module("hiirs_meanwhile_bad")


def test_the_compiled_step_loop_releases_the_interpreter():
    """What lets the import run beside the integration: the loop is compiled ``nogil``."""
    pytest.importorskip("numba")
    from hiirs.numerics.ode.compiled_loop import advance

    assert advance.targetoptions.get("nogil") is True
