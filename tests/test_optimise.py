"""``hiirs optimise``: the specification, the search on the statistical linearisation, the front
against a brute-force dominance check, its verification by simulation ensembles, the files, the
schema and the report section."""

from __future__ import annotations

import csv
import json
import textwrap
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pymoo", reason="pymoo is not installed (extra hiirs[optimise])")

from hiirs.cli.main import main  # noqa: E402
from hiirs.config import load_config  # noqa: E402
from hiirs.errors import ConfigError  # noqa: E402
from hiirs.optimise.front import FrontResult, front_document, front_indices, verify_front  # noqa: E402
from hiirs.optimise.search import objectives, run_search, surrogate_columns  # noqa: E402
from hiirs.optimise.spec import load_optimise_spec  # noqa: E402
from hiirs.report.front_section import front_step, read_front  # noqa: E402
from hiirs.report.runner import write_report  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "schemas" / "optimise.schema.json"
SPEC = """\
[[parameters]]
key = "components.motor.load_resistance"
low = "2 ohm"
high = "50 ohm"
scale = "log"

[[parameters]]
key = "components.check_valve.cracking_pressure"
low = "10 kPa"
high = "200 kPa"

[metrics]
names = ["heave_acc_rms_wk", "harvested_power", "travel[left]_rms", "tyre_load[left]_rms"]
roads = [{class = "C", speed_kmh = 72}, {class = "B", speed_kmh = 72}]
n_freq = 128

[simulation]
duration = 0.3
warmup = 0.2
seeds = 2
energy = false
method = "RadauIIA-numba"
rtol = 1e-3
atol = 1e-3

[optimise]
constraints = [{metric = "travel[left]_rms", max = "25 mm"}, {metric = "tyre_load[left]_rms", max = "1.5 kN"}]
population = 6
generations = 1
points = 3
"""


def _write(tmp_path: Path, text: str = SPEC, name: str = "opt.toml") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


@pytest.fixture(scope="module")
def spec(tmp_path_factory):
    return load_optimise_spec(_write(tmp_path_factory.mktemp("spec")), config=load_config("physical_hiirs"))


@pytest.fixture(scope="module")
def search(spec):
    return run_search(spec)


@pytest.fixture(scope="module")
def front(spec, search) -> FrontResult:
    return verify_front(spec, search)


@pytest.mark.parametrize("change, key", [
    ('comfort = "bounce_frequency_hz"', "optimise.comfort"),
    ('comfort = "roll_acc_rms"', "optimise.comfort"),
    ('power = "heave_acc_rms_wk"', "optimise.power"),
    ('road = {class = "D", speed_kmh = 72}', "optimise.road"),
    ('population = 2', "optimise.population"),
    ('tolerance = 1.5', "optimise.tolerance"),
    ('points = 0', "optimise.points"),
    ('colour = "red"', "optimise.colour"),
    ('constraints = [{metric = "travel[left]_rms", max = "25 kg"}]', "optimise.constraints.0.max"),
    ('constraints = [{metric = "travel[nowhere]_rms", max = "25 mm"}]', "optimise.constraints.0.metric"),
])
def test_a_bad_entry_is_named(tmp_path, change, key):
    text = SPEC.replace("[optimise]\n", f"[optimise]\n{change}\n")
    if change.startswith(("population", "points", "constraints")):
        name = change.split(" ")[0]
        text = "\n".join(ln for ln in text.splitlines() if not ln.startswith(f"{name} =")) + f"\n{change}\n"
    with pytest.raises(ConfigError) as err:
        load_optimise_spec(_write(tmp_path, text), config=load_config("physical_hiirs"))
    assert err.value.key == key and "\n" not in str(err.value)


def test_the_surrogate_takes_the_leg_law_and_the_verification_does_not(tmp_path):
    """``metrics.leg_law`` names the search's surrogate; the verifying simulation has the valves themselves."""
    text = SPEC.replace("n_freq = 128\n", 'n_freq = 128\nleg_law = "relay-pulsation"\n')
    s = load_optimise_spec(_write(tmp_path, text), config=load_config("physical_hiirs"))
    assert s.search.leg_law == "relay-pulsation" and s.verify.leg_law == "relay"
    assert s.search.linearisation == "statistical" and s.verify.linearisation == "simulation"
    with pytest.raises(ConfigError) as err:
        load_optimise_spec(_write(tmp_path, text.replace('"relay-pulsation"', '"stick-slip-remnant"')),
                           config=load_config("physical_hiirs"))
    assert err.value.key == "metrics.leg_law" and "\n" not in str(err.value)


def test_the_search_keeps_every_design_with_its_surrogate_values(spec, search):
    n = search.values.shape[0]
    assert spec.population <= n <= spec.population * (spec.generations + 1)
    assert set(search.generation) == set(range(spec.generations + 1))
    # each design's metrics are those of the statistical sweep for that design alone
    for k in (0, n - 1):
        alone = surrogate_columns(spec, search.values[k:k + 1])
        for c, a in alone.items():
            np.testing.assert_allclose(search.columns[c][k], a[0], rtol=1e-12, atol=0)
    comfort, power, violation = objectives(spec, search.columns)
    np.testing.assert_array_equal(comfort, search.comfort)
    lim = {c.metric: c.limit for c in spec.constraints}
    worst = np.max([search.columns[f"{m}@{r.label}"] / v - 1 for m, v in lim.items() for r in spec.search.roads],
                   axis=0)
    finite = np.isfinite(violation)
    np.testing.assert_allclose(violation[finite], np.maximum(worst[finite], 0.0), rtol=1e-12, atol=1e-15)


