"""Hostile inputs and outputs: FIFOs, sizes, half-written reports, bounds, messages."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from hiirs.cli.main import main

SRC = Path(__file__).resolve().parents[1] / "src"


def _hiirs(*argv: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """The command line in a subprocess; the timeout is only a safety net against a hang."""
    env = dict(os.environ, PYTHONPATH=str(SRC), MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "hiirs.cli.main", *argv], capture_output=True, text=True,
                          timeout=timeout, env=env)


def _one_line_error(capsys, argv, *words) -> str:
    assert main(list(argv)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, err
    return err


# ----------------------------------------------------------------------------- item 4: FIFOs


@pytest.mark.parametrize("argv, key", [
    (["modes", "--config", "{fifo}"], "--config"),
    (["sweep", "--spec", "{fifo}"], "--spec"),
    (["calibrate", "--target", "{fifo}"], "--target"),
    (["simulate", "--csv", "{fifo}", "--out", "{tmp}/sim"], "--csv"),
])
def test_a_fifo_input_is_refused_before_it_is_opened(tmp_path, argv, key):
    fifo = tmp_path / "in.fifo"
    os.mkfifo(fifo)
    argv = [a.format(fifo=fifo, tmp=tmp_path) for a in argv]
    res = _hiirs(*argv)
    assert res.returncode == 2, res.stderr
    assert res.stderr.count("\n") == 1 and key in res.stderr and "FIFO" in res.stderr, res.stderr
    assert not (tmp_path / "sim").exists()


def test_a_fifo_input_is_refused_in_process(tmp_path, capsys):
    fifo = tmp_path / "c.fifo"
    os.mkfifo(fifo)
    _one_line_error(capsys, ["config", "show", "--config", str(fifo)], "--config", "FIFO")
    _one_line_error(capsys, ["modes", "--config", str(tmp_path)], "--config", "folder")


# ----------------------------------------------------------------------------- item 9: messages


def test_an_unknown_preset_lists_the_presets(capsys):
    _one_line_error(capsys, ["config", "show", "--config", "physical_hirs"], "--config", "physical_hiirs",
                    "full_car_hiirs")


def test_an_unknown_target_lists_the_builtin_targets(capsys):
    _one_line_error(capsys, ["calibrate", "--target", "tabel3"], "--target", "table3", "table7")


def test_a_file_without_base_gets_the_base_hint(tmp_path, capsys):
    cfg = tmp_path / "partial.toml"
    cfg.write_text('[vehicle]\nsprung_mass = "1500 kg"\n', "utf-8")
    _one_line_error(capsys, ["config", "show", "--config", str(cfg)], 'base = "paper"')


# ----------------------------------------------------------------------------- item 5: sizes first


@pytest.mark.parametrize("argv, key", [
    (["locus", "--param", "components.ha.mean_pressure", "--range", "1 MPa", "2 MPa", "--points", "1e9",
      "--out", "{tmp}/l.png"], "--points"),
    (["simulate", "--road-class", "C", "--linear", "--duration", "5000", "--max-output", "1000",
      "--out", "{tmp}/s"], "--duration"),
    (["simulate", "--road-class", "C", "--linear", "--dt", "1e-12", "--out", "{tmp}/s"], "--dt"),
    (["simulate", "--sine", "1", "0.01", "--linear", "--duration", "1e9", "--out", "{tmp}/s"], "--duration"),
    (["validate-linear", "--duration", "1e9"], "--duration"),
    (["validate-linear", "--warmup", "1e9"], "--warmup"),
    (["calibrate", "--global", "--popsize", "1e9"], "--popsize"),
])
def test_sizes_are_checked_before_anything_is_allocated(tmp_path, capsys, argv, key):
    import resource

    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    argv = [a.format(tmp=tmp_path) for a in argv]
    if argv[0] == "calibrate":
        argv[argv.index("1e9")] = "1000000000"
    err = _one_line_error(capsys, argv, key)
    assert "MemoryError" not in err and "out of memory" not in err
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 500_000   # kB: nothing large was allocated
    assert not any(tmp_path.iterdir())


# ----------------------------------------------------------------------------- item 7: validate-linear grid


@pytest.mark.parametrize("duration, warmup", [(0.5, 0.2), (0.7, 0.2), (0.6, 0.1)])
def test_validate_linear_grid_ends_inside_the_span(duration, warmup, capsys):
    assert main(["validate-linear", "--road-class", "B", "--speed", "36", "--duration", str(duration),
                 "--warmup", str(warmup), "--rtol", "1e-3", "--quiet"]) == 0
    assert "harvested_power" in capsys.readouterr().out


# ----------------------------------------------------------------------------- item 8: bounds


@pytest.mark.parametrize("argv, key, words", [
    (["road", "--road-class", "B", "--speed", "1e9"], "--speed", "300 km/h"),
    (["power", "--road-class", "B", "--speed", "1e12"], "--speed", "300 km/h"),
    (["report", "--out", "{tmp}/r", "--speed", "36,1000"], "--speed", "300 km/h"),
    (["validate-linear", "--speed", "400"], "--speed", "300 km/h"),
    (["simulate", "--sine", "1", "0.01", "--linear", "--speed", "500", "--out", "{tmp}/s"], "--speed", "300 km/h"),
    (["simulate", "--sine", "1e6", "0.01", "--linear", "--out", "{tmp}/s"], "--sine", "Hz"),
    (["simulate", "--sine", "1", "5 m", "--linear", "--out", "{tmp}/s"], "--sine", "1 m"),
    (["simulate", "--road-class", "C", "--charge-pressure", "1e12 Pa", "--out", "{tmp}/s"], "--charge-pressure",
     "Pa"),
    (["validate-linear", "--charge-pressure", "1e12 Pa"], "--charge-pressure", "Pa"),
    (["frf", "--f-max", "1e9", "--out", "{tmp}/f.csv"], "--f-max", "Hz"),
    (["road-profile", "--road-class", "B", "--dx", "1e6", "--out", "{tmp}/p.csv"], "--dx", "m"),
])
def test_physical_values_on_the_command_line_have_bounds(tmp_path, capsys, argv, key, words):
    _one_line_error(capsys, [a.format(tmp=tmp_path) for a in argv], key, words)
    assert not any(tmp_path.iterdir())


def test_n_max_above_nyquist_is_an_error_naming_the_limit(tmp_path, capsys):
    _one_line_error(capsys, ["road-profile", "--road-class", "B", "--dx", "0.05", "--n-max", "30",
                             "--out", str(tmp_path / "p.csv")], "--n-max", "Nyquist", "10 cycles/m")
    assert main(["road-profile", "--road-class", "B", "--length", "20", "--n-max", "10",
                 "--out", str(tmp_path / "p.csv")]) == 0


# ----------------------------------------------------------------------------- item 12: one spelling


def test_validate_linear_takes_the_common_option_names_and_the_old_ones(capsys):
    from hiirs.cli.main import build_parser

    parser = build_parser()
    new = parser.parse_args(["validate-linear", "--road-class", "B,C", "--speed", "36"])
    old = parser.parse_args(["validate-linear", "--classes", "B,C", "--speeds", "36"])
    assert (new.classes, new.speeds) == (old.classes, old.speeds) == ("B,C", "36")


def test_modes_png_at_a_fifo_names_png(tmp_path, capsys):
    fifo = tmp_path / "p.fifo"
    os.mkfifo(fifo)
    err = _one_line_error(capsys, ["modes", "--png", str(fifo)], "--png", "FIFO")
    assert "--out" not in err


def test_frf_help_names_the_outputs_as_they_are_written(capsys):
    with pytest.raises(SystemExit):
        main(["frf", "-h"])
    text = " ".join(capsys.readouterr().out.split())
    assert "pressure[<node>], flow[<branch>]" in text and "p[<node>]" not in text


# ----------------------------------------------------------------------------- item 6: reports as a whole


def _cheap_steps(ran: list, out: Path | None = None):
    from hiirs.report.document import Section, Table

    def tables(cfg, ctx):
        ran.append("tables")
        if out is not None:   # something appears in the way while the report is computed
            (out / "table5.csv").mkdir()
        t = Table("table5", "Table 5", ("quantity", "value [1]"), (("a", 1.0),))
        return Section("tables", "Tables", "ok", tables=(t,), numbers={"a": 1.0})

    return (("tables", "Tables", tables),)


@pytest.mark.parametrize("command", ["reproduce", "report"])
@pytest.mark.parametrize("kind", ["folder", "fifo"])
def test_a_report_with_an_unwritable_output_stops_before_computing(tmp_path, capsys, monkeypatch, command, kind):
    import hiirs.report.design as design
    import hiirs.report.steps as steps

    ran: list = []
    monkeypatch.setattr(steps, "STEPS", _cheap_steps(ran))
    monkeypatch.setattr(design, "design_steps", lambda *a, **k: _cheap_steps(ran))
    monkeypatch.setattr("hiirs.cli.cmd_report.design_steps", lambda *a, **k: _cheap_steps(ran))
    out = tmp_path / "rep"
    out.mkdir()
    (out / "table5.csv").mkdir() if kind == "folder" else os.mkfifo(out / "table5.csv")
    err = _one_line_error(capsys, [command, "--out", str(out), "--quiet"], "--out", "table5.csv")
    assert "Traceback" not in err and ran == []
    assert sorted(p.name for p in out.iterdir()) == ["table5.csv"]


def test_a_report_that_fails_late_leaves_nothing_half_written(tmp_path):
    from hiirs.config import load_config
    from hiirs.errors import ConfigError
    from hiirs.report import reproduce

    out = tmp_path / "rep"
    out.mkdir()
    (out / "results.json").write_text("old\n", "utf-8")
    ran: list = []
    with pytest.raises(ConfigError, match="table5.csv"):
        reproduce(load_config(), out, quiet=True, steps=_cheap_steps(ran, out))
    assert ran == ["tables"]
    assert sorted(p.name for p in out.iterdir()) == ["results.json", "table5.csv"]
    assert (out / "results.json").read_text("utf-8") == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]   # no temporary folder left beside it


def test_a_new_report_folder_appears_whole(tmp_path):
    from hiirs.config import load_config
    from hiirs.report import reproduce

    out = tmp_path / "new" / "rep"
    run = reproduce(load_config(), out, quiet=True, steps=_cheap_steps([]))
    assert sorted(p.name for p in out.iterdir()) == sorted(run.files)
    assert sorted(p.name for p in (tmp_path / "new").iterdir()) == ["rep"]
    assert oct(out.stat().st_mode & 0o777) == oct(0o777 & ~_umask())


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


# ----------------------------------------------------------------------------- item 10: units in report CSVs

#: columns of text (names, notes, flags)
TEXT_COLUMNS = {"case", "quantity", "unit", "flag", "mode", "dof", "element", "parameter", "metric", "note",
                "key", "keys", "reason", "parameter_unit", "metric_unit", "car", "class", "node"}
#: columns of one file that hold a configuration's values as written ("0 N*s/m", "1.4", a list)
TEXT_COLUMNS_OF = {"assumptions": {"value"}}


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _csv_stems_with_units(folder: Path) -> set:
    """The CSV files of a folder, each column checked: a unit in its header, a unit column beside it,
    a text column, or values that each carry their unit (no bare number)."""
    import csv
    import io

    from hiirs.output.provenance import split_column

    seen = set()
    for path in sorted(folder.glob("*.csv")):
        lines = [ln for ln in path.read_text("utf-8").splitlines() if not ln.startswith("#")]
        rows = list(csv.reader(io.StringIO("\n".join(lines))))
        names = [split_column(h) for h in rows[0]]
        has_unit_column = any(n in ("unit", "parameter_unit") for n, _ in names)
        for j, (name, unit) in enumerate(names):
            bare = [r[j] for r in rows[1:] if j < len(r) and _is_number(r[j])]
            # a column states its unit in its header, or the rows state theirs in a unit column
            # or in each value ("0 N*s/m")
            text = name in TEXT_COLUMNS or name in TEXT_COLUMNS_OF.get(path.stem, ())
            assert unit is not None or text or has_unit_column or not bare, (path.name, name, bare[:3])
            assert unit is None or "**" not in unit
        seen.add(path.stem)
    return seen


def test_every_report_csv_column_has_a_unit(reproduced_report):
    seen = _csv_stems_with_units(reproduced_report)
    assert {"modes_traditional", "power_balance", "calibration_table3", "calibration_local_check"} <= seen


def test_every_design_report_csv_column_has_a_unit(roll_plane_report):
    assert {"modes", "road", "power", "cornering", "sensitivity"} <= _csv_stems_with_units(roll_plane_report)


def test_units_are_spelt_one_way_in_the_outputs(capsys):
    import json

    assert main(["calibrate", "--params", "leakage_resistance", "--max-evaluations", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["parameters"][0]["unit"] == "Pa*s/m^3"
    assert "**" not in json.dumps(doc)
    assert main(["calibrate", "--params", "leakage_resistance", "--max-evaluations", "2"]) == 0
    out = capsys.readouterr().out
    assert "Pa*s/m^3" in out and "**" not in out
