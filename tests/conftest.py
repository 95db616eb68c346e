"""Shared pytest configuration: Hypothesis profiles, the test tiers, shared expensive runs.

Tiers (markers declared in ``pyproject.toml``):

* unit: everything not marked below; ``pytest -m "not slow and not e2e"`` runs it alone.
* ``slow``: independent slow references (ball arithmetic, reference loops, simulations
  compared with the frequency model, calibration fits), by file in :data:`TIERS` or
  ``@pytest.mark.slow``.
* ``e2e``: whole command runs (``reproduce``, ``report``, ``simulate``, ``sweep``,
  ``validate-linear``, ``calibrate``) and subprocesses, by file in :data:`TIERS`.

``make test`` (and CI) runs all three, on two processes (pytest-xdist, ``--dist loadgroup``:
a file's tests go to one worker, and the tests sharing one reproduce run too, so each
shared run still runs once; with ``--no-loadscope-reorder`` the groups go out in the order
of :func:`_rank`, the long ones first).
"""

from __future__ import annotations

import gc
import os

# One BLAS thread per test process: the suite runs on as many processes as there are cores
# (``make test``), and BLAS threads spinning beside another process's make a dense solve
# twenty times slower. Set before numpy is imported; subprocesses inherit it.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
import subprocess
import sys
import tracemalloc
from pathlib import Path

import pytest
from hypothesis import settings

# No profile has a deadline: a test's outcome must not depend on how busy the machine is.
# "default" is Hypothesis' own profile (``--hypothesis-profile=default``), redefined here.
settings.register_profile("default", settings.get_profile("default"), deadline=None)
settings.register_profile("ci", deadline=None, derandomize=True, max_examples=200)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci")

#: Tier of each test file that is not a unit-test file (files absent here are unit tests).
TIERS = {
    # slow references
    "test_rigorous.py": "slow",            # ball-arithmetic proof of the preset's eigenvalues
    "test_timedomain_h1.py": "slow",       # long simulations estimated against the FRF
    "test_modal_sweep.py": "slow",         # every design against its own certified analysis
    "test_timedomain_physical.py": "slow",  # the physical rectifier simulated to steady state
    "test_timedomain.py": "slow",          # simulations against the spectral RMS, tolerance convergence
    "test_timedomain_simulate.py": "slow",  # the linear limit against the frequency model
    "test_timedomain_energy.py": "slow",   # energy balances of whole simulations
    "test_calibration.py": "slow",         # fits that recover known parameters
    "test_compiled_engine.py": "slow",     # the compiled engine against the numpy path
    "test_validate_linear_compiled.py": "slow",  # validate-linear on the compiled engine against the numpy path
    "test_full_car_physical.py": "slow",   # the physical full car: operating point, compiled run, power
    "test_presets_2s.py": "slow",          # every preset's fixed 2 s run against its stored results
    "test_export_fmu_simulate.py": "slow",  # the FMU simulated by fmpy against hiirs simulate
    "test_levers_simulation.py": "slow",   # the physical circuit simulated with each lever against harshness
    "test_surrogate.py": "slow",           # the statistical linearisation against the simulation ensemble
    # end to end: whole command runs and subprocesses
    "test_reproduce.py": "e2e",
    "test_regression.py": "e2e",
    "test_schemas.py": "e2e",
    "test_provenance.py": "e2e",
    "test_design_report.py": "e2e",
    "test_statlin_report_sweep.py": "e2e",
    "test_validate_linear.py": "e2e",
    "test_calibration_global.py": "e2e",
    "test_cli_simulate.py": "e2e",
    "test_cli_road.py": "e2e",             # runs a sweep
    "test_cli_core.py": "e2e",             # runs the console script
    "test_sweep_cli.py": "e2e",
    "test_sweep_runner.py": "e2e",
    "test_sweep_safety.py": "e2e",
    "test_repr.py": "e2e",                 # runs sweeps for the result views
    "test_interrupts.py": "e2e",
    "test_optimise.py": "e2e",             # a small search and its verifying simulations
    "test_import_backend.py": "e2e",
    "test_layouts.py": "e2e",              # runs the quickstart example
    "test_hostile_inputs.py": "e2e",       # bad command lines, FIFOs, report folders
    "test_schemas_timedomain.py": "e2e",   # simulate and validate-linear outputs
    "test_export_statespace.py": "e2e",    # hiirs export statespace
    "test_export_fmu.py": "e2e",           # hiirs export fmu: gcc builds, fmpy loads
    "test_circuit.py": "e2e",              # hiirs circuit on every preset
    "test_cli_property_long.py": "e2e",    # random bad inputs to the long commands
    "test_cli_startup.py": "e2e",          # what each command's start imports, in subprocesses
    "test_explore_browser.py": "e2e",      # hiirs explore served and driven in a headless Chromium
    "test_cli_simulate_ensemble.py": "e2e",  # hiirs simulate --start and --seeds
    "test_sweep_campaign.py": "e2e",       # simulation campaigns on every back end
    "test_validate_linear_error.py": "e2e",  # validate-linear's statistical error
}
TIER_MARKS = ("slow", "e2e")
#: Session fixtures that run a whole command once for the tests that share it -> their group.
SHARED_RUNS = {"reproduced_report": "reproduce", "second_reproduced_report": "reproduce",
               "_reproduce_runs": "reproduce", "roll_plane_report": "roll_plane_report"}
