"""The frequency-grid value type and the registry of defaults."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs import defaults
from hiirs.errors import ArgumentError, ConfigError
from hiirs.numerics.grid import FrequencyGrid, as_grid, check_band, hz_to_rad, hz_to_s, rad_to_hz, union_band


def test_constructors_are_bitwise_numpy():
    g = FrequencyGrid.log(0.1, 50.0, 1000)
    assert np.array_equal(g.f, np.geomspace(0.1, 50.0, 1000))
    assert (g.spacing, g.n, g.band) == ("log", 1000, (0.1, 50.0))
    lin = FrequencyGrid.linear(1.0, 2.0, 11)
    assert np.array_equal(lin.f, np.linspace(1.0, 2.0, 11)) and lin.spacing == "linear"
    assert FrequencyGrid.from_band((0.5, 50.0), 400) == FrequencyGrid.log(0.5, 50.0, 400)
    assert FrequencyGrid.from_band((0.5, 50.0), 400, "linear") == lin.linear(0.5, 50.0, 400)
    given = FrequencyGrid.from_hz([0.0, 1.0, 3.0])
    assert given.spacing == "given" and given.band == (0.0, 3.0)


def test_conversions():
    f = np.geomspace(0.5, 50.0, 77)
    g = FrequencyGrid.from_hz(f)
    assert np.array_equal(g.w, 2 * np.pi * f) and g.w.dtype == np.float64
    assert np.array_equal(g.s, 2j * np.pi * f) and g.s.dtype == np.complex128
    assert np.array_equal(hz_to_s(f), 2j * np.pi * f) and np.array_equal(hz_to_rad(f), g.w)
    assert np.array_equal(rad_to_hz(g.w), g.w / (2 * np.pi))


def test_arrays_are_read_only_copies_and_the_grid_is_immutable():
    f = np.linspace(1.0, 2.0, 5)
    g = FrequencyGrid.from_hz(f)
    f[0] = 0.5
    assert g.f[0] == 1.0
    for a in (g.f, g.w, g.s):
        with pytest.raises(ValueError):
            a[0] = 0.0
    with pytest.raises(AttributeError):
        g.spacing = "log"  # type: ignore[misc]
    import pickle

    back = pickle.loads(pickle.dumps(g))
    assert back == g and back.spacing == g.spacing and not back.f.flags.writeable


def test_equality_is_of_the_frequencies():
    a = FrequencyGrid.log(1.0, 10.0, 20)
    b = FrequencyGrid.from_hz(np.geomspace(1.0, 10.0, 20))
    assert a == b and hash(a) == hash(b)
    assert a != FrequencyGrid.log(1.0, 10.0, 21)
    assert a != FrequencyGrid.from_hz(np.logspace(0.0, 1.0, 20)) or np.array_equal(a.f, np.logspace(0.0, 1.0, 20))
    assert a != "grid"
    assert as_grid(a) is a and as_grid(a.f) == a


@pytest.mark.parametrize("build, key", [
    (lambda: FrequencyGrid.log(0.0, 1.0, 10), "band"),
    (lambda: FrequencyGrid.log(2.0, 1.0, 10), "band"),
    (lambda: FrequencyGrid.log(1.0, np.inf, 10), "band"),
    (lambda: FrequencyGrid.log(1.0, 2.0, 1), "points"),
    (lambda: FrequencyGrid.log(1.0, 2.0, 2.5), "points"),
    (lambda: FrequencyGrid.linear(1.0, 2.0, True), "points"),
    (lambda: FrequencyGrid.from_band((1.0,), 10), "band"),
    (lambda: FrequencyGrid.from_band((1.0, 2.0), 10, "given"), "spacing"),
    (lambda: FrequencyGrid.from_hz([]), "f"),
    (lambda: FrequencyGrid.from_hz([[1.0, 2.0]]), "f"),
    (lambda: FrequencyGrid.from_hz([1.0, 1.0]), "f"),
    (lambda: FrequencyGrid.from_hz([2.0, 1.0]), "f"),
    (lambda: FrequencyGrid.from_hz([-1.0, 1.0]), "f"),
    (lambda: FrequencyGrid.from_hz([1.0, np.nan]), "f"),
    (lambda: FrequencyGrid.from_hz(["a", "b"]), "f"),
    (lambda: union_band(), "band"),
])
def test_validation_errors_name_the_key(build, key):
    with pytest.raises(ConfigError) as exc:
        build()
    assert exc.value.key == key


def test_band_checks():
    g = FrequencyGrid.log(0.5, 50.0, 100)
    assert g.contains((0.5, 50.0)) and g.contains((1.0, 2.0)) and not g.contains((0.4, 2.0))
    assert g.check() == (0.5, 50.0) and g.check((1, 2)) == (1.0, 2.0)
    with pytest.raises(ConfigError) as exc:
        g.check((1.0, 60.0), key="analysis.band")
    assert exc.value.key == "analysis.band"
    with pytest.raises(ConfigError):
        g.contains((2.0, 1.0))
    assert check_band("b", [1, 2]) == (1.0, 2.0)
    assert union_band((1.0, 4.0), (0.5, 2.0)) == (0.5, 4.0)
    with pytest.raises(ArgumentError):
        as_grid(None)


def test_defaults_registry():
    assert defaults.get("frequency.band") == (0.5, 50.0)
    with defaults.defaults_set({"frequency.points": 12}):
        assert defaults.get("frequency.points") == 12
    assert defaults.get("frequency.points") == defaults.DEFAULTS["frequency.points"]
    defaults.set_defaults({"road.peak_band": (0.5, 5.0)})
    try:
        assert defaults.current()["road.peak_band"] == (0.5, 5.0)
    finally:
        defaults.reset_defaults()
    assert defaults.get("road.peak_band") == (0.5, 4.0)
    with pytest.raises(ConfigError):
        defaults.get("frequency.colour")
    with pytest.raises(ConfigError):
        defaults.set_defaults({"nope": 1})


def test_resolve_grid_gives_every_analysis_the_same_defaults():
    from hiirs.numerics.grid import resolve_grid

    g, band = resolve_grid()
    assert g == FrequencyGrid.log(0.5, 50.0, 4000) and band == (0.5, 50.0)
    g, band = resolve_grid(None, (1.0, 30.0), cover=((0.5, 4.0),))
    assert g.band == (0.5, 30.0) and band == (1.0, 30.0)
    with defaults.defaults_set({"frequency.points": 100}):
        assert resolve_grid()[0].n == 100
    g2, band2 = resolve_grid(g.f)
    assert g2 == g and band2 == g.band
    with pytest.raises(ConfigError) as exc:
        resolve_grid(g, (0.1, 2.0))
    assert exc.value.key == "band"


def test_the_output_step_is_one_default_read_where_each_run_is_set_up():
    """``simulation.output_step``: the simulate command's --dt, a synthesised road, a campaign's
    runs and validate-linear's size check all read it when called."""
    from hiirs.analysis.campaign_run import RunSettings
    from hiirs.cli.main import build_parser
    from hiirs.config import build_model, load_preset
    from hiirs.simulation.inputs import SynthesisedRoad
    from hiirs.sweep.simulated import parse_simulation

    cfg = load_preset("physical_hiirs")
    assert defaults.get("simulation.output_step") == 1e-3
    assert RunSettings().dt == 1e-3
    with defaults.defaults_set({"simulation.output_step": 2e-3}):
        assert RunSettings().dt == 2e-3
        assert parse_simulation({"duration": 1.0, "warmup": 0.5}, cfg).dt == 2e-3
        args = build_parser(["simulate"]).parse_args(["simulate", "--config", "physical_hiirs", "--road-class", "C", "--out", "unused"])
        assert args.dt == 2e-3
        with pytest.raises(ConfigError) as exc:                     # 3 ms is not a whole number of 2 ms steps
            parse_simulation({"duration": 0.003, "warmup": 0.0}, cfg)
        assert exc.value.key == "simulation.dt"
        road = SynthesisedRoad.from_config(cfg, build_model(cfg).system.mechanics, "C", 20.0, 0.1, 0)
        assert road.dt == 2e-3 and road.tracks.t[1] == pytest.approx(2e-3, rel=1e-12)
    assert RunSettings(dt=5e-4).dt == 5e-4
