"""``hiirs circuit``: the schematic names every element and node of the configuration, for
every preset and a small custom circuit, as SVG text in one group each; bad input leaves nothing."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

import hiirs
from hiirs.cli.main import main
from hiirs.config import PRESETS

SVG = "{http://www.w3.org/2000/svg}"

CUSTOM = """
base = "paper"

[meta]
name = "tiny"
description = "One cylinder pair joined through a check valve to an accumulator hub"

[components.cv]
type = "check_valve"
law = "linear"
resistance = "5e8 Pa*s/m^3"
discharge_coefficient = 0.7
orifice_area = "30 mm^2"
cracking_pressure = "30 kPa"
reverse_conductance = "1e-12 m^3/(s*Pa)"
regularisation = "10 kPa"
operating_pressure_drop = "530 kPa"

[components.hose]
type = "compliance"
volume = "0.05 L"
bulk_modulus = "500 MPa"

[circuit]
nodes = ["hub"]

[[circuit.chains]]
name = "in"
from = "left_upper"
to = "hub"
segments = ["line", "cv", "line"]

[[circuit.chains]]
name = "out"
from = "hub"
to = "right_lower"
segments = ["check_valve", "line"]

[[circuit.chains]]
name = "cross"
from = "right_upper"
to = "left_lower"
segments = ["line", "motor", "line"]

[[circuit.elements]]
name = "hub_accumulator"
component = "ha"
at = "hub"

[[circuit.elements]]
name = "hub_hose"
component = "hose"
at = "hub"
"""


def _groups(path) -> dict:
    root = ET.parse(path).getroot()
    return {g.get("id"): g for g in root.iter(f"{SVG}g") if g.get("id")}


def _check_names(path, cfg) -> None:
    ids = _groups(path)
    net = cfg.network
    wanted = [("element", b.name) for b in net.branches] + [("element", s.name) for s in net.shunts] + \
             [("node", n) for n in net.all_nodes]
    for kind, name in wanted:
        g = ids.get(f"{kind}:{name}")
        assert g is not None, f"no group {kind}:{name}"
        assert name in [t.text for t in g.iter(f"{SVG}text")], f"{kind}:{name} has no text naming it"
    for ch in cfg.chambers:
        assert f"cylinder:{ch.cylinder}" in ids and f"strut:{ch.cylinder}" in ids
    assert not [i for i in ids if "~" in i]


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_every_preset_names_every_element_and_node(tmp_path, capsys, preset):
    out = tmp_path / "c.svg"
    assert main(["circuit", "--config", preset, "--out", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    _check_names(out, hiirs.load_config(preset))
    assert "hiirs-provenance" in out.read_text()


def test_custom_circuit_and_png(tmp_path):
    toml = tmp_path / "tiny.toml"
    toml.write_text(CUSTOM)
    svg, png = tmp_path / "tiny.svg", tmp_path / "tiny.png"
    assert main(["circuit", "--config", str(toml), "--out", str(svg)]) == 0
    cfg = hiirs.load_config(str(toml))
    _check_names(svg, cfg)
    ids = _groups(svg)
    assert {"element:in.2", "element:hub_hose", "element:cross.2", "node:hub"} <= set(ids)
    assert main(["circuit", "--config", str(toml), "--out", str(png)]) == 0
    data = png.read_bytes()
    assert data.startswith(b"\x89PNG") and b"hiirs-provenance" in data


@pytest.mark.parametrize("argv", [["--out", "{d}/c.pdf"], ["--out", "{d}/c.svg", "--config", "no_such_preset"],
                                  ["--out", "{d}/sub/"]])
def test_bad_input_is_one_line_and_leaves_nothing(tmp_path, capsys, argv):
    code = main(["circuit", *[a.format(d=tmp_path) for a in argv]])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "error" in err
    assert not list(tmp_path.iterdir())


def test_unwritable_folder(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        code = main(["circuit", "--out", str(locked / "c.svg")])
        err = capsys.readouterr().err
        if code == 0:                      # running as root: the folder is writable anyway
            pytest.skip("the folder is writable by this user")
        assert code == 2 and err.count("\n") == 1
        assert not list(locked.iterdir())
    finally:
        locked.chmod(0o700)
