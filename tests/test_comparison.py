"""Tables 5 and 6: structure, exact scalings, paper flags, output files and figures."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from hiirs import paperdata
from hiirs.analysis.comparison import compare, paper_class_ratio_violations
from hiirs.analysis.figures_road import write_road_figures
from hiirs import defaults
from hiirs.numerics.grid import FrequencyGrid, union_band
from hiirs.config import load_config
from hiirs.errors import ConfigError

SPEEDS = (36.0, 72.0, 108.0)


@pytest.fixture(scope="module")
def cfg():
    return load_config()


@pytest.fixture(scope="module")
def comp(cfg):
    return compare(cfg, f=FrequencyGrid.from_band(union_band(cfg.analysis.band, defaults.get("road.peak_band")), 2000))


def test_table_shapes(comp):
    assert len(comp.table5.rows) == 2 * 3 * 4 + 3 * 2
    assert len(comp.table6.rows) == 2 * 3 * 4 + 3 * 2
    assert len(comp.responses) == 2 * 2 * 3


def test_class_ratio_rows_are_exactly_two(comp):
    for v in SPEEDS:
        for q in ("heave_acc_rms", "roll_acc_rms"):
            row = comp.cell("table5", f"{q}_C/B", "hiirs", "C/B", v)
            np.testing.assert_allclose(row["computed"], 2.0, rtol=1e-12, atol=0)


def test_paper_class_ratio_flags():
    viol = paper_class_ratio_violations()
    flagged = {k for k, (_, bad) in viol.items() if bad}
    assert flagged == {("heave_acc_rms", 36.0), ("heave_acc_rms", 72.0), ("roll_acc_rms", 36.0),
                       ("roll_acc_rms", 72.0)}
    np.testing.assert_allclose(viol[("heave_acc_rms", 72.0)][0], 4.0, rtol=1e-12, atol=0)
    np.testing.assert_allclose(viol[("roll_acc_rms", 108.0)][0], 0.2059 / 0.1029, rtol=1e-12, atol=0)


def test_flags_in_table5(comp):
    for v, q in ((36.0, "heave_acc_rms"), (72.0, "roll_acc_rms")):
        assert "violates" in comp.cell("table5", f"{q}_C/B", "hiirs", "C/B", v)["flag"]
    assert comp.cell("table5", "heave_acc_rms_C/B", "hiirs", "C/B", 108.0)["flag"] == ""


def test_reference_values_side_by_side(comp):
    row = comp.cell("table5", "heave_acc_rms", "hiirs", "C", 72.0)
    assert row["paper"] == paperdata.TABLE5[("C", 72.0)]["heave_acc_rms"]
    np.testing.assert_allclose(row["rel_diff"], row["computed"] / row["paper"] - 1, rtol=1e-14, atol=0)
    trow = comp.cell("table6", "roll_acc_rms", "traditional", "B", 108.0)
    assert trow["paper"] == paperdata.TABLE6[("traditional", 108.0)]["roll_acc_rms"]
    # the HIIRS rows of Table 6 repeat the Class-B rows of Table 5
    for v in SPEEDS:
        for q in paperdata.TABLE56_QUANTITIES:
            assert comp.cell("table6", q, "hiirs", "B", v)["computed"] == \
                comp.cell("table5", q, "hiirs", "B", v)["computed"]


def test_reduction_rows(comp):
    r = comp.cell("table6", "heave_acc_rms_reduction_pct", "hiirs vs traditional", "B", 72.0)
    np.testing.assert_allclose(r["paper"], 100 * (0.0342 - 0.0120) / 0.0342, rtol=1e-12, atol=0)
    np.testing.assert_allclose(r["paper"], 64.91, rtol=0, atol=5e-3)
    h = comp.responses[("hiirs", "B", 72.0)].heave_acc_rms
    t = comp.responses[("traditional", "B", 72.0)].heave_acc_rms
    np.testing.assert_allclose(r["computed"], 100 * (t - h) / t, rtol=1e-12, atol=0)
    roll = comp.cell("table6", "roll_acc_rms_reduction_pct", "hiirs vs traditional", "B", 72.0)
    np.testing.assert_allclose(roll["paper"], 11.01, rtol=0, atol=5e-3)
    assert "12.38" in roll["flag"] and "11.21" in roll["flag"]
    assert "64.62" in comp.cell("table6", "heave_acc_rms_reduction_pct", "hiirs vs traditional", "B", 108.0)["flag"]


def test_undamped_traditional_frequencies(cfg, comp):
    left = cfg.vehicle.left
    k_s = cfg.traditional.spring_stiffness
    k_eq = k_s * left.tyre_stiffness / (k_s + left.tyre_stiffness)
    roll = math.sqrt(2 * left.half_track**2 * k_eq / cfg.vehicle.roll_inertia) / (2 * math.pi)
    np.testing.assert_allclose(roll, 2.04, rtol=0, atol=5e-3)
    np.testing.assert_allclose(comp.traditional_undamped_hz["roll"], roll, rtol=1e-2, atol=0)


def test_csv_and_markdown(comp, tmp_path):
    path = tmp_path / "table5.csv"
    comp.table5.write_csv(path)
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(comp.table5.rows)
    np.testing.assert_allclose(float(rows[2]["computed"]), comp.table5.to_records()[2]["computed"],
                               rtol=1e-9, atol=0)
    assert rows[2]["quantity"] == "heave_acc_rms"
    assert not list(tmp_path.glob(".*.tmp"))
    md = comp.table6.to_markdown()
    assert md.count("\n| ") == len(comp.table6.rows) + 1
    assert "Table 6" in md


def test_bad_arguments(cfg):
    with pytest.raises(ConfigError):
        compare(cfg, speeds_kmh=(0.0,))
    with pytest.raises(ConfigError):
        compare(cfg, classes=("Q",))
    with pytest.raises(ConfigError):
        compare(cfg, classes=("C",))


def test_figures_written(cfg, tmp_path):
    paths = write_road_figures(cfg, tmp_path, f=FrequencyGrid.from_band(union_band(cfg.analysis.band, defaults.get("road.peak_band")), 200))
    assert sorted(paths) == ["figure7", "figure8", "figure9"]
    for p in paths.values():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
