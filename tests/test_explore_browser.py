"""The explorer in a real headless browser (Playwright driving the system's Chromium).

``hiirs explore`` runs as a subprocess; the page is loaded, a control is moved, and the
numbers behind the plots are read from plotly's figures and compared with what ``hiirs frf``,
``hiirs modes`` and ``hiirs power`` give for the TOML the page exports. A simulation runs with
its progress, another is cancelled, a bad value shows its message, and every request the page
makes goes to 127.0.0.1. Screenshots of the page go to docs/figures/explore-*.png.

Skipped, with the reason, when Playwright or a Chromium is missing (``.ci/install-browser``
installs Debian's chromium where apt can).
"""

from __future__ import annotations

import csv
import io
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
from pathlib import Path
from urllib.parse import urlparse

import numpy as np
import pytest

from hiirs.cli.main import main
from hiirs.output import atomic_write_bytes

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
FIGURES = ROOT / "docs" / "figures"
RTOL = 1e-9
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
SHOTS = {"paper": "explore-paper.png", "physical_hiirs": "explore-physical.png"}


def _chromium() -> str | None:
    for path in ("/usr/bin/chromium", shutil.which("chromium"), shutil.which("chromium-browser")):
        if path and os.access(path, os.X_OK):
            return path
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _serve(preset: str):
    """``hiirs explore --config preset`` in a subprocess; (process, url) once it serves."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SRC), *filter(None, [os.environ.get("PYTHONPATH")])]))
    proc = subprocess.Popen([sys.executable, "-m", "hiirs.cli.main", "explore", "--config", preset, "--no-browser",
                             "--port", str(_free_port())], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    line = proc.stdout.readline()
    if " on http://" not in line:
        proc.kill()
        pytest.fail(f"hiirs explore did not start: {line!r} {proc.stderr.read()[-2000:]}")
    return proc, line.split(" on ")[1].split()[0]


def _stop(proc) -> tuple[int, str, str]:
    """Ctrl-C the server as a terminal does (its whole process group, simulation workers included);
    its exit code, standard output and error after the first line."""
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    return proc.returncode, out, err


@pytest.fixture(scope="module")
def browser():
    sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright for Python is not installed")
    exe = _chromium()
    if exe is None:
        pytest.skip("no Chromium found (/usr/bin/chromium): install it with apt-get install chromium")
    with sync_api.sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(tempfile.mkdtemp(prefix="hiirs-chromium-"), executable_path=exe,
                                                   headless=True, args=ARGS, viewport={"width": 1400, "height": 1000})
        yield ctx
        ctx.close()


@pytest.fixture(scope="module", params=["paper", "physical_hiirs"])
def page(request, browser):
    proc, url = _serve(request.param)
    tab = browser.new_page()
    tab.hosts, tab.problems = [], []
    tab.on("request", lambda r: None if r.url.startswith(("data:", "blob:")) else tab.hosts.append(urlparse(r.url).hostname))
    tab.on("pageerror", lambda e: tab.problems.append(str(e)))
    tab.goto(url)
    tab.wait_for_function("window.hiirsExplore && window.hiirsExplore.updates >= 1", timeout=120_000)
    tab.preset = request.param
    yield tab
    code, _, err = _stop(proc)   # before the tab closes (which would cancel its simulation)
    tab.close()
    assert err.strip().splitlines() == ["hiirs explore: interrupted"] and code != 0


def _updated(page, n_before: int) -> None:
    page.wait_for_function(f"window.hiirsExplore.updates > {n_before}", timeout=120_000)


def _csv_columns(path: Path) -> dict[str, np.ndarray]:
    lines = [ln for ln in path.read_text("utf-8").splitlines() if not ln.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(lines))))
    data = np.array(rows[1:], dtype=float)
    return {h.split(" [")[0]: data[:, j] for j, h in enumerate(rows[0])}


def _figure(page, div: str) -> list[dict]:
    return page.evaluate(f"document.getElementById('{div}').data.map(t => ({{meta: t.meta, x: Array.from(t.x), "
                         "y: Array.from(t.y)}))")


def test_the_page_loads_with_every_view(page):
    assert page.title() == f"hiirs explore: {page.preset}"
    assert page.locator(".control").count() > 20
    # the schematic is an image of its own request: it may arrive after the first update (a loaded machine)
    page.wait_for_function("(() => { const i = document.getElementById('circuit-img');"
                           " return i.complete && i.naturalWidth > 0; })()", timeout=120_000)
    for div in ("plot-frf", "plot-modes", "plot-rms", "plot-power"):
        assert len(_figure(page, div)) >= 1, div
    assert "holds" in page.inner_text("#modes-table")
    assert page.problems == []


def test_moving_a_control_gives_the_numbers_of_the_commands(page, tmp_path, capsys):
    n = page.evaluate("window.hiirsExplore.updates")
    page.locator('input[type=range][data-key="vehicle.sprung_mass"]').fill("650")
    _updated(page, n)
    values = page.evaluate("window.hiirsExplore.values")
    assert set(values) == {"vehicle.sprung_mass"}
    toml = page.evaluate("fetch('/api/export/toml', {method: 'POST', headers: {'Content-Type': 'application/json'}, "
                         "body: JSON.stringify({values: window.hiirsExplore.values})}).then(r => r.text())")
    cfg = tmp_path / "design.toml"
    cfg.write_text(toml, "utf-8")
    frf = {(t["meta"]["suspension"], t["meta"]["name"]): t for t in _figure(page, "plot-frf")}
    for car in ("hiirs", "traditional"):
        out = tmp_path / f"{car}.csv"
        assert main(["frf", "--config", str(cfg), "--suspension", car, "--kind", "acceleration", "--points", "300",
                     "--out", str(out)]) == 0
        cols = _csv_columns(out)
        mine = [t for (c, _), t in frf.items() if c == car]
        assert mine
        for t in mine:
            np.testing.assert_allclose(t["x"], cols["f_hz"], rtol=RTOL)
            np.testing.assert_allclose(t["y"], cols[t["meta"]["name"] + "_abs"], rtol=RTOL)
    capsys.readouterr()
    main(["modes", "--config", str(cfg), "--json"])
    ref = json.loads(capsys.readouterr().out)
    dots = next(t for t in _figure(page, "plot-modes") if t["meta"]["suspension"] == "hiirs")
    expect = ref["modes"] + ref["hydraulic_modes"]
    np.testing.assert_allclose(dots["x"], [m["eigenvalue"]["re"] for m in expect], rtol=RTOL)
    np.testing.assert_allclose(dots["y"], [m["eigenvalue"]["im"] for m in expect], rtol=RTOL)
    speeds = page.evaluate("window.hiirsExplore.linear.road.speeds_kmh")
    assert main(["power", "--config", str(cfg), "--road-class", "B", "--speed", ",".join(f"{v:g}" for v in speeds),
                 "--points", "300", "--json"]) == 0
    power = json.loads(capsys.readouterr().out)
    harvested = next(t for t in _figure(page, "plot-power") if t["meta"]["quantity"] == "total_harvested_w")
    np.testing.assert_allclose(harvested["y"], [r["total_harvested_w"] for r in power["results"]], rtol=RTOL)
    # the schematic of the design, titled with its change, replaces the configuration's once the page is idle
    page.wait_for_function("window.hiirsExplore.circuitDrawn === JSON.stringify(window.hiirsExplore.values) && "
                           "(i => i.src.startsWith('blob:') && i.complete && i.naturalWidth > 0)"
                           "(document.getElementById('circuit-img'))", timeout=60_000)


def test_a_dragged_slider_sends_the_latest_value_not_every_one(page):
    """Twenty input events in a row (a drag): one linear request for the first value, one for the
    last (the server computes requests one after the other, aborted or not); the page ends with
    the last value's views and modes."""
    page.wait_for_function("!window.hiirsExplore.linearInFlight && !window.hiirsExplore.pending", timeout=120_000)
    n, sent = page.evaluate("[window.hiirsExplore.updates, window.hiirsExplore.linearRequests]")
    page.evaluate("""() => {
        const s = document.querySelector('input[type=range][data-key="vehicle.sprung_mass"]');
        for (let k = 0; k < 20; k++) { s.value = String(300 + 10 * k); s.dispatchEvent(new Event('input')); }
    }""")
    _updated(page, n)
    state = page.evaluate("({values: window.hiirsExplore.values, requests: window.hiirsExplore.linearRequests, "
                          "linear: window.hiirsExplore.linear.sets, modes: window.hiirsExplore.modes.sets, "
                          "pending: window.hiirsExplore.pending, updates: window.hiirsExplore.updates})")
    assert state["requests"] - sent == 2 and not state["pending"] and state["updates"] == n + 1
    assert state["linear"] == state["modes"] and len(state["linear"]) == 1
    key, value = state["linear"][0].split("=")
    assert key == "vehicle.sprung_mass"
    assert float(value) == pytest.approx(state["values"]["vehicle.sprung_mass"], rel=1e-12, abs=0)


