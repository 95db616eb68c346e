"""A rejected sweep leaves no debris; output paths checked first; progress without \\r off a terminal."""

from __future__ import annotations

import io
import textwrap

import pytest

import hiirs.sweep.runner as runner
from hiirs.cli.main import main
from hiirs.errors import ConfigError
from hiirs.output.progress import Progress
from hiirs.sweep.runner import read_csv

SPEC = """
[[parameters]]
key = "components.la.mean_pressure"
values = ["0.1 MPa", "0.3 MPa"]

[metrics]
names = ["bounce_frequency_hz", "heave_acc_rms"]
roads = [{class = "C", speed_kmh = 54}]
n_freq = 40
"""


@pytest.fixture
def spec(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text(textwrap.dedent(SPEC))
    return p


def test_rejected_sweep_leaves_no_parts(tmp_path, spec, capsys, monkeypatch):
    def reject(task):
        raise ConfigError("components.la.mean_pressure", 1, "a valid value")

    monkeypatch.setattr(runner, "evaluate_chunk", reject)
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "o.csv"), "--quiet",
                 "--workers", "1"]) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_bad_pareto_path_refused_before_computing(tmp_path, spec, capsys, monkeypatch):
    (tmp_path / "afile").write_text("x")
    monkeypatch.setattr(runner, "evaluate_chunk", lambda t: pytest.fail("computed"))
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "o.csv"), "--quiet",
                 "--pareto", str(tmp_path / "afile" / "p.png")]) == 2
    assert "--pareto" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "s.toml"]


def test_sweep_csv_has_units_and_provenance(tmp_path, spec):
    out = tmp_path / "o.csv"
    assert main(["sweep", "--spec", str(spec), "--out", str(out), "--quiet", "--workers", "1"]) == 0
    text = out.read_text()
    assert text.startswith("# schema_version")
    header, data, units = read_csv(out, units=True)
    u = dict(zip(header, units))
    assert u["components.la.mean_pressure"] == "Pa" and u["heave_acc_rms"] == "m/s^2"
    assert u["bounce_frequency_hz"] == "Hz" and data.shape == (2, len(header))


def test_progress_off_a_terminal_has_no_carriage_return():
    s = io.StringIO()
    p = Progress(10, stream=s, log_interval=0.0)
    for _ in range(10):
        p.update(1)
    p.close()
    text = s.getvalue()
    assert "\r" not in text and text.endswith("10/10 designs 100.0%" + text.split("100.0%")[-1])
    assert text.count("\n") == 10


def test_progress_on_a_terminal_redraws_in_place():
    s = io.StringIO()
    p = Progress(3, stream=s, tty=True, min_interval=0.0)
    for _ in range(3):
        p.update(1)
    p.close()
    assert s.getvalue().count("\r") == 3 and s.getvalue().count("\n") == 1


def test_a_frequency_grid_beyond_the_memory_limit_is_refused_before_computing(tmp_path, spec, capsys):
    """metrics.n_freq = 1e8 made a worker exhaust the memory and the pool break (BrokenProcessPool)."""
    spec.write_text(spec.read_text().replace("n_freq = 40", "n_freq = 100000000"))
    out = tmp_path / "o.csv"
    assert main(["sweep", "--spec", str(spec), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "metrics.n_freq" in err and "memory limit" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]
