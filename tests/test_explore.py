"""The explorer's server and API (``hiirs explore``): its numbers are the commands' numbers.

Starlette's TestClient drives the application in-process; the commands run in-process too
(:func:`hiirs.cli.main.main`) on the TOML the explorer exports, so each comparison checks the
export as well. The browser tier is tests/test_explore_browser.py.
"""

from __future__ import annotations

import csv
import io
import json
import threading
import tomllib

import numpy as np
import pytest

pytest.importorskip("starlette")
pytest.importorskip("uvicorn")
from starlette.testclient import TestClient  # noqa: E402

from hiirs.cli import cmd_explore  # noqa: E402
from hiirs.cli.main import main  # noqa: E402
from hiirs.config import load_config  # noqa: E402
from hiirs.explore import jobs  # noqa: E402
from hiirs.explore.app import STATIC, create_app, plotly_js  # noqa: E402
from hiirs.explore.design import Design  # noqa: E402
from hiirs.explore.exports import clean  # noqa: E402
from hiirs.explore.views import FRF_POINTS, ROAD_POINTS  # noqa: E402
from hiirs.sweep.keys import sweepable_fields  # noqa: E402

RTOL = 1e-9
CHANGED = {"vehicle.sprung_mass": 700.0, "components.ha.mean_pressure": "1.3 MPa"}
SPEEDS = [36.0, 90.0]
HANG = 120.0   # seconds: only against a hung request, never a verdict


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Design("paper"))) as c:
        yield c


@pytest.fixture(scope="module")
def design_toml(client, tmp_path_factory):
    r = client.post("/api/export/toml", json={"values": CHANGED})
    assert r.status_code == 200
    path = tmp_path_factory.mktemp("explore") / "design.toml"
    path.write_text(r.text, "utf-8")
    return path


@pytest.fixture(scope="module")
def linear(client):
    r = client.post("/api/linear", json={"values": CHANGED, "road_class": "C", "speeds": SPEEDS})
    assert r.status_code == 200, r.text
    return r.json()


def _cli_json(capsys, *argv) -> dict:
    capsys.readouterr()
    code = main(list(argv))
    out = capsys.readouterr().out
    assert code == 0, out
    return json.loads(out)


def _csv_columns(path) -> dict[str, np.ndarray]:
    lines = [ln for ln in path.read_text("utf-8").splitlines() if not ln.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(lines))))
    data = np.array(rows[1:], dtype=float)
    return {h.split(" [")[0]: data[:, j] for j, h in enumerate(rows[0])}


def test_controls_are_the_sweepable_keys_with_their_configured_values(client):
    doc = client.get("/api/controls").json()
    cfg = load_config("paper")
    fields = sweepable_fields(cfg)
    keys = {c["key"]: c for c in doc["controls"]}
    assert set(keys) == set(fields)
    assert keys["vehicle.sprung_mass"]["unit"] == "kg"
    assert keys["components.ha.mean_pressure"]["value"] == pytest.approx(cfg.component("ha").mean_pressure, rel=1e-15)
    assert keys["components.motor.volumetric_efficiency"]["high"] == 1.0
    assert {c["bound"] for c in doc["controls"]} <= {"positive", "nonnegative", "fraction"}


def test_exported_toml_loads_and_holds_the_changed_values(design_toml):
    cfg = load_config(str(design_toml))
    assert cfg.vehicle.sprung_mass == 700.0
    assert cfg.component("ha").mean_pressure == pytest.approx(1.3e6, rel=1e-15)
    tomllib.loads(design_toml.read_text("utf-8"))


@pytest.mark.parametrize("car", ["hiirs", "traditional"])
def test_frequency_response_equals_hiirs_frf(linear, design_toml, tmp_path, car):
    out = tmp_path / "frf.csv"
    assert main(["frf", "--config", str(design_toml), "--suspension", car, "--kind", "acceleration",
                 "--points", str(FRF_POINTS), "--outputs", "y_b,theta", "--out", str(out)]) == 0
    cols = _csv_columns(out)
    frf = linear["frf"]
    np.testing.assert_allclose(frf["f_hz"], cols["f_hz"], rtol=RTOL)
    series = [s for s in frf["series"] if s["suspension"] == car]
    assert {s["name"] for s in series} == {"y_b_acc/left", "y_b_acc/right", "theta_acc/left", "theta_acc/right"}
    for s in series:
        np.testing.assert_allclose(s["abs"], cols[s["name"] + "_abs"], rtol=RTOL, atol=0)