TESTS = Path(__file__).resolve().parent


def pytest_configure(config):
    """With several workers (``make test``), compile the numba engine once before they start.

    On an empty numba cache (a fresh clone) the first compiled run of each worker would
    compile the same engine at the same time (about a minute each); one short
    ``hiirs simulate`` here fills the cache for all of them (``make test`` has done it already,
    as a build step, by the same check). Nothing is done on a worker, in
    a single process, without numba or with the cache already filled; a failure here is
    left to the tests that run the engine to report.
    """
    workers = config.getoption("numprocesses", None)      # pytest-xdist's -n: a number, "auto" or None
    if hasattr(config, "workerinput") or not workers or workers == 1:
        return
    import importlib.util
    import tempfile

    from hiirs.numerics.kernel_cache import engine_ready
    from hiirs.numerics.ode.methods import COMPILED_METHOD

    if importlib.util.find_spec("numba") is None or engine_ready():
        return
    sys.stderr.write(f"compiling the {COMPILED_METHOD} engine once before the workers start "
                     "(an empty numba cache: about a minute)\n")
    with tempfile.TemporaryDirectory(prefix="hiirs-compile-") as out:
        try:
            subprocess.run([sys.executable, "-m", "hiirs.cli.main", "simulate", "--config", "physical_hiirs",
                            "--road-class", "C", "--duration", "0.05", "--method", COMPILED_METHOD,
                            "--no-progress", "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           timeout=HANG, check=False)
        except subprocess.TimeoutExpired:
            pass


def pytest_collection_modifyitems(config, items):
    stale = sorted(name for name in TIERS if not (TESTS / name).is_file())
    if stale:
        raise pytest.UsageError(f"tests/conftest.py TIERS names files that do not exist: {stale}")
    unknown = sorted(set(TIERS.values()) - set(TIER_MARKS))
    if unknown:
        raise pytest.UsageError(f"tests/conftest.py TIERS uses tiers without a marker: {unknown}")
    for item in items:
        # with pytest-xdist (``make test``, ``--dist loadgroup``) a file's tests go to one
        # worker (its module fixtures run once), and so do all the tests of one shared run
        shared = sorted({SHARED_RUNS[f] for f in getattr(item, "fixturenames", ()) if f in SHARED_RUNS})
        item.add_marker(pytest.mark.xdist_group(shared[0] if shared else item.path.name))
        tier = TIERS.get(item.path.name)
        if tier is not None and item.get_closest_marker(tier) is None:
            item.add_marker(getattr(pytest.mark, tier))
        fn = getattr(item, "obj", None)
        if getattr(fn, "is_hypothesis_test", False):
            used = getattr(fn, "_hypothesis_internal_use_settings", None)
            if used is not None and used.deadline is not None:
                raise pytest.UsageError(f"{item.nodeid}: a Hypothesis deadline ({used.deadline}) makes the "
                                        "outcome depend on the machine's load; use deadline=None")
    # the long groups first (the shared runs, then the slow and end-to-end files), so that the
    # workers end on the many short unit tests together instead of one waiting for the other
    # to finish a long file; the order within a file, and among files of one rank, is kept
    items.sort(key=_rank)


def pytest_collection_finish(session):
    """Move what collection made (every module, the tests' parameters) out of the collector's reach.

    The objects alive after collection stay for the session; without this, each full
    collection (the automatic ones, and a test's ``gc.collect()``) walks all of them again.
    Objects made later are collected as usual, the youngest generation every 20 000
    allocations instead of 700 (the figures' many short-lived objects: 6-8 % less CPU on
    the command-line and sweep tests).
    """
    gc.collect()
    gc.freeze()
    gc.set_threshold(20_000, 20, 50)


def _rank(item) -> int:
    if any(f in SHARED_RUNS for f in getattr(item, "fixturenames", ())):
        return 0
    return {"slow": 1, "e2e": 2}.get(TIERS.get(item.path.name, ""), 3)


REPRODUCE = ("reproduce", "--quiet")     # beside --out DIR
HANG = 900.0                             # seconds: only against a hung run, never a verdict


@pytest.fixture(scope="session")
def _reproduce_runs(request, tmp_path_factory):
    """The plain reproduce run in this process and, if a collected test asks for it, a second
    run of the same command in a separate process, started first so that it runs alongside."""
    from hiirs.cli.main import main

    second = None
    if any("second_reproduced_report" in getattr(item, "fixturenames", ()) for item in request.session.items):
        folder = tmp_path_factory.mktemp("reproduce_second")
        log = tmp_path_factory.mktemp("reproduce_second_log") / "output.txt"
        with open(log, "w") as fh:
            proc = subprocess.Popen([sys.executable, "-m", "hiirs.cli.main", REPRODUCE[0], "--out", str(folder),
                                     *REPRODUCE[1:]], stdout=fh, stderr=subprocess.STDOUT,
                                    env=dict(os.environ, PYTHONWARNINGS="error"))
        second = (proc, folder, log)
    try:
        out = tmp_path_factory.mktemp("reproduce")
        assert main([REPRODUCE[0], "--out", str(out), *REPRODUCE[1:]]) == 0
        yield out, second
    finally:
        if second is not None and second[0].poll() is None:
            second[0].kill()
            second[0].wait()


@pytest.fixture(scope="session")
def reproduced_report(_reproduce_runs):
    """The folder of one plain ``hiirs reproduce --out DIR --quiet`` run, shared by the session.

    Read-only for the tests: at the end of the session every file must still be there,
    unchanged, and no file added.
    """
    out = _reproduce_runs[0]
    before = _snapshot(out)
    yield out
    assert _snapshot(out) == before, "a test changed the shared reproduction report"


@pytest.fixture(scope="session")
def second_reproduced_report(_reproduce_runs):
    """The folder of a second ``hiirs reproduce --out DIR --quiet``, run in a separate process
    (the console command's way) alongside the first; for the determinism check."""
    proc, folder, log = _reproduce_runs[1]
    code = proc.wait(timeout=HANG)
    assert code == 0, log.read_text()
    return folder


#: The one ``hiirs report`` command line that several test files check (beside ``--out``).
ROLL_PLANE_REPORT = ("report", "--config", "roll_plane_his", "--quiet", "--road-class", "C", "--speed", "72")


@pytest.fixture(scope="session")
def roll_plane_report(tmp_path_factory):
    """The folder of one ``hiirs report`` run (:data:`ROLL_PLANE_REPORT`), shared read-only by the session."""
    from hiirs.cli.main import main

    out = tmp_path_factory.mktemp("roll_plane_report")
    assert main([*ROLL_PLANE_REPORT, "--out", str(out)]) == 0
    before = _snapshot(out)
    yield out
    assert _snapshot(out) == before, "a test changed the shared design report"


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture
def peak_allocation():
    """``measure(fn, *args)`` returns ``(fn(*args), peak bytes of traced allocations during the call)``.

    A measure of work that does not depend on the machine's load (numpy's arrays are traced).
    """
    def measure(fn, *args, **kwargs):
        started = not tracemalloc.is_tracing()      # already tracing under python -X tracemalloc
        if started:
            tracemalloc.start()
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        try:
            return fn(*args, **kwargs), tracemalloc.get_traced_memory()[1] - base
        finally:
            if started:
                tracemalloc.stop()
    return measure
