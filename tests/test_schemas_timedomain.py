"""summary.json of simulate and the validate-linear JSON validate against their schemas;
two identical simulations give byte-identical summaries (the wall time is in timing.json)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

jsonschema = pytest.importorskip("jsonschema")

from hiirs.cli.main import main  # noqa: E402

SCHEMAS = Path(__file__).resolve().parents[1] / "schemas"
SIM = ["simulate", "--sine", "1", "0.01", "--linear", "--duration", "0.2", "--out", "sim"]


def _check(doc: dict, name: str) -> None:
    schema = json.loads((SCHEMAS / f"{name}.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(doc, schema)
    assert doc["schema_version"] == "1.0"


def _simulate(folder: Path, monkeypatch) -> Path:
    folder.mkdir()
    monkeypatch.chdir(folder)
    assert main(SIM) == 0
    return folder / "sim"


def test_simulate_summary_validates_and_two_runs_are_byte_identical(tmp_path, monkeypatch, capsys):
    first = _simulate(tmp_path / "a", monkeypatch)
    second = _simulate(tmp_path / "b", monkeypatch)
    summary = json.loads((first / "summary.json").read_text("utf-8"))
    _check(summary, "simulate")
    assert "wall_time_s" not in json.dumps(summary)
    assert (first / "summary.json").read_bytes() == (second / "summary.json").read_bytes()
    timing = json.loads((first / "timing.json").read_text("utf-8"))
    assert timing["wall_time_s"] > 0 and timing["schema_version"] == "1.0"


def test_validate_linear_json_validates(tmp_path, capsys):
    out = tmp_path / "v.json"
    assert main(["validate-linear", "--road-class", "B", "--speed", "36", "--duration", "0.3", "--warmup", "0.1",
                 "--rtol", "1e-3", "--quiet", "--json", str(out)]) == 0
    doc = json.loads(out.read_text("utf-8"))
    _check(doc, "validate-linear")
    assert doc["units"]["heave_acc_rms"] == "m/s^2"


def test_the_schemas_refuse_what_they_should():
    schema = json.loads((SCHEMAS / "simulate.schema.json").read_text())
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"schema_version": "1.0"}, schema)
    run = schema["properties"]["run"]
    assert run["additionalProperties"] is False and "wall_time_s" not in run["properties"]
