"""validate-linear states the simulation's statistical error: windows of one record, or independent seeds."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from hiirs.analysis.validity import validate_linear
from hiirs.cli.main import main
from hiirs.config import build_model, load_config
from hiirs.errors import ConfigError

SHORT = dict(classes=("C",), speeds_kmh=(72.0,), duration=0.6, warmup=0.2, method="RadauIIA-numba")
SCHEMA = Path(__file__).resolve().parents[1] / "schemas" / "validate-linear.schema.json"


@pytest.fixture(scope="module")
def setup():
    cfg = load_config("physical_hiirs")
    return build_model(cfg), cfg


def test_one_record_gives_its_error_from_its_windows(setup):
    model, cfg = setup
    table = validate_linear(model, cfg.road, cfg.analysis.band, **SHORT)
    assert (table.error_method, table.error_samples) == ("windows", 4)
    case = table.cases[0]
    for c in case.comparisons:
        assert np.isfinite(c.time_ci95) and c.time_ci95 > 0
        assert c.resolved == (abs(c.difference) > c.time_ci95)
    doc = table.to_dict()
    assert doc["statistical_error"]["method"] == "windows" and "Student t" in doc["statistical_error"]["interval"]
    assert doc["cases"][0]["time_ci95"]["harvested_power"] == case.comparison("harvested_power").time_ci95
    assert "±95 %" in table.table() and "4 windows of the record" in table.table()


def test_a_record_too_short_for_its_windows_has_no_stated_error(setup):
    model, cfg = setup
    table = validate_linear(model, cfg.road, cfg.analysis.band, classes=("C",), speeds_kmh=(72.0,), duration=0.05,
                            warmup=0.0, windows=20)      # 51 samples: not 20 windows of 4
    case = table.cases[0]
    assert all(math.isnan(c.time_ci95) and not c.resolved for c in case.comparisons)
    assert set(table.to_dict()["cases"][0]["time_ci95"].values()) == {None}


def test_seeds_give_the_mean_and_the_student_interval_of_the_single_runs(setup):
    model, cfg = setup
    both = validate_linear(model, cfg.road, cfg.analysis.band, seed=3, seeds=2, **SHORT).cases[0]
    single = [validate_linear(model, cfg.road, cfg.analysis.band, seed=s, **SHORT).cases[0] for s in (3, 4)]
    for c in both.comparisons:
        x = [s.comparison(c.name).time for s in single]
        np.testing.assert_allclose(c.time, np.mean(x), rtol=1e-12, atol=0)
        np.testing.assert_allclose(c.time_ci95, stats.t.ppf(0.975, 1) * np.std(x, ddof=1) / math.sqrt(2),
                                   rtol=1e-9, atol=1e-12)
        assert c.frequency == single[0].comparison(c.name).frequency


def test_the_json_validates_and_bad_counts_exit_2(tmp_path, capsys):
    jsonschema = pytest.importorskip("jsonschema")
    path = tmp_path / "v.json"
    assert main(["validate-linear", "--road-class", "C", "--speed", "72", "--duration", "0.3", "--warmup", "0.1",
                 "--windows", "3", "--json", str(path), "--quiet"]) == 0
    doc = json.loads(path.read_text("utf-8"))
    jsonschema.validate(doc, json.loads(SCHEMA.read_text("utf-8")))
    assert doc["statistical_error"]["samples"] == 3
    capsys.readouterr()
    for argv, key in ((["--seeds", "0"], "--seeds"), (["--windows", "1"], "--windows")):
        assert main(["validate-linear", "--road-class", "C", "--speed", "72", "--duration", "0.3", *argv,
                     "--json", str(tmp_path / "bad.json")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and key in err and not (tmp_path / "bad.json").exists()


def test_two_workers_give_the_table_of_one(setup):
    """The roads simulated on two processes (the model sent to them pickled) give the same table."""
    model, cfg = setup
    kw = dict(SHORT, speeds_kmh=(36.0, 72.0), duration=0.3, warmup=0.1)
    one = validate_linear(model, cfg.road, cfg.analysis.band, **kw).to_dict()
    two = validate_linear(model, cfg.road, cfg.analysis.band, workers=2, **kw).to_dict()
    for doc in (one, two):
        for case in doc["cases"]:
            case.pop("wall_time_s")
    assert one == two


def test_workers_below_one_are_refused(setup):
    model, cfg = setup
    with pytest.raises(ConfigError) as err:
        validate_linear(model, cfg.road, cfg.analysis.band, workers=0, **SHORT)
    assert err.value.key == "--workers"


def test_windows_shorter_than_the_band_s_lowest_period_are_flagged():
    """Batch means over windows shorter than the period of the band's lower end understate the error
    (the windows are correlated and lack that end): the table and its JSON say so; seeds do not."""
    from dataclasses import replace

    from hiirs.analysis.validity import ValidityTable

    table = ValidityTable("x", 1e6, 16.0, 2.0, 1, 1e-4, 1e3, (), "windows", 4, "RadauIIA", (0.5, 50.0))
    assert table.window_s == 4.0 and table.caveat == "" and "NOTE" not in table.table()
    short = replace(table, duration=1.0)
    assert short.window_s == 0.25 and short.caveat.startswith("windows of 0.25 s are shorter than the period")
    assert short.to_dict()["statistical_error"]["caveat"] == short.caveat
    assert short.to_dict()["statistical_error"]["window_s"] == 0.25 and f"NOTE: {short.caveat}" in short.table()
    seeds = replace(short, error_method="seeds", error_samples=8)
    assert seeds.caveat == "" and seeds.window_s == 1.0
