"""Resource guards: sizes checked before allocating, with the option to change named.

"Before allocating" is checked on memory, not on time: the refused call's peak of traced
allocations (numpy's arrays included) stays below ``PEAK_MB``, while each refused request
would need gigabytes. Lazy imports of a first call are not counted: the call is made once
before it is measured.
"""

from __future__ import annotations

import textwrap

import pytest

from hiirs.cli.main import main


PEAK_MB = 50.0


def _one_line(err: str, *needles: str) -> None:
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for n in needles:
        assert n in err, (n, err)


def test_frf_1e8_points_refused_fast(tmp_path, capsys, peak_allocation):
    """Measured after one small run, so that the first import of the modules is not counted."""
    assert main(["frf", "--points", "2", "--out", str(tmp_path / "warm.csv")]) == 0
    (tmp_path / "warm.csv").unlink()
    capsys.readouterr()
    code, peak = peak_allocation(main, ["frf", "--points", "1e8", "--out", str(tmp_path / "x.csv")])
    assert code == 2
    assert peak < PEAK_MB * 1e6, peak
    _one_line(capsys.readouterr().err, "--points", "--max-output", "GB")
    assert list(tmp_path.iterdir()) == []


def test_road_profile_too_long_refused(tmp_path, capsys, peak_allocation):
    argv = ["road-profile", "--road-class", "B", "--length", "1e6", "--dx", "0.001", "--out", str(tmp_path / "r.csv")]
    assert main(argv) == 2                                  # the first call imports
    capsys.readouterr()
    code, peak = peak_allocation(main, argv)
    assert code == 2
    assert peak < PEAK_MB * 1e6, peak
    _one_line(capsys.readouterr().err, "--length", "--dx", "--memory-limit")
    assert list(tmp_path.iterdir()) == []


def test_memory_limit_option(capsys):
    assert main(["road", "--road-class", "B", "--speed", "72", "--memory-limit", "0.000001"]) == 2
    _one_line(capsys.readouterr().err, "--points", "memory limit")


@pytest.mark.parametrize("sampling, key", [
    ('[sampling]\nmethod = "lhs"\nn = 1000000000000000\n', "sampling.n"),
    ('[sampling]\nmethod = "grid"\nn = 100000000\n', "sampling.n"),
])
def test_huge_sweep_refused_before_allocating(tmp_path, capsys, peak_allocation, sampling, key):
    spec = tmp_path / "s.toml"
    spec.write_text(textwrap.dedent("""
        [[parameters]]
        key = "components.la.mean_pressure"
        low = "0.1 MPa"
        high = "0.4 MPa"

        [[parameters]]
        key = "vehicle.sprung_mass"
        low = 1200
        high = 1600
        """) + sampling + '[metrics]\nnames = ["bounce_frequency_hz"]\n')
    argv = ["sweep", "--spec", str(spec), "--out", str(tmp_path / "o.csv"), "--quiet"]
    assert main(argv) == 2                                  # the first call imports
    capsys.readouterr()
    code, peak = peak_allocation(main, argv)
    assert code == 2
    assert peak < PEAK_MB * 1e6, peak
    _one_line(capsys.readouterr().err, key, "fewer designs")
    assert [p.name for p in tmp_path.iterdir()] == ["s.toml"]
