"""Notebook and data-ecosystem views of the results: _repr_html_, to_dataframe, to_xarray, Parquet."""

from __future__ import annotations

import json
import sys
import textwrap

import numpy as np
import pytest

import hiirs
from hiirs.energy import energy_balance, mean_power, power_spectra
from hiirs.errors import HiirsError
from hiirs.output import html
from hiirs.output.frames import MissingDependencyError, require
from hiirs.road import IsotropicCoherence, RoadSpectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.road.tracks import wheel_positions_psd
from hiirs.sweep import build_batch

F = np.geomspace(0.5, 50.0, 120)


@pytest.fixture(scope="module")
def paper():
    cfg = hiirs.load_config()
    return cfg, hiirs.build_system(cfg)


@pytest.fixture(scope="module")
def frf(paper):
    return hiirs.frequency_response(paper[1], 2j * np.pi * F)


@pytest.fixture(scope="module")
def spectra(paper):
    cfg, car = paper
    road, coh = RoadSpectrum.iso8608("C"), IsotropicCoherence(cfg.road.track, cfg.road.waviness)
    return power_spectra(car, F, wheel_positions_psd(car.mechanics, road, coh, kmh_to_ms(72.0), F))


@pytest.fixture(scope="module")
def road(paper):
    cfg, car = paper
    coh = IsotropicCoherence(cfg.road.track, cfg.road.waviness)
    return hiirs.road_response(car, RoadSpectrum.iso8608("B"), coh, kmh_to_ms(72.0), F, band=cfg.analysis.band)


def _no_pyplot_figures():
    pyplot = sys.modules.get("matplotlib.pyplot")
    return pyplot is None or pyplot.get_fignums() == []


def _is_html(text: str, title: str) -> None:
    assert text.startswith('<div class="hiirs-result">') and text.endswith("</div>")
    assert f"<strong>{title}" in text
    assert _no_pyplot_figures()


# ----------------------------------------------------------------------------- the helper

def test_table_escapes_every_cell_and_heading():
    text = html.table([("<b>x</b>", "a & b", 1.5, None, True)], header=("<k>", "v"), caption="c<d")
    assert "&lt;b&gt;x&lt;/b&gt;" in text and "a &amp; b" in text and "<b>" not in text
    assert "&lt;k&gt;" in text and "c&lt;d" in text
    assert "<td>1.5</td>" in text and "<td>—</td>" in text and "<td>yes</td>" in text


def test_number_spelling():
    assert html.number(0.123456789) == "0.123457"
    assert html.number(float("nan")) == "NaN"
    assert html.number(np.array([1.0, 2.0])) == "[1, 2]"
    assert html.number(np.arange(20.0)).startswith("array (20,)")


def test_block_escapes_its_title():
    assert "<strong>a&lt;b</strong>" in html.block("a<b", "<p>x</p>")


# ----------------------------------------------------------------------------- FrequencyResponse

def test_frequency_response_html(frf):
    text = frf._repr_html_()
    _is_html(text, "FrequencyResponse")
    k = frf.dof_names.index("y_b")
    mag = np.abs(frf.displacement[:, k, :])
    assert f"<td>{html.number(float(mag.max()))}</td>" in text
    assert "data:image/png;base64," in text and f"{len(F)}, 0.5 .. 50 Hz" in text


def test_frequency_response_to_xarray(frf):
    pytest.importorskip("xarray")
    ds = frf.to_xarray()
    assert ds["displacement"].dims == ("frequency", "dof", "road")
    assert list(ds["dof"].values) == list(frf.dof_names)
    np.testing.assert_allclose(ds["frequency"].values, F, rtol=1e-12, atol=0)
    np.testing.assert_allclose(ds["displacement"].values, frf.displacement, rtol=0, atol=0)
    np.testing.assert_allclose(ds["node_pressure"].sel(node="left_upper").values, frf.pressure("left_upper"),
                               rtol=0, atol=0)
    np.testing.assert_allclose(ds["branch_inlet_flow"].sel(branch="a.6").values, frf.flow("a.6"),
                               rtol=0, atol=0)
    assert ds["node_pressure"].attrs["units"] == "Pa/m"
    assert "node" not in frf.to_xarray(hydraulics=False).dims


