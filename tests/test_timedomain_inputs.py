"""Road inputs of the time-domain simulation: analytic values and derivatives, CSV errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hiirs.config import build_system, load_config
from hiirs.errors import ConfigError
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.inputs import BumpInput, SineInput, SynthesisedRoad
from hiirs.simulation.simulate import RoadInput
from hiirs.simulation.wheel_series import WheelSeries, read_wheel_csv


@pytest.fixture(scope="module")
def half():
    return build_system(load_config(None, ())).mechanics


@pytest.fixture(scope="module")
def full():
    return build_system(load_config("full_car_hiirs", ())).mechanics


def _split(u, r):
    return u[:r], u[r:]


def _central_difference(inp, t, h=1e-6):
    return (inp(t + h) - inp(t - h)) / (2 * h)


def test_sine_in_phase_and_anti_phase(half):
    t = np.linspace(0.0, 2.0, 401)
    f, a = 1.7, 0.012
    w = 2 * math.pi * f
    (z, zd) = _split(SineInput.pattern(f, a, half, "in")(t), 2)
    np.testing.assert_allclose(z, np.vstack([a * np.sin(w * t)] * 2), rtol=0, atol=1e-15)
    np.testing.assert_allclose(zd, np.vstack([a * w * np.cos(w * t)] * 2), rtol=0, atol=1e-14)
    anti = SineInput.pattern(f, a, half, "anti")
    z, zd = _split(anti(t), 2)
    left = half.wheel_positions[0][1] > 0
    np.testing.assert_allclose(z[0 if left else 1], a * np.sin(w * t), rtol=0, atol=1e-15)
    np.testing.assert_allclose(z[0] + z[1], 0.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(zd, _central_difference(anti, t)[:2], rtol=0, atol=1e-8)
    assert anti(0.3).shape == (4,)


def test_sine_per_wheel_pattern_of_a_full_car(full):
    phases = (0.0, math.pi, math.pi / 2, 0.25)
    inp = SineInput(2.0, 0.01, phases, full.road_names)
    t = np.array([0.0, 0.1, 0.37])
    z, zd = _split(inp(t), 4)
    for i, ph in enumerate(phases):
        np.testing.assert_allclose(z[i], 0.01 * np.sin(4 * math.pi * t + ph), rtol=0, atol=1e-16)
        np.testing.assert_allclose(zd[i], 0.04 * math.pi * np.cos(4 * math.pi * t + ph), rtol=0, atol=1e-15)
    assert SineInput.pattern(2.0, 0.01, full, "anti").phases == (0.0, math.pi, 0.0, math.pi)
    with pytest.raises(ConfigError, match="phases"):
        SineInput(2.0, 0.01, (0.0, 1.0), full.road_names)
    with pytest.raises(ConfigError, match="--phase"):
        SineInput.pattern(2.0, 0.01, full, "sideways")


def test_bump_is_a_half_cosine_met_with_the_wheelbase_delay(full):
    h, length, u = 0.05, 0.8, 10.0
    bump = BumpInput.at_speed(h, length, u, full, start=0.2)
    tau = (1.3 + 1.5) / u
    assert bump.delays == pytest.approx((0.0, 0.0, tau, tau), rel=1e-15, abs=0)
    # the front wheels are on top of the bump half a length after the start
    z, zd = _split(bump(0.2 + 0.5 * length / u), 4)
    np.testing.assert_allclose(z, [h, h, 0.0, 0.0], rtol=1e-15, atol=0)
    np.testing.assert_allclose(zd, 0.0, rtol=0, atol=1e-12)
    # a quarter length: h/2 and the largest slope h π u / L
    z, zd = _split(bump(0.2 + tau + 0.25 * length / u), 4)
    np.testing.assert_allclose(z[2:], h / 2, rtol=1e-12, atol=0)
    np.testing.assert_allclose(zd[2:], h * math.pi * u / length, rtol=1e-12, atol=0)
    t = np.linspace(0.0, 1.0, 1001)
    zz = bump(t)
    np.testing.assert_allclose(zz[2], np.interp(t - tau, t, zz[0], left=0.0), rtol=0, atol=1e-12)
    assert np.all(zz[:, t < 0.2] == 0) and np.all(zz[:, t > bump.end] == 0)
    np.testing.assert_allclose(zz[4:], _central_difference(bump, t)[:4], rtol=0, atol=1e-4)
    assert bump.end == pytest.approx(0.2 + tau + length / u, rel=1e-15, abs=0)
    assert bump.max_step == pytest.approx(length / u / 8, rel=1e-15, abs=0)
    assert SineInput.pattern(2.0, 0.01, full).max_step == math.inf


def test_synthesised_road_is_the_wheel_tracks_record(full):
    cfg = load_config("full_car_hiirs", ())
    road = SynthesisedRoad.from_config(cfg, full, "C", 20.0, 2.0, seed=5)
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road), full.wheel_positions,
                                     20.0, 2.0, 1e-3, 5, band=tuple(cfg.analysis.band))
    np.testing.assert_array_equal(road.tracks.elevation, tracks.elevation)
    t = tracks.t[::50]
    np.testing.assert_allclose(road(t)[:4], tracks.elevation[::50].T, rtol=0, atol=1e-15)
    np.testing.assert_allclose(road(t), RoadInput.from_tracks(tracks)(t), rtol=0, atol=0)
    # the rear wheels see the front record exactly delayed by the wheelbase
    tau = (1.3 + 1.5) / 20.0
    np.testing.assert_allclose(road(t + tau)[2:4], road(t)[0:2], rtol=0, atol=1e-6 * np.abs(tracks.elevation).max())
    rate = road(t)[4:]
    np.testing.assert_allclose(rate, _central_difference(road, t)[:4], rtol=0, atol=1e-4 * np.abs(rate).max())
    assert road.n_wheels == 4


def _write(path, text):
    path.write_text(text, "utf-8")
    return path


def test_wheel_series_from_csv(tmp_path, half):
    t = np.linspace(0.0, 1.0, 201)
    z = np.column_stack([0.01 * np.sin(2 * math.pi * t), 0.002 * t ** 3])
    rows = "\n".join(f"{float(a)!r},{1e3 * float(b)!r},{1e3 * float(c)!r},7" for a, b, c in zip(t, z[:, 0], z[:, 1]))
    w0, w1 = half.road_names
    f = _write(tmp_path / "w.csv", f"# measured\ntime [s],{w0} [mm],{w1} [mm],other\n{rows}\n")
    series = read_wheel_csv(f, half.road_names)
    np.testing.assert_allclose(series.elevation, z, rtol=1e-14, atol=1e-18)
    u = series(t)
    np.testing.assert_allclose(u[:2].T, z, rtol=1e-14, atol=1e-18)
    np.testing.assert_allclose(u[3], 0.006 * t ** 2, rtol=0, atol=1e-12)   # a cubic is reproduced exactly
    np.testing.assert_allclose(u[2, 20:-20], 0.02 * math.pi * np.cos(2 * math.pi * t[20:-20]), rtol=0, atol=1e-6)
    # held at the end values outside the record
    assert series.max_step == pytest.approx(0.005, rel=1e-9, abs=0)
    np.testing.assert_allclose(series(np.array([-1.0, 2.0])), [[0.0, z[-1, 0]], [0.0, z[-1, 1]], [0, 0], [0, 0]],
                               rtol=0, atol=1e-15)


def test_csv_errors_name_what_is_wrong(tmp_path, half):
    w0, w1 = half.road_names
    good = "\n".join(f"{k * 0.1},{0.001 * k},0" for k in range(6))
    with pytest.raises(ConfigError, match=rf"missing \['{w1}'\]"):
        read_wheel_csv(_write(tmp_path / "a.csv", f"t,{w0}\n0,0\n"), half.road_names)
    with pytest.raises(ConfigError, match="time column"):
        read_wheel_csv(_write(tmp_path / "b.csv", f"s,{w0},{w1}\n{good}\n"), half.road_names)
    with pytest.raises(ConfigError, match=r"column 't'.*data row 3.*strictly increasing"):
        read_wheel_csv(_write(tmp_path / "c.csv", f"t,{w0},{w1}\n0,0,0\n0.1,0,0\n0.2,0,0\n0.2,0,0\n0.4,0,0\n"),
                       half.road_names)
    with pytest.raises(ConfigError, match=rf"column '{w1}'.*nan.*finite elevations"):
        read_wheel_csv(_write(tmp_path / "d.csv", f"t,{w0},{w1}\n{good}\n0.6,0,nan\n"), half.road_names)
    with pytest.raises(ConfigError, match="line 3"):
        read_wheel_csv(_write(tmp_path / "e.csv", f"t,{w0},{w1}\n0,0,0\n0.1,x,0\n"), half.road_names)
    with pytest.raises(ConfigError, match="readable"):
        read_wheel_csv(tmp_path / "missing.csv", half.road_names)
    with pytest.raises(ConfigError, match="dimension"):
        read_wheel_csv(_write(tmp_path / "f.csv", f"t [s],{w0} [kg],{w1}\n{good}\n"), half.road_names)
    with pytest.raises(ConfigError, match="at least 4"):
        WheelSeries([0.0, 1.0], [[0.0, 0.0], [0.0, 0.0]], half.road_names)
