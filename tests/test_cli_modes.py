"""``hiirs modes``: table, JSON content, PNG and exit codes."""

from __future__ import annotations

import dataclasses
import json

import hiirs.cli.cmd_modes as cmd_modes
from hiirs.cli.main import main

LABELS = {"bounce", "roll", "wheel hop synchronous", "wheel hop oppositional"}


def test_json_content(capsys):
    assert main(["modes", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert {m["label"] for m in d["modes"]} == LABELS
    c = d["certificate"]
    assert c["holds"] is True and c["expected"] == c["found"] == 4 and c["moved"] is False
    for m in d["modes"]:
        assert set(m["eigenvalue"]) == {"re", "im"} and m["eigenvalue"]["im"] > 0
        assert 0 < m["damping_ratio"] < 1
        assert max(abs(complex(z["re"], z["im"])) for z in m["shape"].values()) == 1.0
    assert d["suspension"] == "hiirs"
    assert d["singular_points"] and d["real_eigenvalues"]


def test_table_and_png(capsys, tmp_path):
    png = tmp_path / "map.png"
    assert main(["modes", "--png", str(png)]) == 0
    out = capsys.readouterr().out
    assert "certificate: holds" in out and "bounce" in out and "wheel hop oppositional" in out
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_traditional(capsys):
    assert main(["modes", "--suspension", "traditional", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["method"] == "polynomial" and {m["label"] for m in d["modes"]} == LABELS


def test_set_override_changes_modes(capsys):
    assert main(["modes", "--json"]) == 0
    base = json.loads(capsys.readouterr().out)
    assert main(["modes", "--json", "--set", "vehicle.sprung_mass=1600 kg"]) == 0
    heavy = json.loads(capsys.readouterr().out)
    f = {m["label"]: m["frequency_hz"] for m in base["modes"]}
    g = {m["label"]: m["frequency_hz"] for m in heavy["modes"]}
    assert g["bounce"] < f["bounce"]


def test_bad_input_exit_2(capsys):
    assert main(["modes", "--set", "vehicle.sprung_mass=-5 kg"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err


def test_uncertified_exit_1_with_warning(capsys, monkeypatch):
    real = cmd_modes.modal_analysis

    def broken(system, *a, **k):
        res = real(system, *a, **k)
        cert = dataclasses.replace(res.certificate, holds=False, note="forced failure")
        return dataclasses.replace(res, certificate=cert)

    monkeypatch.setattr(cmd_modes, "modal_analysis", broken)
    assert main(["modes", "--json"]) == 1
    cap = capsys.readouterr()
    assert "WARNING" in cap.err and "NOT certified" in cap.err
    assert json.loads(cap.out)["certificate"]["holds"] is False
    assert main(["modes"]) == 1
    cap = capsys.readouterr()
    assert "DOES NOT HOLD" in cap.out and "WARNING" in cap.err


def test_a_region_where_the_determinant_overflows_is_refused_in_one_line(capsys):
    """Far into the left half-plane a line's cosh γ overflows: the count cannot hold there. That region used to
    run into an O(n²) merge of millions of the lines' singular points (``-1e9``: no end) or a LinAlgError."""
    for region in ("-1e9,0,0,1e9", "-1e7,0,0.5,188.5", "-3e5,0,0.5,188.5"):
        assert main(["modes", f"--region={region}"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "region" in err and "determinant is finite" in err, err
    # the pool's region task (``--rigorous`` solves it in a worker) refuses it alike
    assert main(["modes", "--rigorous", "--region=-1e7,0,0.5,188.5"]) == 2
    assert "determinant is finite" in capsys.readouterr().err