def test_modes_equal_hiirs_modes(client, design_toml, capsys):
    got = client.post("/api/modes", json={"values": CHANGED}).json()["modes"]
    for car in ("hiirs", "traditional"):
        ref = _cli_json(capsys, "modes", "--config", str(design_toml), "--suspension", car, "--json")
        mine = got["suspensions"][car]
        assert [m["label"] for m in mine["modes"]] == [m["label"] for m in ref["modes"]]
        for a, b in zip(mine["modes"], ref["modes"]):
            np.testing.assert_allclose([a["frequency_hz"], a["damping_ratio"], a["eigenvalue"]["re"],
                                        a["eigenvalue"]["im"]],
                                       [b["frequency_hz"], b["damping_ratio"], b["eigenvalue"]["re"],
                                        b["eigenvalue"]["im"]], rtol=RTOL)
        assert mine["certificate"] == ref["certificate"]
    assert got["warnings"] == []


def test_modes_started_with_the_linear_views_are_those_computed_in_place(client, monkeypatch):
    """The modes of a design start with its linear views' request, once its views are computed
    (the complex region and the real-axis half in two worker processes, which would slow them);
    the modes request answers them, equal to modes_view computed here, to the bit."""
    import hiirs.explore.app as app
    from hiirs.explore.views import modes_view, systems

    values = {"vehicle.sprung_mass": "1377 kg"}
    ex = client.app.state.explorer
    cfg, sets = ex.design.config(values)
    started_before = []
    real_frf = app.frf_view

    def frf_view(*args, **kwargs):
        started_before.append(tuple(sets) in ex.ahead._futures)
        return real_frf(*args, **kwargs)

    monkeypatch.setattr(app, "frf_view", frf_view)
    body = {"values": values, "road_class": "B", "speeds": [72], "views": ["frf"]}
    assert client.post("/api/linear", json=body).status_code == 200
    assert started_before == [False]
    assert tuple(sets) in ex.ahead._futures
    got = client.post("/api/modes", json={"values": values}).json()["modes"]
    assert got == json.loads(json.dumps(clean(modes_view(systems(cfg)))))


def test_power_and_road_equal_hiirs_power_and_road(linear, design_toml, capsys):
    speeds = ",".join(f"{v:g}" for v in SPEEDS)
    power = _cli_json(capsys, "power", "--config", str(design_toml), "--road-class", "C", "--speed", speeds,
                      "--points", str(ROAD_POINTS), "--json")
    np.testing.assert_allclose(linear["road"]["power"]["total_harvested_w"],
                               [r["total_harvested_w"] for r in power["results"]], rtol=RTOL)
    road = _cli_json(capsys, "road", "--config", str(design_toml), "--road-class", "C", "--speed", speeds,
                     "--points", str(ROAD_POINTS), "--json")
    for car in ("hiirs", "traditional"):
        for q, values in linear["road"]["rms"][car].items():
            ref = [r["suspensions"][car]["values"][q] for r in road["results"]]
            np.testing.assert_allclose(values, ref, rtol=RTOL, err_msg=f"{car} {q}")


@pytest.mark.parametrize("values, key, words", [
    ({"vehicle.sprung_mass": -3}, "vehicle.sprung_mass", "positive"),
    ({"vehicle.sprung_mass": "heavy"}, "vehicle.sprung_mass", "quantity in kg"),
    ({"components.motor.volumetric_efficiency": 1.5}, "components.motor.volumetric_efficiency", "(0, 1]"),
    ({"vehicle.no_such_key": 1}, "vehicle.no_such_key", "sweepable"),
    ({"vehicle.sprung_mass": [1, 2]}, "vehicle.sprung_mass", "number"),
])
def test_a_bad_value_is_one_line_naming_it(client, values, key, words):
    r = client.post("/api/linear", json={"values": values})
    assert r.status_code == 400
    doc = r.json()
    assert doc["key"] == key and words in doc["error"] and key in doc["error"]
    assert "\n" not in doc["error"] and "Traceback" not in r.text


