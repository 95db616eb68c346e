"""Every JSON output validates against its schema in schemas/ and carries the schema version."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

jsonschema = pytest.importorskip("jsonschema")

from hiirs.cli.main import main  # noqa: E402

SCHEMAS = Path(__file__).resolve().parents[1] / "schemas"


def _check(doc: dict, name: str) -> None:
    schema = json.loads((SCHEMAS / f"{name}.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(doc, schema)
    assert doc["schema_version"] == "1.0"


@pytest.mark.parametrize("name, argv", [
    ("road", ["road", "--road-class", "C", "--speed", "54,72", "--points", "64", "--json"]),
    ("road", ["road", "--road-class", "C", "--speed", "54", "--points", "64", "--json", "--set",
              "vehicle.sprung_mass=1500"]),
    ("power", ["power", "--road-class", "C", "--speed", "54", "--points", "64", "--json"]),
    ("modes", ["modes", "--json"]),
])
def test_printed_json(capsys, name, argv):
    main(argv)
    _check(json.loads(capsys.readouterr().out), name)


def test_calibrate_save(tmp_path, capsys):
    out = tmp_path / "fit.json"
    assert main(["calibrate", "--params", "la_mean_pressure", "--max-evaluations", "3",
                 "--save", str(out), "--json"]) == 0
    saved = json.loads(out.read_text())
    _check(saved, "calibrate")
    printed = json.loads(capsys.readouterr().out)
    _check(printed, "calibrate")
    assert printed == saved


def test_results_json(reproduced_report):
    """The whole results.json of ``hiirs reproduce`` (the session's shared run)."""
    _check(json.loads((reproduced_report / "results.json").read_text()), "results")


def test_report_results_json(roll_plane_report):
    """``hiirs report --config roll_plane_his --road-class C --speed 72 --quiet`` (the session's shared run)."""
    doc = json.loads((roll_plane_report / "results.json").read_text())
    _check(doc, "results")
    assert doc["failed"] == [] and doc["configuration"] == "roll_plane_his"
    assert doc["provenance"]["command"][:2] == ["hiirs", "report"]
    assert {"modes", "road", "power"} <= set(doc["sections"])


def test_every_json_command_has_a_schema_and_a_test():
    """The README of schemas/ lists every schema file, and each is exercised above."""
    listed = (SCHEMAS / "README.md").read_text()
    tested = {"road", "power", "modes", "calibrate", "results", "statespace",
              "simulate", "validate-linear",   # these two in tests/test_schemas_timedomain.py
              "optimise"}                      # in tests/test_optimise.py
    files = {p.name.removesuffix(".schema.json") for p in SCHEMAS.glob("*.schema.json")}
    assert files == tested
    for name in files:
        assert f"`{name}.schema.json`" in listed
    assert "hiirs report" in listed


def test_statespace_json(tmp_path, capsys):
    out = tmp_path / "model.json"
    assert main(["export", "statespace", "--out", str(out), "--order", "12"]) == 0
    _check(json.loads(out.read_text()), "statespace")