def test_the_front_is_not_dominated_by_any_feasible_design(search):
    index, rank = front_indices(search, 50)
    assert index.size and np.all(rank >= 1) and np.all(np.diff(search.comfort[index]) >= 0)
    feas = np.flatnonzero(search.feasible)
    for k in index[rank == 1]:        # brute force against every feasible design evaluated
        dom = (search.comfort[feas] <= search.comfort[k]) & (search.power[feas] >= search.power[k]) & \
              ((search.comfort[feas] < search.comfort[k]) | (search.power[feas] > search.power[k]))
        assert not dom.any()
    for k in feas:                    # and every feasible rank-1 candidate is on it
        dom = (search.comfort[feas] <= search.comfort[k]) & (search.power[feas] >= search.power[k]) & \
              ((search.comfort[feas] < search.comfort[k]) | (search.power[feas] > search.power[k]))
        if not dom.any():
            assert np.any(np.all(search.values[index] == search.values[k], axis=1))
    few, _ = front_indices(search, 2)
    assert few.size == 2


def test_each_front_point_is_compared_with_its_ensemble(spec, front):
    m = front.index.size
    assert 1 <= m <= spec.points
    for (metric, road), sur in front.surrogate.items():
        sim = front.simulated[metric, road]
        assert sur.shape == sim.shape == (m + 1,) and np.all(np.isfinite(sim))
        np.testing.assert_allclose(front.difference(metric, road), (sur - sim) / np.abs(sim), rtol=1e-12)
    ok = np.ones(m + 1, dtype=bool)
    for metric in (spec.comfort, spec.power):
        for r in spec.search.roads:
            ok &= np.abs(front.difference(metric, r.label)) <= spec.tolerance
    np.testing.assert_array_equal(front.verified, ok & front.converged)
    trad = front.references["traditional"]["C_72kmh"]
    assert trad["harvested_power"] == 0.0 and 0.3 < trad["heave_acc_rms_wk"] < 3.0
    assert front.references["paper_linear"]["C_72kmh"]["harvested_power"] > 0


def test_the_command_writes_the_folder_and_the_report_shows_it(tmp_path, capsys):
    jsonschema = pytest.importorskip("jsonschema")
    out = tmp_path / "front"
    assert main(["optimise", "--config", "physical_hiirs", "--spec", str(_write(tmp_path)), "--out", str(out),
                 "--points", "2", "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["designs.csv", "front.csv", "front.json", "front.png"]
    doc = json.loads((out / "front.json").read_text("utf-8"))
    jsonschema.validate(doc, json.loads(SCHEMA.read_text("utf-8")))
    assert doc["provenance"]["command"][:2] == ["hiirs", "optimise"] and len(doc["points"]) <= 2
    rows = [r for r in csv.reader((out / "front.csv").read_text("utf-8").splitlines()) if not r[0].startswith("#")]
    assert "heave_acc_rms_wk_simulated_mean@C_72kmh [m/s^2]" in rows[0] and len(rows) == len(doc["points"]) + 1
    report = tmp_path / "report"
    write_report(load_config("physical_hiirs"), report, steps=(("front", "front", front_step(read_front(out))),),
                 title="t", intro="", quiet=True, provenance=None)
    html = (report / "report.html").read_text("utf-8")
    assert "Comfort–energy front" in html and "traditional car rides at" in html
    assert (report / "front.csv").is_file() and (report / "front.png").is_file()


def test_bad_folders_and_a_missing_pymoo_are_one_line(tmp_path, capsys, monkeypatch):
    spec = str(_write(tmp_path))
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["optimise", "--config", "physical_hiirs", "--spec", spec, "--out", str(blocker)]) == 2
    assert main(["report", "--out", str(tmp_path / "r"), "--front", str(tmp_path / "none")]) == 2
    assert main(["optimise", "--config", "paper", "--out", str(tmp_path / "o")]) == 2     # no built-in spec
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda n, *a: None if n == "pymoo" else real(n, *a))
    assert main(["optimise", "--config", "physical_hiirs", "--spec", spec, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 4 and "--out" in err[0] and "--front" in err[1] and "--spec" in err[2]
    assert "pip install 'hiirs[optimise]'" in err[3]
    assert not (tmp_path / "o").exists() and not (tmp_path / "r").exists()


@pytest.mark.parametrize("name, config", [("physical_hiirs", "physical_hiirs"),
                                          ("physical_hiirs_levers", str(ROOT / "examples" / "levers.toml"))])
def test_each_built_in_specification_loads_for_its_configuration(name, config):
    cfg = load_config(config)
    assert cfg.name == name
    s = load_optimise_spec(ROOT / "src" / "hiirs" / "optimise" / "specs" / f"{name}.toml", config=cfg)
    assert s.points >= 20 and s.road.label == "C_72kmh" and len(s.constraints) == 4
    assert s.verify.simulation.seeds and s.verify.linearisation == "simulation"


@pytest.mark.parametrize("argv, option", [(["--population", "2"], "--population"),
                                          (["--verify-duration", "-1"], "--verify-duration"),
                                          (["--verify-seeds", "0"], "--verify-seeds"),
                                          # the archive of every design evaluated, checked before the search
                                          (["--population", "100000000"], "--population"),
                                          (["--generations", "100000000000"], "--generations")])
def test_a_bad_option_is_named_by_the_option(tmp_path, capsys, argv, option):
    assert main(["optimise", "--config", "physical_hiirs", "--spec", str(_write(tmp_path)), "--out",
                 str(tmp_path / "o"), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"hiirs optimise: error: {option}: ")
    assert not (tmp_path / "o").exists()
