"""Configuration files at the edges: encodings, hints, self-chains, absurd values."""

from __future__ import annotations

import pytest

from hiirs.cli.main import main
from hiirs.config import load_config
from hiirs.config.tree import read_preset
from hiirs.errors import ConfigError


def _err(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


def test_utf8_bom_is_accepted(tmp_path):
    f = tmp_path / "c.toml"
    f.write_bytes(b"\xef\xbb\xbf" + 'base = "paper"\n[vehicle]\nsprung_mass = 1500\n'.encode())
    assert load_config(f).vehicle.sprung_mass == 1500.0


def test_latin1_file_is_one_line_error(tmp_path, capsys):
    f = tmp_path / "c.toml"
    f.write_bytes('base = "paper"\n[meta]\nname = "Bérénice"\n'.encode("latin-1"))
    assert main(["config", "show", "--config", str(f)]) == 2
    err = _err(capsys)
    assert "UTF-8" in err and "line 3" in err


def test_misspelt_key_gets_did_you_mean(capsys):
    assert main(["config", "show", "--set", "vehicle.sprung_mas=1"]) == 2
    err = _err(capsys)
    assert "did you mean 'sprung_mass'" in err and len(err) < 300


def test_missing_value_hints_at_base(tmp_path, capsys):
    f = tmp_path / "c.toml"
    f.write_text(read_preset_text_without("sprung_mass"))
    assert main(["config", "show", "--config", str(f)]) == 2
    assert 'base = "paper"' in _err(capsys)


def read_preset_text_without(field: str) -> str:
    from importlib import resources

    text = resources.files("hiirs.presets").joinpath("paper.toml").read_text("utf-8")
    return "\n".join(ln for ln in text.splitlines() if not ln.startswith(field))


def test_chain_from_a_node_to_itself_rejected():
    start = read_preset("paper")["circuit"]["chains"][0]["from"]
    with pytest.raises(ConfigError, match=r"circuit\.chains\.0\.to"):
        load_config(None, [f'circuit.chains.0.to="{start}"'])


@pytest.mark.parametrize("override", ["vehicle.sprung_mass=1e300", "vehicle.sprung_mass='1e300 kg'"])
def test_absurd_values_rejected(override):
    with pytest.raises(ConfigError, match="physically plausible"):
        load_config(None, [override])


def test_lowercase_road_class_accepted(capsys):
    assert main(["road", "--road-class", "b", "--speed", "72", "--points", "64", "--json"]) == 0
    assert '"road_class": "B"' in capsys.readouterr().out


def test_road_takes_a_speed_list(capsys):
    import json

    assert main(["road", "--road-class", "B", "--speed", "36,72", "--points", "64", "--json",
                 "--suspension", "hiirs"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["speeds_kmh"] == [36.0, 72.0] and [r["speed_kmh"] for r in doc["results"]] == [36.0, 72.0]
