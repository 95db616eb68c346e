"""``hiirs simulate``: short runs of every input, the files it writes, bad input, interrupts."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

from hiirs.cli.main import main
from hiirs.config import build_system, load_config
from hiirs.output.provenance import split_column
from hiirs.system.response import frequency_response
from hiirs.analysis.time_summary import band_rms

FIGURES = ("acceleration.png", "pressure.png", "motor_speed.png", "electrical_power.png")


def _run(argv, capsys):
    code = main(["simulate", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def _csv(path):
    lines = [ln for ln in path.read_text("utf-8").splitlines() if not ln.startswith("#")]
    names = [split_column(h) for h in lines[0].split(",")]
    data = np.loadtxt(lines[1:], delimiter=",")
    return {n: (u, data[:, k]) for k, (n, u) in enumerate(names)}


@pytest.fixture(scope="module")
def paper():
    return build_system(load_config(None, ()))


def test_road_run_writes_every_file_with_provenance(tmp_path, capsys, paper):
    out = tmp_path / "run"
    code, stdout, err = _run(["--road-class", "C", "--speed", "72", "--duration", "1", "--seed", "4", "--linear",
                              "--no-progress", "--out", str(out)], capsys)
    assert code == 0, err
    assert err == "" and "wrote 8 files" in stdout
    assert sorted(p.name for p in out.iterdir()) == sorted(("summary.json", "timing.json", "timeseries.csv",
                                                            "timeseries.parquet")
                                                           + FIGURES)
    doc = json.loads((out / "summary.json").read_text("utf-8"))
    assert doc["provenance"]["command"][:2] == ["hiirs", "simulate"] and doc["run"]["laws"] == "linear"
    assert doc["run"]["input"] == {"kind": "road", "road_class": "C", "speed_m_s": 20.0, "seed": 4,
                                   "band_hz": [0.5, 50.0], "coherence": "isotropic"}
    assert doc["window_s"] == pytest.approx([0.2, 1.0], rel=1e-12, abs=0)
    assert doc["units"]["heave_acc_rms_wk"] == "m/s^2" and doc["cavitation_time_s"] is None
    assert doc["energy"]["relative_residual"] < 1e-3 and doc["energy"]["road_work_j"] > 0
    assert doc["run"]["operating_point"] is None
    # the summary is the time series' statistics (catalogue names in both)
    cols = _csv(out / "timeseries.csv")
    t = cols["t"][1]
    keep = t >= 0.2 - 1e-12
    assert cols["heave_acc"][0] == "m/s^2" and cols["roll_acc"][0] == "rad/s^2"
    for name, w in (("heave_acc", "Wk"), ("roll_acc", "We")):
        x = cols[name][1][keep]
        np.testing.assert_allclose(doc["values"][f"{name}_rms"], band_rms(x, 1e-3, (0.5, 50.0)), rtol=1e-8, atol=0)
        np.testing.assert_allclose(doc["values"][f"{name}_rms_{w.lower()}"], band_rms(x, 1e-3, (0.5, 50.0), w),
                                   rtol=1e-8, atol=0)
    power = sum(cols[f"electrical_power[{m}]"][1][keep].mean() for m in doc["harvested_power_by_motor_w"])
    np.testing.assert_allclose(doc["values"]["harvested_power"], power, rtol=1e-8, atol=0)
    node = paper.network.ports[0]
    np.testing.assert_allclose(doc["mean_pressure"][f"pressure[{node}]"], cols[f"pressure[{node}]"][1][keep].mean(),
                               rtol=1e-8, atol=1e-6)
    for name in FIGURES:
        data = (out / name).read_bytes()
        assert data.startswith(b"\x89PNG") and b"hiirs-provenance" in data
    pq = pytest.importorskip("pyarrow.parquet")
    table = pq.read_table(out / "timeseries.parquet")
    meta = table.schema.metadata
    assert json.loads(meta[b"hiirs-units"])["heave_acc"] == "m/s^2" and b"hiirs-provenance" in meta
    np.testing.assert_allclose(table.column("heave_acc").to_numpy(), cols["heave_acc"][1], rtol=1e-11, atol=1e-12)


def test_sine_in_phase_is_the_frequency_response_and_anti_phase_is_pure_roll(tmp_path, capsys, paper):
    f, a = 2.0, 0.005
    code, _, err = _run(["--sine", f"{f} Hz", f"{1e3 * a} mm", "--duration", "8", "--discard", "4", "--linear",
                         "--out", str(tmp_path / "in")], capsys)
    assert code == 0, err
    s = 2j * math.pi * f
    fr = frequency_response(paper, np.array([s]))
    h = fr.displacement[0, paper.mechanics.role_index("heave"), :].sum() * s ** 2
    doc = json.loads((tmp_path / "in" / "summary.json").read_text("utf-8"))
    # the simulation has the chamber compliance the frequency model lacks (docs/time-domain.md, 0.3 %)
    np.testing.assert_allclose(doc["values"]["heave_acc_rms"], abs(h) * a / math.sqrt(2), rtol=1e-2, atol=0)
    assert doc["run"]["input"]["phases_rad"] == {w: 0.0 for w in paper.mechanics.road_names}
    code, _, err = _run(["--sine", "1.5", "0.01", "--phase", "anti", "--duration", "1", "--linear",
                         "--out", str(tmp_path / "anti")], capsys)
    assert code == 0, err
    v = json.loads((tmp_path / "anti" / "summary.json").read_text("utf-8"))["values"]
    assert v["roll_acc_rms"] > 0.1 and v["heave_acc_rms"] < 1e-9 * v["roll_acc_rms"]


def test_bump_and_csv_inputs(tmp_path, capsys, paper):
    code, _, err = _run(["--bump", "5 cm", "0.5 m", "--speed", "36", "--linear", "--out", str(tmp_path / "bump")],
                        capsys)
    assert code == 0, err
    doc = json.loads((tmp_path / "bump" / "summary.json").read_text("utf-8"))
    end = doc["run"]["input"]["start_s"] + 0.5 / 10.0
    np.testing.assert_allclose(doc["run"]["duration_s"], end + 3.0, rtol=0, atol=1e-3)
    road = _csv(tmp_path / "bump" / "timeseries.csv")[f"road[{paper.mechanics.road_names[0]}]"][1]
    np.testing.assert_allclose(road.max(), 0.05, rtol=1e-6, atol=0)
    # the integrator does not step over the bump (it starts at rest), and nothing is discarded
    assert doc["window_s"][0] == 0.0 and doc["values"]["heave_acc_rms"] > 0.5
    assert doc["values"]["roll_acc_rms"] < 1e-9 * doc["values"]["heave_acc_rms"]
    t = np.linspace(0.0, 1.0, 101)
    w0, w1 = paper.mechanics.road_names
    rows = "\n".join(f"{x:.6f},{0.01 * math.sin(2 * math.pi * x):.9f},{0.0:.1f}" for x in t)
    (tmp_path / "w.csv").write_text(f"t [s],{w0} [m],{w1} [m]\n{rows}\n", "utf-8")
    code, _, err = _run(["--csv", str(tmp_path / "w.csv"), "--linear", "--out", str(tmp_path / "csv")], capsys)
    assert code == 0, err
    doc = json.loads((tmp_path / "csv" / "summary.json").read_text("utf-8"))
    assert doc["run"]["input"]["kind"] == "csv" and doc["run"]["duration_s"] == pytest.approx(1.0, rel=0, abs=1e-12)
    assert doc["values"]["roll_acc_rms"] > 0


def test_nonlinear_run_reports_absolute_pressures_and_cavitation(tmp_path, capsys):
    code, _, err = _run(["--sine", "1.5", "0.005", "--duration", "0.5", "--charge-pressure", "1.77 MPa",
                         "--set", "components.la.mean_pressure=1.77 MPa", "--vapour-pressure", "2 MPa",
                         "--out", str(tmp_path / "nl")], capsys)
    assert code == 0, err
    doc = json.loads((tmp_path / "nl" / "summary.json").read_text("utf-8"))
    assert doc["pressures"] == "absolute" and doc["run"]["charge_pressure_pa"] == 1.77e6
    # every node starts at 1.77 MPa, below the (deliberately high) 2 MPa "vapour pressure"
    assert doc["vapour_pressure_pa"] == 2e6 and doc["cavitation_time_s"] > 0.3
    assert all(abs(v - 1.77e6) < 0.5e6 for v in doc["mean_pressure"].values())


def test_physical_rectifier_from_its_operating_point(tmp_path, capsys):
    code, _, err = _run(["--config", "physical_hiirs", "--sine", "1.5", "0.01", "--duration", "0.6",
                         "--out", str(tmp_path / "ph")], capsys)
    assert code == 0, err
    doc = json.loads((tmp_path / "ph" / "summary.json").read_text("utf-8"))
    op = doc["run"]["operating_point"]
    assert doc["run"]["charge_pressure_pa"] == op["charge_pressure_pa"] == 1.77e6      # the preset's accumulators
    assert op["refinement"]["residual_per_s"] < 1e-6
    system = build_system(load_config("physical_hiirs", ()))
    valves = {b.name for b in system.network.branches if type(b.element).TYPE.name == "check_valve"}
    assert len(valves) == 8 and set(doc["valve_switches"]) == valves and sum(doc["valve_switches"].values()) > 0
    assert doc["cavitation_time_s"] == 0.0 and doc["pressures"] == "absolute"
    energy = doc["energy"]
    assert energy["window_s"] == pytest.approx(doc["window_s"], rel=1e-12, abs=0)
    assert energy["road_work_j"] > 0 and energy["relative_residual"] < 1e-3


def test_progress_bar_on_stderr(tmp_path, capsys):
    code, _, err = _run(["--sine", "1", "0.01", "--duration", "0.2", "--linear", "--progress",
                         "--out", str(tmp_path / "p")], capsys)
    assert code == 0
    # standard error is no terminal here: plain lines (the first at once, the last at the end)
    assert err.startswith("simulate [") and "0.20/0.20 s 100.0%" in err and "\r" not in err
    assert err.endswith("\n")


@pytest.mark.parametrize("argv, message", [
    (["--road-class", "C", "--duration", "1"], "--charge-pressure: got None"),
    (["--road-class", "C", "--duration", "1.0005", "--linear"], "--duration"),
    (["--road-class", "C", "--duration", "0.01", "--linear"], "--duration: got 0.01, expected a record whose harmonics"),
    (["--config", "physical_hiirs", "--road-class", "C", "--charge-pressure", "1e300"],
     "--charge-pressure: got '1e300', expected an absolute pressure with 0 < value <= 1e+08 Pa"),
    (["--sine", "-1", "0.01", "--linear"], "--sine"),
    (["--sine", "1", "2 kg", "--linear"], "--sine"),
    (["--bump", "0.05", "0", "--linear"], "--bump"),
    (["--bump", "0.05", "1e-300", "--linear"], "--bump: got '1e-300', expected a bump length with 0.001 < value"),
    (["--sine", "1", "0.01", "--linear", "--charge-pressure", "1 MPa"], "--charge-pressure"),
    (["--sine", "1", "0.01", "--linear", "--speed", "fast"], "--speed"),
    (["--sine", "1", "0.01", "--linear", "--duration", "1", "--discard", "5"], "--discard"),
    (["--sine", "1", "0.01", "--linear", "--rtol", "0"], "--rtol"),
    (["--sine", "1", "0.01", "--linear", "--rtol", "2"], "--rtol"),
    (["--road-class", "C", "--linear", "--seeds", "100000000"], "--seeds: got 100000000, expected fewer seeds"),
    (["--sine", "1", "0.01", "--linear", "--duration", "1e4", "--max-output", "0.001"], "--max-output"),
    (["--csv", "does-not-exist.csv", "--linear"], "--csv"),
    (["--config", "physical_hiirs", "--sine", "1", "0.01", "--charge-pressure", "0.5 MPa"],
     "above the pre-charge 800000 Pa of accumulator"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    code, stdout, err = _run([*argv, "--out", str(out)], capsys)
    assert code == 2 and stdout == ""
    assert err.count("\n") == 1 and err.startswith("hiirs simulate: error:") and message in err
    assert "Traceback" not in err and not out.exists()


def test_output_folder_checked_before_computing(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x", "utf-8")
    code, _, err = _run(["--sine", "1", "0.01", "--linear", "--out", str(blocker)], capsys)
    assert code == 2 and "--out" in err and blocker.read_text("utf-8") == "x"
    bad = tmp_path / "csvdir"
    (bad / "w.csv").mkdir(parents=True)
    w0 = build_system(load_config(None, ())).mechanics.road_names[0]
    (tmp_path / "miss.csv").write_text(f"t,{w0}\n0,0\n1,0\n2,0\n3,0\n", "utf-8")
    code, _, err = _run(["--csv", str(tmp_path / "miss.csv"), "--linear", "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and "missing" in err and not (tmp_path / "o").exists()


def test_interrupt_during_the_run_leaves_no_output(tmp_path, capsys, monkeypatch):
    import hiirs.simulation.simulate as sim_mod

    real = sim_mod.simulate

    def interrupted(*args, **kwargs):
        kwargs["progress"] = _raise_at(0.1)
        return real(*args, **kwargs)

    monkeypatch.setattr(sim_mod, "simulate", interrupted)
    out = tmp_path / "out"
    code, _, err = _run(["--sine", "1", "0.01", "--duration", "0.5", "--linear", "--out", str(out)], capsys)
    assert code == 130 and "interrupted" in err and "Traceback" not in err
    assert not out.exists() or list(out.iterdir()) == []


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_during_the_integration_leaves_no_output(tmp_path, sig, code):
    env = dict(os.environ, PYTHONWARNINGS="error")
    proc = subprocess.Popen([sys.executable, "-m", "hiirs.cli.main", "simulate", "--road-class", "C", "--duration",
                             "30", "--linear", "--progress", "--out", "out"], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        first = proc.stderr.read(len(b"simulate ["))      # the progress is shown: the integration runs
        assert first == b"simulate [", first
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    err = err.decode()
    assert proc.returncode == code, err
    assert out == b"" and "Traceback" not in err
    assert [ln for ln in err.splitlines() if "interrupted" in ln] == ["hiirs simulate: interrupted"], err
    assert not (tmp_path / "out").exists() or list((tmp_path / "out").iterdir()) == []


def _raise_at(t_stop):
    def progress(t):
        if t > t_stop:
            raise KeyboardInterrupt
    return progress


def test_interrupt_while_writing_keeps_the_old_files(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    assert _run(["--sine", "1", "0.01", "--duration", "0.3", "--linear", "--out", str(out)], capsys)[0] == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    import hiirs.analysis.time_traces as traces

    real = traces.atomic_open
    opened = []

    def interrupted_open(path, mode="w", *, key="--out"):
        opened.append(path)
        if len(opened) == 3:            # the third file: two temporary files are complete by now
            raise KeyboardInterrupt
        return real(path, mode, key=key)

    monkeypatch.setattr(traces, "atomic_open", interrupted_open)
    code, _, err = _run(["--sine", "2", "0.02", "--duration", "0.3", "--linear", "--out", str(out)], capsys)
    assert code == 130 and "interrupted" in err and len(opened) == 3
    # no temporary file is left and every file is the old one, whole
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_a_run_without_motors_removes_the_motor_traces_of_an_earlier_run(tmp_path, capsys):
    """The folder holds one run's files: a preset without motors writes no motor traces, and those
    of an earlier run into the same folder go (the user's own files stay)."""
    out = tmp_path / "out"
    assert _run(["--sine", "1", "0.01", "--duration", "0.3", "--linear", "--out", str(out)], capsys)[0] == 0
    motors = {"motor_speed.png", "electrical_power.png"}
    assert motors <= {p.name for p in out.iterdir()}
    (out / "notes.txt").write_text("mine")
    code, text, err = _run(["--config", "roll_plane_his", "--sine", "1", "0.01", "--duration", "0.3", "--linear",
                            "--out", str(out)], capsys)
    assert code == 0, err
    assert not motors & {p.name for p in out.iterdir()} and (out / "notes.txt").read_text() == "mine"
    assert "removed motor_speed.png, electrical_power.png of an earlier run" in text
    doc = json.loads((out / "summary.json").read_text("utf-8"))
    assert doc["provenance"]["configuration"] == "roll_plane_his"


def test_full_car_bump_reaches_the_rear_wheels_a_wheelbase_later(tmp_path, capsys):
    code, _, err = _run(["--config", "full_car_hiirs", "--bump", "3 cm", "0.6 m", "--speed", "36", "--duration", "1.5",
                         "--linear", "--out", str(tmp_path / "fc")], capsys)
    assert code == 0, err
    mech = build_system(load_config("full_car_hiirs", ())).mechanics
    cols = _csv(tmp_path / "fc" / "timeseries.csv")
    t = cols["t"][1]
    x = np.array([p[0] for p in mech.wheel_positions])
    for wheel, xi in zip(mech.road_names, x):
        road = cols[f"road[{wheel}]"][1]
        # the top of the bump: 0.5 s start, the delay behind the front axle, half the length at 10 m/s
        np.testing.assert_allclose(t[np.argmax(road)], 0.5 + (x.max() - xi) / 10.0 + 0.03, rtol=0, atol=1.5e-3)
    doc = json.loads((tmp_path / "fc" / "summary.json").read_text("utf-8"))
    assert {"pitch_acc_rms", "pitch_acc_rms_we"} <= set(doc["values"]) and doc["values"]["pitch_acc_rms"] > 0
    assert doc["units"]["pitch_acc_rms_we"] == "rad/s^2"


@pytest.mark.parametrize("cached", [False, True])
def test_a_first_compiled_run_says_it_compiles(tmp_path, capsys, monkeypatch, cached):
    """With progress shown, a run on the compiled engine whose build is not cached yet says, in one line
    before the bar, that it compiles it; a cached one does not."""
    from hiirs.numerics import kernel_cache
    monkeypatch.setattr(kernel_cache, "engine_cached", lambda: cached)
    code, _, err = _run(["--config", "physical_hiirs", "--sine", "1.5", "0.01", "--duration", "0.1",
                         "--method", "RadauIIA-numba", "--progress", "--out", str(tmp_path / "c")], capsys)
    assert code == 0
    lines = err.splitlines()
    assert ("compiling the RadauIIA-numba engine" in lines[0]) is (not cached)
    assert sum("compiling" in ln for ln in lines) == (0 if cached else 1)


def test_the_default_method_is_the_compiled_engine_and_its_fallback_is_silent(tmp_path, capsys, monkeypatch):
    """Without --method the command runs default_method() (the compiled engine where numba imports),
    the linear laws as well; where that engine does not apply (here: a law without a compiled
    kernel) it runs the numpy path without a word, while the same method asked for on the command
    line says that it fell back."""
    from hiirs.numerics.ode.methods import COMPILED_METHOD, OWN_METHOD, default_method
    from hiirs.simulation import split_compiled

    base = ["--road-class", "C", "--duration", "0.1", "--no-energy"]
    code, out, _ = _run(["--config", "physical_hiirs", *base, "--out", str(tmp_path / "a")], capsys)
    run = json.loads((tmp_path / "a" / "summary.json").read_text("utf-8"))["run"]
    assert code == 0 and run["method"] == default_method() and run["engine"] == default_method()
    assert run["engine_fallback"] == "" and "instead" not in out
    code, out, _ = _run(["--linear", *base, "--out", str(tmp_path / "b")], capsys)
    run = json.loads((tmp_path / "b" / "summary.json").read_text("utf-8"))["run"]
    assert code == 0 and run["method"] == default_method() and run["engine"] == default_method()
    assert run["engine_fallback"] == "" and "instead" not in out
    monkeypatch.setattr(split_compiled, "packed_laws", lambda asm: None)
    code, out, _ = _run(["--config", "physical_hiirs", *base, "--out", str(tmp_path / "c")], capsys)
    run = json.loads((tmp_path / "c" / "summary.json").read_text("utf-8"))["run"]
    assert code == 0 and run["method"] == default_method() and run["engine"] == OWN_METHOD
    assert "instead" not in out
    code, out, _ = _run(["--config", "physical_hiirs", *base, "--method", COMPILED_METHOD, "--out",
                         str(tmp_path / "d")], capsys)
    assert code == 0 and f"--method {COMPILED_METHOD}: ran {OWN_METHOD} instead" in out


@pytest.mark.parametrize("method", ["RadauIIA", "RadauIIA-numba"])
def test_an_input_that_overflows_the_derivative_is_one_line(tmp_path, capsys, method):
    """A CSV elevation of 1e300 m: the starting step came out nan and the step control failed with a
    ValueError traceback (numpy path) or a ZeroDivisionError (compiled loop); a compiled run's failures
    were also outside the conversion of integration failures into one line."""
    csv = tmp_path / "road.csv"
    csv.write_text("t [s],left [m],right [m]\n0,0,0\n0.001,1e300,0\n0.002,0,0\n0.003,0,0\n0.004,0,0\n0.005,0,0\n")
    code, out, err = _run(["--config", "physical_hiirs", "--csv", str(csv), "--method", method, "--no-progress",
                           "--out", str(tmp_path / "out")], capsys)
    assert code == 2 and out == ""
    assert err == "hiirs simulate: error: time integration failed: right-hand side not finite at t = 0 s\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["road.csv"]