@pytest.mark.parametrize("body, words", [
    ({"speeds": []}, "speeds"), ({"speeds": [50, -1]}, "speeds"), ({"road_class": "Z"}, "road"),
    ({"values": [1]}, "values"), ({"views": ["frf", "modes"]}, "views"), ({"views": []}, "views"),
    ({"views": "frf"}, "views"), ({"views": ["road", "road"]}, "views"),
    ({"speeds": [1e300]}, "0 < value <= 300 km/h"),                      # the commands' bounds (was a solver's error)
    ({"speeds": [50] * 100_000}, "'100000 speeds'"),                     # named by its length, not echoed
])
def test_bad_road_requests_are_answered_in_one_line(client, body, words):
    r = client.post("/api/linear", json=body)
    assert r.status_code == 400 and words in r.json()["error"]
    assert len(r.json()["error"]) < 300


def test_each_linear_view_asked_for_alone_is_that_of_both_together(client):
    """The page asks for the response and the road views on their own: each answer holds its view
    only, equal to the same view of an answer with both."""
    body = {"values": {"vehicle.sprung_mass": "1377 kg"}, "road_class": "C", "speeds": [40, 90]}
    both = client.post("/api/linear", json=body).json()
    for view, other in (("frf", "road"), ("road", "frf")):
        r = client.post("/api/linear", json={**body, "views": [view]})
        assert r.status_code == 200, r.text
        alone = r.json()
        assert other not in alone and alone["sets"] == both["sets"]
        assert alone[view] == both[view]


def test_a_malformed_body_and_a_bad_duration_are_refused(client):
    for body in (b"{not json", b"[" * 100_000 + b"]" * 100_000):           # nested past the parser: not a 500
        r = client.post("/api/linear", content=body, headers={"Content-Type": "application/json"})
        assert r.status_code == 400 and r.json()["key"] == "request"
    r = client.post("/api/simulate", json={"duration": 1e6})
    assert r.status_code == 400 and r.json()["key"] == "duration"
    for body, key in (({"speed": None}, "speed"), ({"speed": -3}, "speed"), ({"speed": 1e9}, "300 km/h"),
                      ({"road_class": "Q"}, "road.class"),
                      ({"linear": "yes"}, "linear"), ({}, "--charge-pressure"),
                      ({"linear": True, "charge_pressure": "1 MPa"}, "--charge-pressure"),
                      ({"charge_pressure": "1e300 Pa"}, "an absolute pressure with 0 < value <= 1e+08 Pa")):
        r = client.post("/api/simulate", json={"duration": 1.0, **body})
        assert r.status_code == 400 and key in r.json()["error"], r.text
    r = client.get("/api/jobs/nope")
    assert r.status_code == 400 and r.json()["key"] == "job"


@pytest.mark.parametrize("path", ["/static/..%2fdesign.py", "/static/%2e%2e/app.py", "/static/../../errors.py",
                                  "/static/%2e%2e%2f%2e%2e%2ferrors.py", "/static/", "/static/app.js/../app.py",
                                  "/static/%2fetc%2fpasswd"])
def test_static_routes_refuse_path_traversal(client, path):
    r = client.get(path)
    assert r.status_code == 404
    assert "def " not in r.text and "root:" not in r.text


def test_the_page_and_its_scripts_come_from_the_installation(client):
    page = client.get("/")
    assert page.status_code == 200 and "/vendor/plotly.min.js" in page.text and "http" not in page.text.lower()
    assert client.get("/static/app.js").text == (STATIC / "app.js").read_text("utf-8")
    js = client.get("/vendor/plotly.min.js")
    assert js.status_code == 200 and js.content == plotly_js().read_bytes()
    assert "plotly" in str(plotly_js()) and "package_data" in str(plotly_js())


def test_the_circuit_is_the_schematic_of_hiirs_circuit(client, tmp_path):
    svg = client.get("/api/circuit.svg")
    assert svg.status_code == 200 and svg.headers["content-type"].startswith("image/svg+xml")
    out = tmp_path / "c.svg"
    assert main(["circuit", "--config", "paper", "--out", str(out)]) == 0
    strip = lambda t: t.split('<desc id="hiirs-provenance">')[0] + t.split("</desc>", 1)[-1]  # noqa: E731
    assert strip(svg.text) == strip(out.read_text("utf-8"))
    changed = client.post("/api/circuit.svg", json={"values": {"components.motor.load_resistance": 20.0}}).text
    assert "R_e = 20 ohm" in changed and "R_e = 10 ohm" in svg.text and "R_e = 20 ohm" not in svg.text


