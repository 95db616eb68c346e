"""Layers of a configuration: which key an inverted band names, and assumptions of a preset chain
that a file drops."""

from __future__ import annotations

import textwrap
import tomllib

import pytest
from numpy.testing import assert_allclose

from hiirs.cli.main import main
from hiirs.config import load_config, load_preset, read_preset, with_overrides
from hiirs.errors import ConfigError

BOTH = "analysis.band_low .. analysis.band_high"


@pytest.mark.parametrize("override, changed, shown", [
    ('analysis.band_low="60 Hz"', "analysis.band_low", "60 Hz .. 50 Hz"),
    ("analysis.band_high=0.4", "analysis.band_high", "0.5 Hz .. 0.4 Hz"),
    ('analysis.band_low="3000 rpm"', "analysis.band_low", "3000 rpm (= 50 Hz) .. 50 Hz"),
])
def test_inverted_band_names_the_key_the_user_set(override, changed, shown):
    for load in (lambda: load_config(None, [override]), lambda: load_preset("paper", [override]),
                 lambda: with_overrides(load_config(), [override])):
        with pytest.raises(ConfigError) as info:
            load()
        assert info.value.key == changed
        assert str(info.value) == f"{BOTH}: got {shown}, expected band_low < band_high (you set {changed})"


def test_inverted_band_in_a_file_over_a_preset_names_the_key_of_the_file(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('base = "paper"\n[analysis]\nband_low = "60 Hz"\n')
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert info.value.key == "analysis.band_low"
    assert "band_low .. analysis.band_high: got 60 Hz .. 50 Hz" in str(info.value)
    with pytest.raises(ConfigError) as info:  # and the --set on top of it is named too
        load_config(path, ["analysis.band_high=55"])
    assert info.value.key == BOTH
    assert str(info.value).endswith("(you set analysis.band_low and analysis.band_high)")


def test_inverted_band_on_the_command_line_is_one_line(capsys):
    assert main(["config", "show", "--set", 'analysis.band_low="60 Hz"']) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "analysis.band_low" in err and "you set analysis.band_low" in err


ONE_CHAIN = """
base = "paper"

[[circuit.chains]]
name = "a"
from = "left_upper"
to = "right_lower"
segments = ["line", "check_valve", "line", "ha", "line", "motor", "line", "la", "line", "check_valve", "line"]

[[circuit.elements]]
name = "right_upper_accumulator"
component = "la"
at = "right_upper"

[[circuit.elements]]
name = "left_lower_accumulator"
component = "la"
at = "left_lower"
"""


def test_a_file_that_drops_a_preset_chain_loads(tmp_path, capsys):
    path = tmp_path / "one.toml"
    path.write_text(textwrap.dedent(ONE_CHAIN))
    cfg = load_config(path)
    keys = [a.key for a in cfg.assumptions]
    preset = read_preset("paper")["assumptions"]
    assert "circuit.chains.1.segments" not in keys  # the preset's, about the chain that is gone
    assert keys == [k for k in preset if k != "circuit.chains.1.segments"]
    assert "circuit.chains.1.segments" not in tomllib.loads(cfg.toml)["assumptions"]
    assert [b.name for b in cfg.network.branches if b.name.startswith("b.")] == []
    # the effective configuration loads again on its own (hiirs config show | hiirs --config -)
    again = with_overrides(cfg, [])
    assert again.toml == cfg.toml
    assert_allclose(again.component("la").mean_pressure, 0.1e6, rtol=1e-15, atol=0)
    assert main(["config", "assumptions", "--config", str(path)]) == 0
    out = capsys.readouterr().out
    assert "circuit.chains.0.segments = " in out and "circuit.chains.1" not in out
    assert out.count("\n    ") == len(preset) - 1


def test_an_assumption_of_the_users_own_file_on_a_missing_key_is_still_an_error(tmp_path):
    path = tmp_path / "one.toml"
    path.write_text(textwrap.dedent(ONE_CHAIN) + '\n[assumptions]\n"circuit.chains.1.segments" = "mine"\n')
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert info.value.key == "assumptions.circuit.chains.1.segments"
    no_base = tomllib.loads(load_config().toml)
    no_base["assumptions"]["vehicle.colour"] = "not a key"
    from hiirs.config import parse_config

    with pytest.raises(ConfigError, match="assumptions.vehicle.colour"):
        parse_config(no_base)


def test_an_override_that_replaces_a_preset_array_drops_its_assumptions():
    chain = ('circuit.chains=[{name = "a", from = "left_upper", to = "right_lower", segments = '
             '["line", "check_valve", "line", "ha", "line", "motor", "line", "la", "line", "check_valve", "line"]}]')
    elements = ('circuit.elements=[{name = "ru", component = "la", at = "right_upper"}, '
                '{name = "ll", component = "la", at = "left_lower"}]')
    for cfg in (load_config(None, [chain, elements]), with_overrides(load_config(), [chain, elements])):
        keys = [a.key for a in cfg.assumptions]
        assert "circuit.chains.0.segments" in keys and "circuit.chains.1.segments" not in keys