def test_batched_frequency_response(paper):
    pytest.importorskip("xarray")
    cfg, _ = paper
    batch = build_batch(cfg, ["vehicle.sprung_mass"], [[1300.0], [1400.0], [1500.0]])
    h = hiirs.frequency_response(batch.system, 2j * np.pi * F[:20])
    ds = h.to_xarray()
    assert ds["displacement"].dims == ("frequency", "design", "dof", "road")
    assert ds.sizes["design"] == 3
    np.testing.assert_allclose(ds["displacement"].isel(design=2).values, h.displacement[:, 2], rtol=0, atol=0)
    text = h._repr_html_()
    _is_html(text, "FrequencyResponse")
    assert "<td>designs</td><td>3</td>" in text and "peaks (design 0)" in text


# ----------------------------------------------------------------------------- RoadResponse

def test_road_response_html(road):
    text = road._repr_html_()
    _is_html(text, "RoadResponse")
    assert f"<td>{html.number(road.heave_acc_rms)}</td>" in text
    assert f"<td>{html.number(road.rms['travel[left]'])}</td>" in text and "<td>m/s^2</td>" in text
    assert "72 km/h" in text and "data:image/png;base64," in text


def test_road_response_frames(road):
    pytest.importorskip("pandas")
    df = road.to_dataframe()
    assert list(df.index) == list(road.rms)
    np.testing.assert_allclose(df.loc["heave_acc", "rms"], road.heave_acc_rms, rtol=0, atol=0)
    assert df.loc["heave_acc", "unit"] == "m/s^2" and df.loc["tyre_load[left]", "unit"] == "N"
    assert df.attrs["speed_m_s"] == pytest.approx(20.0, rel=1e-12, abs=0)
    pytest.importorskip("xarray")
    ds = road.to_xarray()
    np.testing.assert_allclose(ds["roll_acc"].values, road.psd["roll_acc"], rtol=0, atol=0)
    assert ds["heave_acc"].attrs["units"] == "(m/s^2)^2/Hz"
    assert ds["heave_acc"].attrs["rms"] == pytest.approx(road.heave_acc_rms, rel=0, abs=0)


# ----------------------------------------------------------------------------- power and energy

def test_power_result(spectra):
    p = mean_power(spectra, (0.5, 50.0))
    text = p._repr_html_()
    _is_html(text, "PowerResult")
    assert f"<td>{html.number(p.total_harvested)}</td>" in text
    assert f"<td>{html.number(p.categories['valves'])}</td>" in text
    pytest.importorskip("pandas")
    df = p.to_dataframe()
    np.testing.assert_allclose(df.loc[("total", "harvested"), "value"], p.total_harvested, rtol=0, atol=0)
    np.testing.assert_allclose(df.loc[("harvested", "a.6"), "value"], p.harvested[0], rtol=0, atol=0)
    assert df.loc[("efficiency", "load / road input"), "unit"] == "1"
    assert df.loc[("category", "valves"), "unit"] == "W"


def test_batched_power_result(paper):
    pytest.importorskip("pandas")
    cfg, _ = paper
    batch = build_batch(cfg, ["components.motor.load_resistance"], [[5.0], [20.0]])
    f = np.geomspace(0.5, 50.0, 30)
    sp = power_spectra(batch.system, f, wheel_positions_psd(
        batch.system.mechanics, RoadSpectrum.iso8608("C"),
        IsotropicCoherence(cfg.road.track, cfg.road.waviness), 20.0, f))
    p = mean_power(sp, (0.5, 50.0))
    df = p.to_dataframe()
    assert df.index.names == ["design", "group", "name"]
    np.testing.assert_allclose([df.loc[(d, "total", "harvested"), "value"] for d in (0, 1)],
                               p.total_harvested, rtol=0, atol=0)
    _is_html(p._repr_html_(), "PowerResult")


def test_energy_balance(spectra):
    eb = energy_balance(spectra, (0.5, 50.0))
    text = eb._repr_html_()
    _is_html(text, "EnergyBalance")
    assert f"<td>{html.number(eb.total_input)}</td>" in text and "data:image/png;base64," in text
    pytest.importorskip("pandas")
    df = eb.to_dataframe()
    np.testing.assert_allclose(df["input_density"].to_numpy(), eb.input_density, rtol=0, atol=0)
    assert df.attrs["units"]["relative_error"] == "1"
    pytest.importorskip("xarray")
    ds = eb.to_xarray()
    np.testing.assert_allclose(ds["dissipated_density"].values, eb.dissipated_density, rtol=0, atol=0)
    assert ds.attrs["total_input_w"] == pytest.approx(eb.total_input, rel=0, abs=0)