@pytest.mark.parametrize("view", ["frf", "modes", "road"])
def test_exports_carry_units_and_provenance(client, view):
    body = {"values": CHANGED, "road_class": "C", "speeds": SPEEDS}
    text = client.post(f"/api/export/{view}.csv", json=body).text
    assert '# overrides: ["vehicle.sprung_mass=700.0"' in text and "# config_sha256" in text
    header = next(ln for ln in text.splitlines() if not ln.startswith("#"))
    assert all("[" in h for h in header.split(","))
    doc = client.post(f"/api/export/{view}.json", json=body).json()
    assert doc["view"] == view and doc["provenance"]["configuration"] == "paper" and "schema_version" in doc
    r = client.post(f"/api/export/{view}.xml", json=body)
    assert r.status_code == 400 and r.json()["key"] == "format"


def test_two_tabs_at_once_get_their_own_designs(client):
    designs = [{"vehicle.sprung_mass": 600.0 + 25 * k} for k in range(3)]
    alone = [client.post("/api/linear", json={"values": v}).json()["road"]["rms"] for v in designs]
    together: list = [None] * len(designs)

    def ask(k):
        together[k] = client.post("/api/linear", json={"values": designs[k]}).json()["road"]["rms"]

    threads = [threading.Thread(target=ask, args=(k,)) for k in range(len(designs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert together == alone
    assert alone[0] != alone[1]


def test_a_modes_request_waits_for_its_result_without_holding_up_other_requests(client, monkeypatch):
    """While a design's modes are still computed, its modes request waits outside the computing
    lock: another tab's linear views are answered meanwhile."""
    ex = client.app.state.explorer
    entered, release = threading.Event(), threading.Event()
    real = ex.ahead.result

    def slow(key, cfg):
        entered.set()
        release.wait(timeout=HANG)      # against a hang only
        return real(key, cfg)

    monkeypatch.setattr(ex.ahead, "result", slow)
    got = {}
    modes = threading.Thread(target=lambda: got.setdefault(
        "modes", client.post("/api/modes", json={"values": {"vehicle.sprung_mass": "1401 kg"}})))
    modes.start()
    assert entered.wait(timeout=HANG)
    linear = threading.Thread(target=lambda: got.setdefault(
        "linear", client.post("/api/linear", json={"values": {"vehicle.sprung_mass": "1402 kg"}, "speeds": [72]})))
    linear.start()
    linear.join(timeout=HANG)
    assert not release.is_set() and modes.is_alive()       # answered while the modes request still waits
    assert got["linear"].status_code == 200
    release.set()
    modes.join(timeout=HANG)
    assert got["modes"].status_code == 200 and got["modes"].json()["modes"]["suspensions"]["hiirs"]["holds"]


def test_uncertified_modes_are_reported_on_the_page(client, monkeypatch):
    """A count the argument principle does not certify is answered with a warning naming the car."""
    from dataclasses import replace

    from hiirs.explore import views

    real = views.modal_analysis

    def uncertified(system, region, **options):
        res = real(system, region, **options)
        c = res.certificate
        return replace(res, certificate=replace(c, found=c.expected - 1, holds=False, note="one eigenvalue missed"))

    monkeypatch.setattr(views, "modal_analysis", uncertified)
    # a design of its own: the modes of one the page has asked for are computed ahead, before the patch
    doc = client.post("/api/modes", json={"values": {"vehicle.sprung_mass": "1401.25 kg"}}).json()["modes"]
    assert "hiirs: the eigenvalue count is NOT certified: found 3, expected 4: one eigenvalue missed" in doc["warnings"]
    assert doc["suspensions"]["hiirs"]["holds"] is False


def test_a_failing_simulation_is_one_line(monkeypatch):
    import multiprocessing

    req = jobs.SimulationRequest("physical_hiirs", (), (), "Z", 72.0, 0.01)
    parent, child = multiprocessing.Pipe(duplex=False)
    jobs._child(child, req)
    kind, line = parent.recv()
    assert kind == "error" and "road" in line.lower() and "\n" not in line

    def broken(req, progress=None, note=None):
        raise RuntimeError("the solver\nbroke")

    monkeypatch.setattr(jobs, "run_simulation", broken)
    parent, child = multiprocessing.Pipe(duplex=False)
    jobs._child(child, req)
    kind, line = parent.recv()
    assert kind == "error" and line.startswith("the simulation failed: RuntimeError: the solver broke")


@pytest.mark.parametrize("value", ["0", "70000", "abc", "-1"])
def test_a_bad_port_is_one_line_and_exit_code_2(capsys, value):
    with pytest.raises(SystemExit) as exc:
        main(["explore", "--port", value, "--no-browser"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and err.count("\n") == 1 and "--port" in err


def test_a_port_in_use_is_one_line_and_exit_code_2(capsys):
    import socket

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen(1)
        port = busy.getsockname()[1]
        assert main(["explore", "--port", str(port), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"hiirs explore: error: --port: got {port}, expected a free port")


def test_without_the_extra_the_command_says_how_to_install_it(capsys, monkeypatch):
    monkeypatch.setattr(cmd_explore, "missing_extra", lambda: ["starlette"])
    assert main(["explore", "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'hiirs[explore]'" in err


def test_a_tab_closed_mid_computation_leaves_the_server_serving():
    """A request whose connection closes before its answer is computed does not stop the server."""
    import socket
    import time
    import urllib.request

    import uvicorn

    app = create_app(Design("paper"))
    sock = cmd_explore._socket("127.0.0.1", 0)
    port = sock.getsockname()[1]
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", access_log=False, lifespan="on"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    try:
        for _ in range(200):
            if server.started:
                break
            time.sleep(0.05)
        body = json.dumps({"values": {"vehicle.sprung_mass": 650.0}}).encode()
        with socket.create_connection(("127.0.0.1", port)) as s:
            s.sendall(b"POST /api/modes HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                      + f"Content-Length: {len(body)}\r\n\r\n".encode() + body)
        req = urllib.request.Request(f"http://127.0.0.1:{port}/api/linear", data=body, method="POST",
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=60) as r:
            assert r.status == 200 and json.loads(r.read())["sets"] == ["vehicle.sprung_mass=650.0"]
    finally:
        server.should_exit = True
        thread.join(timeout=30)
        sock.close()
    assert not thread.is_alive()


def test_a_run_nobody_asks_about_is_ended():
    """A simulation whose tab was closed (no one polls it) is ended after ABANDONED_S seconds."""
    import multiprocessing
    import time

    runs = jobs.Jobs()
    ctx = multiprocessing.get_context("spawn")
    parent, _ = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=time.sleep, args=(120,), daemon=True)
    proc.start()
    runs._jobs["old"] = jobs._Job(proc, parent, 120.0, seen=time.monotonic() - jobs.ABANDONED_S - 1)
    with runs._lock:
        runs._reap()
    assert not proc.is_alive() and "old" not in runs._jobs
    runs.close()


def test_a_worker_killed_from_outside_gives_the_modes_all_the_same(client):
    """The worker processes of the modes' halves killed: the modes are computed in the server once,
    new workers serve the next design."""
    import os
    import signal

    ex = client.app.state.explorer
    pool = ex.ahead._process_pool()
    assert client.post("/api/modes", json={"values": {"vehicle.sprung_mass": "1388 kg"}}).status_code == 200
    for pid in list(pool._processes):
        os.kill(pid, signal.SIGKILL)
    for mass in ("1389 kg", "1390 kg"):
        r = client.post("/api/modes", json={"values": {"vehicle.sprung_mass": mass}})
        assert r.status_code == 200, r.text
        assert r.json()["modes"]["suspensions"]["hiirs"]["holds"] is True


def test_the_modes_workers_yield_the_cores_to_the_linear_views(client):
    """The workers that compute the modes ahead run MODES_NICENESS above the server, whose thread
    computes the linear views meanwhile; the server itself keeps its own priority."""
    import os

    from hiirs.explore.ahead import MODES_NICENESS

    ex = client.app.state.explorer
    pool = ex.ahead._process_pool()
    niceness = {pool.submit(os.getpriority, os.PRIO_PROCESS, 0).result(timeout=60) for _ in range(4)}
    assert MODES_NICENESS > 0
    assert niceness == {min(19, os.getpriority(os.PRIO_PROCESS, 0) + MODES_NICENESS)}


@pytest.mark.parametrize("cached, linear", [(False, False), (True, False), (False, True)])
def test_a_run_that_compiles_the_engine_says_so_before_its_progress(monkeypatch, cached, linear):
    """The progress stands still while the engine compiles (its first run after an install): the run's
    first message says so, and the job's status carries it; nothing is said when it will not compile,
    nor for a request that fails before its run."""
    import multiprocessing

    from hiirs.numerics import kernel_cache
    from hiirs.numerics.ode.methods import COMPILED_METHOD

    monkeypatch.setattr(kernel_cache, "engine_cached", lambda: cached)
    monkeypatch.setattr(jobs, "default_method", lambda: COMPILED_METHOD)

    def messages(req):
        parent, child = multiprocessing.Pipe(duplex=False)
        jobs._child(child, req)
        out = []
        try:
            while True:
                out.append(parent.recv())
        except EOFError:   # the child closed its end
            return out

    got = messages(jobs.SimulationRequest("physical_hiirs", (), (), "C", 72.0, 0.05, linear=linear))
    says = not cached and not linear
    kinds = [k for k, _ in got if k != "progress"]
    assert kinds == (["note", "done"] if says else ["done"])
    if says:
        assert got[0][0] == "note" and got[0][1].startswith(f"compiling the {COMPILED_METHOD} engine")
        parent, child = multiprocessing.Pipe(duplex=False)
        child.send(got[0])

        class Alive:
            def is_alive(self):
                return True

        job = jobs._Job(Alive(), parent, 1.0)
        jobs.Jobs._drain(None, job)
        assert job.note == got[0][1] and job.state == "running"
    bad = messages(jobs.SimulationRequest("physical_hiirs", (), (), "Z", 72.0, 0.05, linear=linear))
    assert [k for k, _ in bad] == ["error"]


def test_a_dropped_designs_tasks_not_yet_running_are_cancelled_and_it_takes_no_more():
    from concurrent.futures import ThreadPoolExecutor

    from hiirs.explore.ahead import Superseded, _DesignTasks

    release = threading.Event()
    with ThreadPoolExecutor(1) as pool:
        tasks = _DesignTasks(pool)
        running = tasks.submit(release.wait, 60)
        queued = tasks.submit(int, "7")
        tasks.drop()
        release.set()
        assert queued.cancelled() and not running.cancelled() and running.result() is True
        with pytest.raises(Superseded, match="a newer design"):
            tasks.submit(int, "8")


def test_a_newer_design_supersedes_the_modes_under_way_and_gets_its_own_in_full():
    """A page's new design drops that page's other analyses still under way (it has given them
    up), not another page's, nor one another page asked for too until that page moves on; its
    modes are those computed in place, and a dropped design asked for again starts anew."""
    from concurrent.futures import Future

    from hiirs.config import with_overrides
    from hiirs.explore.ahead import ModesAhead, Superseded
    from hiirs.explore.views import modes_view, systems

    base = load_config("paper")
    ahead = ModesAhead()
    try:
        class Stale:
            dropped = False

            def drop(self):
                self.dropped = True

        stale = ahead._tasks[("stale",)] = Stale()
        other_tab = ahead._tasks[("other tab",)] = Stale()
        shared = ahead._tasks[("shared",)] = Stale()      # asked for by both pages
        ahead._pages.update({("stale",): {"page 1"}, ("other tab",): {"page 2"}, ("shared",): {"page 1", "page 2"}})
        cfg = with_overrides(base, ["vehicle.sprung_mass=650"])
        ahead.start(("new",), cfg, "page 1")
        assert stale.dropped and not other_tab.dropped
        assert not shared.dropped                          # page 2 still waits for it
        ahead.start(("newer",), cfg, "page 2")             # now neither page does
        assert shared.dropped and other_tab.dropped
        del ahead._tasks[("stale",)], ahead._tasks[("other tab",)], ahead._tasks[("shared",)]
        got = ahead.result(("new",), cfg)
        assert json.dumps(clean(got)) == json.dumps(clean(modes_view(systems(cfg))))
        ahead._futures[("old",)] = done = ahead._threads.submit(lambda: (_ for _ in ()).throw(Superseded()))
        with pytest.raises(Superseded):
            done.result()
        ahead.start(("old",), base, "page 1")       # superseded before: started again
        assert ahead._futures[("old",)] is not done
        assert ahead.result(("old",), base)["suspensions"]["hiirs"]["holds"] is True
        cancelled = Future()
        cancelled.cancel()
        ahead._futures[("cancelled",)] = cancelled
        ahead.start(("cancelled",), base, "page 1")  # cancelled before (not a CancelledError): started again
        assert ahead._futures[("cancelled",)] is not cancelled
        assert ahead.result(("cancelled",), base)["suspensions"]["hiirs"]["holds"] is True
    finally:
        ahead.close()
