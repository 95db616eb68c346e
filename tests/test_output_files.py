"""The output layer: atomic replacement of regular files only, the umask, '-', clear errors."""

from __future__ import annotations

import contextlib
import errno
import os
import stat

import pytest

from hiirs.cli.main import main
from hiirs.output import OutputPathError, atomic_open, atomic_write_text, check_output_path, remove_stale
from hiirs.output import files as files_mod

FRF = ["frf", "--points", "5", "--outputs", "y_b"]


def _one_line_error(err: str, *needles: str) -> None:
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for n in needles:
        assert n in err, (n, err)


def test_fifo_is_refused_not_replaced(tmp_path, capsys):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    assert main([*FRF, "--out", str(fifo)]) == 2
    _one_line_error(capsys.readouterr().err, "--out", "FIFO")
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


def test_device_is_refused(tmp_path, monkeypatch):
    """A character device (simulated by the stat of a temporary file, never a real device)."""
    target = tmp_path / "dev"
    target.write_text("x")
    real = os.stat

    class Fake:
        st_mode = stat.S_IFCHR | 0o666

    monkeypatch.setattr(files_mod.os, "stat", lambda p, *a, **k: Fake() if str(p) == str(target) else real(p))
    with pytest.raises(OutputPathError, match="character device"):
        check_output_path(target)


def test_folder_is_refused(tmp_path):
    with pytest.raises(OutputPathError, match="folder"):
        atomic_write_text(tmp_path, "x")


def test_symlink_is_written_through(tmp_path, capsys):
    real = tmp_path / "real.csv"
    real.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    assert main([*FRF, "--out", str(link)]) == 0
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert "y_b/left_abs [m/m]" in real.read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.csv", "real.csv"]


