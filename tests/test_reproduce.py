"""The reproduction report: every table, figure and number present, self-contained, deterministic."""

from __future__ import annotations

import json
import math
import re

import pytest

from hiirs.cli.main import main
from hiirs.config import load_config
from hiirs.report import Section, reproduce
from hiirs.report.steps import STEPS

EXPECTED_TABLES = {"assumptions", "table2", "table3", "table3_shapes", "modes_traditional", "table5",
                   "table6", "table7", "power_balance", "calibration_table3", "calibration_local_check",
                   "parameter_ranges", "sensitivity", "validate_linear"}
EXPECTED_FIGURES = {"frf", "figure6", "figure7", "figure8", "figure9", "figure10", "power_vs_load", "power_vs_comfort",
                    "tornado", "circuit"}


def _numbers(obj):
    if isinstance(obj, dict):
        for v in obj.values():
            yield from _numbers(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _numbers(v)
    elif isinstance(obj, float):
        yield obj


@pytest.fixture(scope="module")
def two_runs(reproduced_report, second_reproduced_report):
    """The session's shared run (read-only) and a second run of the same command (in another process)."""
    return reproduced_report, second_reproduced_report


def test_every_table_and_figure_written(reproduced_report):
    out = reproduced_report
    for t in EXPECTED_TABLES:
        assert (out / f"{t}.csv").stat().st_size > 0, t
    for f in EXPECTED_FIGURES:
        assert (out / f"{f}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f
    assert not [p.name for p in out.iterdir() if p.name.endswith(".tmp") or p.name.startswith(".")]


def test_results_complete_and_finite(reproduced_report):
    out = reproduced_report
    res = json.loads((out / "results.json").read_text())
    assert res["failed"] == []
    assert set(res["sections"]) == {key for key, _, _ in STEPS}
    tables = {k for s in res["sections"].values() for k in s["tables"]}
    assert tables == EXPECTED_TABLES
    nums = list(_numbers(res))
    assert len(nums) > 200
    assert all(math.isfinite(x) for x in nums)
    modes = res["sections"]["modes"]["numbers"]["hiirs"]
    assert modes["certificate"]["holds"] is True
    for t in ("table2", "table3", "table5", "table6", "table7"):
        for row in res["sections"][next(k for k, s in res["sections"].items() if t in s["tables"])]["tables"][t]:
            assert row["computed"] is not None and math.isfinite(row["computed"]), (t, row)


def test_html_self_contained(reproduced_report):
    out = reproduced_report
    html = (out / "report.html").read_text()
    srcs = re.findall(r'(?:src|href)="([^"]*)"', html)
    assert srcs, "no figure embedded"
    assert all(s.startswith("data:image/png;base64,") or s.startswith("#") for s in srcs), srcs
    assert html.count("data:image/png;base64,") == len(EXPECTED_FIGURES)
    assert "url(" not in html and "@import" not in html
    md = (out / "report.md").read_text()
    for f in EXPECTED_FIGURES:
        assert f"({f}.png)" in md


def test_two_runs_identical(two_runs):
    a, b = two_runs
    assert (a / "results.json").read_bytes() == (b / "results.json").read_bytes()


def test_failed_analysis_is_reported_and_others_complete(tmp_path):
    def broken(cfg, ctx):
        raise RuntimeError("deliberate failure")

    def fine(cfg, ctx):
        return Section("fine", "Fine", "ok", numbers={"x": 1.0})

    run = reproduce(load_config(), tmp_path, quiet=True,
                    steps=(("broken", "Broken", broken), ("fine", "Fine", fine)))
    assert run.failed == ("broken",)
    res = json.loads((tmp_path / "results.json").read_text())
    assert "deliberate failure" in res["sections"]["broken"]["error"]
    assert res["sections"]["fine"]["numbers"] == {"x": 1.0}
    assert "This analysis failed" in (tmp_path / "report.html").read_text()


def test_cli_exit_code_on_failure(tmp_path, monkeypatch):
    import hiirs.report.steps as steps

    def broken(cfg, ctx):
        raise RuntimeError("deliberate failure")

    monkeypatch.setattr(steps, "STEPS", (("broken", "Broken", broken),))
    assert main(["reproduce", "--out", str(tmp_path), "--quiet"]) == 1
