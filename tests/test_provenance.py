"""Provenance on every output: version, configuration and its hash, overrides, command, schema."""

from __future__ import annotations

import json

import pytest

from hiirs.cli.main import main
from hiirs.config import load_config
from hiirs.output import column, from_config, split_column, unit_text

OVERRIDE = "vehicle.sprung_mass=1500"


def test_csv_header_carries_provenance_and_units(tmp_path):
    out = tmp_path / "x.csv"
    assert main(["frf", "--points", "4", "--set", OVERRIDE, "--out", str(out)]) == 0
    lines = out.read_text().splitlines()
    comments = {ln[2:].split(": ", 1)[0]: json.loads(ln.split(": ", 1)[1]) for ln in lines if ln.startswith("#")}
    assert comments["overrides"] == [OVERRIDE] and comments["configuration"] == "paper"
    assert comments["schema_version"] == "1.0" and len(comments["config_sha256"]) == 64
    assert comments["command"][:2] == ["hiirs", "frf"]
    header = lines[len(comments)].split(",")
    assert all(split_column(h)[1] is not None for h in header)


def test_json_carries_provenance(capsys):
    assert main(["road", "--road-class", "B", "--speed", "72", "--points", "64", "--json",
                 "--set", OVERRIDE]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["schema_version"] == "1.0"
    assert doc["provenance"]["overrides"] == [OVERRIDE]


def test_hash_is_of_the_effective_configuration():
    a = from_config(load_config())
    b = from_config(load_config(None, [OVERRIDE]))
    c = from_config(load_config(None, ["vehicle.sprung_mass='1500 kg'"]))
    assert a.config_sha256 != b.config_sha256 and b.config_sha256 != c.config_sha256
    assert from_config(load_config()).config_sha256 == a.config_sha256


def test_figure_title_and_png_carry_the_override(tmp_path, monkeypatch):
    import hiirs.cli.cmd_frf as cmd

    titles = []
    real = cmd.plot_frf
    monkeypatch.setattr(cmd, "plot_frf", lambda *a, **k: (titles.append(k["title"]), real(*a, **k)))
    png = tmp_path / "x.png"
    assert main(["frf", "--points", "4", "--set", OVERRIDE, "--out", str(tmp_path / "x.csv"),
                 "--png", str(png)]) == 0
    assert OVERRIDE in titles[0]
    data = png.read_bytes()
    assert b"hiirs-provenance" in data and OVERRIDE.encode() in data


def test_report_shows_the_override_at_the_top(tmp_path, monkeypatch):
    import hiirs.report.steps as steps

    monkeypatch.setattr(steps, "STEPS", steps.STEPS[:1])
    out = tmp_path / "r"
    assert main(["reproduce", "--quiet", "--out", str(out), "--set", OVERRIDE]) == 0
    md = (out / "report.md").read_text()
    head = md.split("\n## ")[0]
    assert OVERRIDE in head
    res = json.loads((out / "results.json").read_text())
    assert res["provenance"]["overrides"] == [OVERRIDE] and res["schema_version"] == "1.0"
    assert str(out) not in json.dumps(res["provenance"])  # the output folder is not part of it


def test_two_runs_into_two_folders_give_identical_results(tmp_path, monkeypatch):
    import hiirs.report.steps as steps

    monkeypatch.setattr(steps, "STEPS", steps.STEPS[:1])
    for d in ("a", "b"):
        assert main(["reproduce", "--quiet", "--out", str(tmp_path / d), "--set", OVERRIDE]) == 0
    assert (tmp_path / "a" / "results.json").read_bytes() == (tmp_path / "b" / "results.json").read_bytes()


def test_config_diff_shows_the_override(capsys):
    assert main(["config", "diff", "--set", OVERRIDE]) == 0
    out = capsys.readouterr().out
    assert "vehicle.sprung_mass: '1400 kg' -> 1500" in out and "1 difference" in out


@pytest.mark.parametrize("unit, text", [("Pa*s/m**3", "Pa*s/m^3"), ("m/s**2", "m/s^2"), ("", "1"),
                                         ("Pa * s / m ** 3", "Pa*s/m^3")])
def test_one_spelling_of_each_unit(unit, text):
    assert unit_text(unit) == text
    assert split_column(column("x[left]_rms", unit)) == ("x[left]_rms", text)