# ----------------------------------------------------------------------------- Config

def test_config_html_escapes_and_lists_assumptions(paper):
    cfg = hiirs.with_overrides(paper[0], ['meta.name="a<b & c"'])
    text = cfg._repr_html_()
    _is_html(text, "Config a&lt;b &amp; c")
    assert "a<b" not in text
    assert "<td>vehicle.sprung_mass</td><td>1400 kg</td>" in text
    assert f"assumptions ({len(cfg.assumptions)})" in text
    assert "<td>As the left tyre.</td>" in text


def test_config_to_dataframe(paper):
    pytest.importorskip("pandas")
    df = paper[0].to_dataframe()
    assert df.loc["vehicle.sprung_mass", "value"] == "1400 kg"
    assert df.loc["vehicle.right.tyre_damping", "assumption"] == "As the left tyre."
    assert len(df) > 50 and not any(k.startswith("assumptions") for k in df.index)


# ----------------------------------------------------------------------------- sweeps

SPEC = """
[[parameters]]
key = "components.motor.load_resistance"
values = ["5 ohm", 10, 20]

[metrics]
names = ["heave_acc_rms", "harvested_power"]
roads = [{class = "C", speed_kmh = 54}]
n_freq = 24
"""


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    from hiirs.sweep.runner import run_sweep
    from hiirs.sweep.spec import load_spec

    tmp = tmp_path_factory.mktemp("sweep")
    spec = tmp / "s.toml"
    spec.write_text(textwrap.dedent(SPEC))
    return run_sweep(load_spec(spec), out=tmp / "o.csv", workers=1, quiet=True)


def test_sweep_result_html(sweep):
    text = sweep._repr_html_()
    _is_html(text, "SweepResult")
    assert "<td>designs</td><td>3</td>" in text and "harvested_power" in text


def test_sweep_result_to_dataframe(sweep):
    pytest.importorskip("pandas")
    from hiirs.sweep.runner import read_csv

    header, values = read_csv(sweep.path)
    df = sweep.to_dataframe()
    assert df.index.name == "design" and list(df.index) == [0, 1, 2]
    np.testing.assert_allclose(df["harvested_power"].to_numpy(), values[:, header.index("harvested_power")],
                               rtol=0, atol=0)
    assert df.attrs["units"]["harvested_power"] == "W"
    assert df.attrs["units"]["components.motor.load_resistance"] == "ohm"


def test_sweep_parquet(sweep, tmp_path):
    pd = pytest.importorskip("pandas")
    pq = pytest.importorskip("pyarrow.parquet")
    out = tmp_path / "o.parquet"
    sweep.to_parquet(out)
    back = pd.read_parquet(out)
    np.testing.assert_allclose(back["heave_acc_rms"].to_numpy(), sweep.to_dataframe()["heave_acc_rms"].to_numpy(),
                               rtol=0, atol=0)
    meta = pq.read_schema(out).metadata
    assert json.loads(meta[b"hiirs-units"])["heave_acc_rms"] == "m/s^2"
    assert [p.name for p in tmp_path.iterdir()] == ["o.parquet"]  # no temporary file left


def test_sweep_command_parquet(tmp_path, capsys):
    pytest.importorskip("pyarrow")
    pd = pytest.importorskip("pandas")
    from hiirs.cli.main import main

    spec = tmp_path / "s.toml"
    spec.write_text(textwrap.dedent(SPEC))
    out = tmp_path / "o.parquet"
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "o.csv"), "--parquet", str(out),
                 "--quiet", "--workers", "1"]) == 0
    assert "Parquet -> " in capsys.readouterr().out
    import pyarrow.parquet as pq

    prov = json.loads(pq.read_schema(out).metadata[b"hiirs-provenance"])
    assert prov["command"][:2] == ["hiirs", "sweep"]
    assert len(pd.read_parquet(out)) == 3


def test_sweep_command_without_pyarrow_fails_before_computing(tmp_path, capsys, monkeypatch):
    import hiirs.output.frames as frames
    from hiirs.cli.main import main

    real = frames.importlib.import_module

    def fake(name, *a):
        if name.startswith("pyarrow"):
            raise ImportError(name)
        return real(name, *a)

    monkeypatch.setattr(frames.importlib, "import_module", fake)
    spec = tmp_path / "s.toml"
    spec.write_text(textwrap.dedent(SPEC))
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "o.csv"), "--parquet",
                 str(tmp_path / "o.parquet"), "--quiet", "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'hiirs[io]'" in err and "pyarrow" in err
    assert list(tmp_path.iterdir()) == [spec]