def test_new_file_mode_follows_umask(tmp_path):
    old = os.umask(0o022)
    try:
        atomic_write_text(tmp_path / "a.txt", "x")
        os.umask(0o077)
        atomic_write_text(tmp_path / "b.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "a.txt").st_mode) == 0o644
    assert stat.S_IMODE(os.stat(tmp_path / "b.txt").st_mode) == 0o600


def test_replaced_file_keeps_its_mode(tmp_path):
    p = tmp_path / "a.txt"
    p.write_text("old")
    p.chmod(0o640)
    atomic_write_text(p, "new")
    assert stat.S_IMODE(os.stat(p).st_mode) == 0o640 and p.read_text() == "new"


def test_dash_is_standard_output(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main([*FRF, "--out", "-"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# schema_version") and "f_hz [Hz]" in out
    assert list(tmp_path.iterdir()) == []


def test_png_dash_is_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main([*FRF, "--out", "x.csv", "--png", "-"]) == 2
    _one_line_error(capsys.readouterr().err, "--png")
    assert list(tmp_path.iterdir()) == []


def test_parent_is_a_file(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    assert main([*FRF, "--out", str(tmp_path / "afile" / "x.csv")]) == 2
    err = capsys.readouterr().err
    _one_line_error(err, "--out", "is a file")
    assert "File exists" not in err


def test_failing_write_names_the_file_not_the_temporary(tmp_path, monkeypatch):
    def fail(src, dst):
        raise OSError(errno.ENOSPC, "No space left on device", src, None, dst)

    monkeypatch.setattr(files_mod.os, "replace", fail)
    target = tmp_path / "out.csv"
    with pytest.raises(OSError) as exc:
        with atomic_open(target) as f:
            f.write("x")
    assert exc.value.filename == str(target) and ".tmp" not in str(exc.value)
    assert list(tmp_path.iterdir()) == []


def test_output_checked_before_computing(tmp_path, capsys, monkeypatch):
    import hiirs.cli.cmd_frf as cmd

    monkeypatch.setattr(cmd, "frequency_response", lambda *a: pytest.fail("computed before the check"))
    os.mkfifo(tmp_path / "p.png")
    assert main([*FRF, "--out", str(tmp_path / "x.csv"), "--png", str(tmp_path / "p.png")]) == 2
    assert not (tmp_path / "x.csv").exists()


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize("where", ["mkstemp", "fdopen"])
@pytest.mark.parametrize("receiver", ["process", "another thread"])
@pytest.mark.parametrize("disposition", ["python", "ignored"])
def test_an_interrupt_while_the_temporary_file_is_made_leaves_nothing(tmp_path, monkeypatch, where, receiver,
                                                                      disposition):
    """A SIGINT that arrives just as ``mkstemp`` has made the file (before its name is bound) or
    ``os.fdopen`` the file object (before the ``with`` block owns it) is held until the block
    owns the file: it is raised there, the temporary file is removed, and no file object is left
    to be collected with a ResourceWarning. Also when another thread of the process receives
    it (a pool's manager thread: Python still acts on it in the main thread).

    The handler is set here, whatever the process inherited: one started in the background by
    a non-interactive shell begins with SIGINT ignored. An ignored SIGINT stays ignored: the
    held one is dropped and the file is written."""
    import gc
    import signal
    import threading

    import select

    module = files_mod.tempfile if where == "mkstemp" else files_mod.os
    real = getattr(module, where)
    stop = threading.Event()
    other = threading.Thread(target=stop.wait, daemon=True)
    other.start()
    # The signal reaches the process when its receiving thread next runs (later on a loaded
    # machine); Python's C-level handler, in that thread, writes to the wakeup fd, so waiting for
    # that byte makes the signal arrive here, inside mkstemp / fdopen, every time.
    woken, wake = os.pipe()
    os.set_blocking(wake, False)

    def interrupted(*args, **kwargs):
        out = real(*args, **kwargs)
        if receiver == "process":
            os.kill(os.getpid(), signal.SIGINT)   # handled at the next bytecode unless held
        else:
            signal.pthread_kill(other.ident, signal.SIGINT)
        assert select.select([woken], [], [], 120.0)[0], "the signal never arrived"   # a hang guard only
        os.read(woken, 64)
        return out

    monkeypatch.setattr(module, where, interrupted)
    (tmp_path / "old.txt").write_text("old", "utf-8")
    handler = signal.signal(signal.SIGINT, signal.default_int_handler if disposition == "python"
                            else signal.SIG_IGN)
    previous = signal.set_wakeup_fd(wake, warn_on_full_buffer=False)
    try:
        with pytest.raises(KeyboardInterrupt) if disposition == "python" else contextlib.nullcontext():
            with atomic_open(tmp_path / "old.txt") as f:
                f.write("new")
    finally:
        signal.set_wakeup_fd(previous)
        signal.signal(signal.SIGINT, handler)
        os.close(woken)
        os.close(wake)
        stop.set()
        other.join()
    monkeypatch.undo()
    gc.collect()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.txt"]
    assert (tmp_path / "old.txt").read_text("utf-8") == ("old" if disposition == "python" else "new")


def test_remove_stale_removes_only_the_owned_regular_files_not_written(tmp_path):
    owned = ("a.json", "b.png", "c.png", "d.png", "e.png")
    for name in ("a.json", "b.png", "mine.txt"):
        (tmp_path / name).write_text("x")
    (tmp_path / "c.png").mkdir()                                # not a regular file
    (tmp_path / "kept.png").write_text("y")
    (tmp_path / "d.png").symlink_to(tmp_path / "kept.png")      # a link: left, and its target
    removed = remove_stale(tmp_path, owned, ["a.json"])
    assert removed == [str(tmp_path / "b.png")]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json", "c.png", "d.png", "kept.png", "mine.txt"]
    assert (tmp_path / "kept.png").read_text() == "y"
    assert remove_stale(tmp_path, owned, ["a.json"]) == []     # nothing more on a second call


def test_a_report_folder_that_cannot_be_created_is_named_as_given(tmp_path, monkeypatch):
    """The error named the hidden temporary folder beside the target (``'/proc/.r._3er_4ls.tmp'``)."""
    from hiirs.output import folders

    def no_space(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(folders.tempfile, "mkdtemp", no_space)
    target = tmp_path / "report"
    with pytest.raises(OutputPathError) as exc:
        with folders.atomic_folder(target):
            pass
    assert exc.value.key == "--out" and exc.value.value == str(target)
    assert "No space left on device" in str(exc.value) and ".tmp" not in str(exc.value)
    assert list(tmp_path.iterdir()) == []


def test_a_folder_the_file_system_refuses_is_refused_before_computing(tmp_path, capsys, monkeypatch):
    """``os.access`` answers from the permission bits: for root it says yes where the file system
    refuses (``/proc``, a security module's label on a container volume). The check makes an empty
    folder there and removes it, so the refusal comes before the computation, not at its end."""
    def refuse(*args, **kwargs):
        raise PermissionError(errno.EACCES, "Permission denied")

    monkeypatch.setattr(files_mod.tempfile, "mkdtemp", refuse)
    with pytest.raises(OutputPathError) as exc:
        check_output_path(tmp_path / "new" / "x.csv", "--out")
    assert exc.value.key == "--out"
    assert f"nothing can be made in {str(tmp_path)!r}: Permission denied" in str(exc.value)
    monkeypatch.undo()
    assert check_output_path(tmp_path / "x.csv", "--out") == tmp_path / "x.csv"
    assert list(tmp_path.iterdir()) == []                     # the probe is gone


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs /proc")
@pytest.mark.parametrize("command", [["simulate", "--config", "physical_hiirs", "--road-class", "C", "--duration", "1"],
                                     ["report", "--quiet"]])
def test_an_output_folder_in_proc_is_named_and_nothing_runs(command, capsys, monkeypatch):
    """``--out /proc/hiirs-out``: refused by the folder the user named, before anything runs (as
    root the permission check passed, and ``hiirs simulate`` failed on ``summary.json`` at the end)."""
    import hiirs.report.runner as runner
    import hiirs.simulation.simulate as simulation

    def never(*args, **kwargs):
        raise AssertionError("the computation started")

    monkeypatch.setattr(simulation, "simulate", never)
    monkeypatch.setattr(runner, "write_report", never)
    assert main([*command, "--out", "/proc/hiirs-out"]) == 2
    err = capsys.readouterr().err
    _one_line_error(err, f"hiirs {command[0]}: error: --out: got '/proc/hiirs-out', expected a path in a writable folder")


def test_an_output_folder_is_probed_once_not_once_per_file(tmp_path, monkeypatch):
    """check_output_folder probes the folder with its first file; its other files need no probe each."""
    from hiirs.output.folders import check_output_folder

    for name in ("a.csv", "b.png", "c.json", "results.json"):
        (tmp_path / name).write_text("x")
    made, real = [], files_mod.tempfile.mkdtemp
    monkeypatch.setattr(files_mod.tempfile, "mkdtemp", lambda *a, **k: made.append(k.get("dir")) or real(*a, **k))
    assert check_output_folder(tmp_path, "--out") == tmp_path
    assert made == [tmp_path]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.png", "c.json", "results.json"]
