"""The sweep command."""

import textwrap

from hiirs.cli.main import main
from hiirs.sweep.runner import read_csv

SPEC = """
[[parameters]]
key = "components.la.mean_pressure"
values = ["0.1 MPa", "0.3 MPa"]

[[parameters]]
key = "vehicle.sprung_mass"
values = [1300, 1500]

[metrics]
names = ["heave_acc_rms_wk", "roll_acc_rms", "tyre_load[left]_rms", "harvested_power", "bounce_frequency_hz"]
roads = [{class = "C", speed_kmh = 54}]
n_freq = 40
"""


def test_sweep_command_writes_csv_and_png(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text(textwrap.dedent(SPEC))
    out, png = tmp_path / "o.csv", tmp_path / "p.png"
    assert main(["sweep", "--spec", str(spec), "--out", str(out), "--pareto", str(png),
                 "--quiet", "--workers", "1"]) == 0
    header, data = read_csv(out)
    assert data.shape[0] == 4
    assert "bounce_frequency_hz" in header and "pareto_comfort_power" in header
    assert ((data[:, header.index("bounce_frequency_hz")] > 1) & (data[:, header.index("bounce_frequency_hz")] < 3)).all()
    assert png.exists()
    assert "4 designs" in capsys.readouterr().out


def test_bad_spec_is_one_line_exit_2(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text(textwrap.dedent(SPEC).replace("vehicle.sprung_mass", "vehicle.colour"))
    assert main(["sweep", "--spec", str(spec), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "parameters.1.key" in err


def test_a_scheduler_address_that_is_none_is_one_line_exit_2(tmp_path, capsys):
    """``--scheduler bogus``: Dask's address parser raised a ValueError, which ended in a traceback."""
    import pytest

    pytest.importorskip("distributed")
    spec = tmp_path / "s.toml"
    spec.write_text(textwrap.dedent(SPEC))
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "o.csv"), "--scheduler", "bogus",
                 "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("hiirs sweep: error: --scheduler: got 'bogus', expected a "
                                                    "reachable Dask scheduler")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]