# ----------------------------------------------------------------------------- missing packages

def test_missing_package_is_one_clear_line(frf, monkeypatch):
    import hiirs.output.frames as frames

    def fake(name, *a):
        raise ImportError(name)

    monkeypatch.setattr(frames.importlib, "import_module", fake)
    with pytest.raises(MissingDependencyError) as info:
        frf.to_xarray()
    assert isinstance(info.value, HiirsError) and isinstance(info.value, ImportError)
    msg = str(info.value)
    assert "\n" not in msg and "FrequencyResponse.to_xarray() needs xarray" in msg
    assert "pip install 'hiirs[io]'" in msg
    with pytest.raises(MissingDependencyError, match="pandas"):
        require("pandas", "x")


# ----------------------------------------------------------------------------- calibration and reports

def test_calibration_result():
    from hiirs.calibration.fit import CalibrationResult
    from hiirs.calibration.parameters import PARAMETERS

    p = PARAMETERS[:2]
    res = CalibrationResult("table3", p, (1e6, 2e5), (1.77e6, 1.0e5), (2.5e4, float("nan")), (False, True),
                            ("bounce <f>", "roll f"), (1.2, 2.3), (1.21, 2.28), (0.01, -0.02), (0.1, 0.2),
                            2.5e-4, True, "ok", 17)
    text = res._repr_html_()
    _is_html(text, "CalibrationResult")
    assert "<td>1.77e+06</td>" in text and "<td>NaN</td>" in text and "bounce &lt;f&gt;" in text
    assert "17 evaluations" in text
    pytest.importorskip("pandas")
    df = res.to_dataframe()
    np.testing.assert_allclose(df["value"].to_numpy(), [1.77e6, 1.0e5], rtol=0, atol=0)
    assert list(df.index) == [q.name for q in p] and df["at_bound"].tolist() == [False, True]


def test_sensitivity_result():
    from hiirs.calibration.parameters import PARAMETERS
    from hiirs.calibration.sensitivity import METRICS, SensitivityResult

    base = {k: 0.5 + i for i, k in enumerate(METRICS)}
    ends = tuple({k: 1.1 * v for k, v in base.items()} for _ in PARAMETERS[:2])
    res = SensitivityResult(base, PARAMETERS[:2], ends, ends)
    text = res._repr_html_()
    _is_html(text, "SensitivityResult")
    assert f"<td>{html.number(base['harvested_power'])}</td><td>W</td>" in text and "data:image/png" in text


def test_reproduction_run():
    from hiirs.report.document import Section
    from hiirs.report.runner import ReproductionRun

    run = ReproductionRun((Section("modes", "Free <vibration>"), Section("road", "Road")), ("a.csv", "b.png"),
                          ("road",), 12.25)
    text = run._repr_html_()
    _is_html(text, "ReproductionRun")
    assert "Free &lt;vibration&gt;" in text and "<td>road</td><td>Road</td><td>failed</td>" in text
    assert "2 files in 12.2 s" in text


def test_modal_analysis_views():
    from hiirs.config import build_system, load_config
    from hiirs.modal.solver import modal_analysis

    res = modal_analysis(build_system(load_config()), real_interval=None)
    text = res._repr_html_()
    assert "certificate holds" in text and "bounce" in text and "<table" in text
    pd = pytest.importorskip("pandas")
    df = res.to_dataframe()
    assert isinstance(df, pd.DataFrame) and list(df["label"])[:2] == ["bounce", "roll"]
    np.testing.assert_allclose(df["frequency_hz"].to_numpy(), [m.frequency_hz for m in res.modes], rtol=0, atol=0)
    assert df.attrs["units"]["frequency_hz"] == "Hz" and df.attrs["certificate"] is True


def test_power_spectra_to_xarray(spectra):
    xr = pytest.importorskip("xarray")
    ds = spectra.to_xarray()
    assert isinstance(ds, xr.Dataset)
    np.testing.assert_array_equal(ds["harvested"].to_numpy(), spectra.harvested)
    np.testing.assert_array_equal(ds["branch_density"].to_numpy(), spectra.branch)
    assert ds["harvested"].attrs["units"] == "W/Hz" and list(ds["motor"].to_numpy()) == list(spectra.motor_names)