def test_a_bad_value_shows_its_message(page):
    n = page.evaluate("window.hiirsExplore.updates")
    box = page.locator('[id="in-vehicle.sprung_mass"]')
    box.fill("-5 kg")
    box.press("Enter")
    _updated(page, n)
    assert "vehicle.sprung_mass: got '-5 kg', expected a positive value in kg" in page.inner_text("#errors")
    assert "Traceback" not in page.content()
    n = page.evaluate("window.hiirsExplore.updates")
    page.click("#reset-all")
    _updated(page, n)
    assert page.inner_text("#errors").strip() == ""


def test_a_simulation_runs_with_progress_and_another_is_cancelled(page):
    page.fill("#sim-duration", "0.4")
    if page.preset == "paper":   # its accumulators state no common charge: the nonlinear laws are refused
        page.click("#simulate")
        page.wait_for_function("document.getElementById('errors').textContent.length > 0", timeout=60_000)
        assert "--charge-pressure: got None, expected a charge pressure" in page.inner_text("#errors")
        page.select_option("#sim-laws", "linear")
    page.click("#simulate")
    page.wait_for_function("document.getElementById('statlin').textContent.length > 0", timeout=60_000)
    assert "statistical linearisation" in page.inner_text("#statlin")
    page.wait_for_function("window.hiirsExplore.sim !== null", timeout=180_000)
    assert page.inner_text("#errors").strip() == ""
    sim = page.evaluate("window.hiirsExplore.sim")
    assert sim["run"]["laws"] == ("linear" if page.preset == "paper" else "nonlinear")
    seen = page.evaluate("window.hiirsExplore.progress")
    assert seen[-1] == pytest.approx(0.4) and page.locator("#sim-progress").evaluate("p => p.value") == 1
    assert sim["summary"]["energy"] and len(_figure(page, "plot-sim")) >= 3
    assert "harvested_power" in page.inner_text("#sim-summary") and page.inner_text("#sim-energy")
    page.fill("#sim-duration", "60")
    page.click("#simulate")
    page.wait_for_function("window.hiirsExplore.progress.length > 0 && window.hiirsExplore.progress.at(-1) > 0",
                           timeout=180_000)
    page.click("#cancel")
    page.wait_for_function("document.getElementById('sim-state').textContent === 'cancelled'", timeout=60_000)
    assert 0 < page.evaluate("window.hiirsExplore.progress.at(-1)") < 60


def test_screenshot(page):
    page.evaluate("window.scrollTo(0, 0); document.getElementById('controls-panel').scrollTop = 0")
    FIGURES.mkdir(exist_ok=True)
    atomic_write_bytes(FIGURES / SHOTS[page.preset], page.screenshot(full_page=True), key="screenshot")
    assert (FIGURES / SHOTS[page.preset]).stat().st_size > 10_000


def test_every_request_stays_on_this_computer(page):
    assert page.hosts and set(page.hosts) == {"127.0.0.1"}


def test_ctrl_c_during_a_simulation_prints_one_line(page):
    """Left running: the page's server is stopped with Ctrl-C after this test (the fixture checks its one line)."""
    if page.preset == "paper":
        page.select_option("#sim-laws", "linear")
    page.fill("#sim-duration", "60")
    page.click("#simulate")
    page.wait_for_function("window.hiirsExplore.progress.length > 0 && window.hiirsExplore.progress.at(-1) > 0",
                           timeout=180_000)
    assert page.evaluate("window.hiirsExplore.job") is not None

