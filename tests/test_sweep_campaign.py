"""Simulation campaigns (``metrics.linearisation = "simulation"``): the specification, the rows,
failed runs kept, serial, process-pool and Dask runs identical, interrupted runs resumed."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
from scipy import stats

from hiirs.analysis.campaign_run import RunSettings
from hiirs.errors import ConfigError
from hiirs.numerics.ode.methods import default_method
from hiirs.sweep.assemble import read_csv, read_frame
from hiirs.sweep.runner import parts_folder, run_sweep
from hiirs.sweep.spec import load_spec

NAMES = ["heave_acc_rms", "heave_acc_rms_wk", "roll_acc_rms_we", "harvested_power", "travel[left]_rms",
         "tyre_load[left]_rms"]


def _spec(tmp_path, *, values="[0.8e6, 0.9e6, 2.0e6]", key="components.la.precharge_pressure",
          simulation="duration = 0.2\nwarmup = 0.05\nseeds = 2", extra="", chunk=1,
          name="spec.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(f"""\
        config = "physical_hiirs"
        [[parameters]]
        key = "{key}"
        values = {values}
        [metrics]
        names = {NAMES!r}
        roads = [{{class = "C", speed_kmh = 72}}]
        linearisation = "simulation"
        {extra}
        [output]
        path = "out.csv"
        chunk_size = {chunk}
        """).replace("'", '"') + f"[simulation]\n{simulation}\n", "utf-8")
    return path


def test_the_specification_and_its_defaults(tmp_path):
    spec = load_spec(_spec(tmp_path, simulation=""))
    assert spec.linearisation == "simulation"
    assert spec.simulation == RunSettings(method=default_method())
    cols = spec.metric_columns()
    assert cols[:4] == ("heave_acc_rms_mean", "heave_acc_rms_ci95", "heave_acc_rms_wk_mean", "heave_acc_rms_wk_ci95")
    for c in ("mean_pressure[hp]_mean", "cavitation_time_ci95", "reverse_rotation_time[motor]_mean",
              "energy_residual_mean", "converged", "runs_failed"):
        assert c in cols
    assert cols[-1] == "failure"
    assert spec.pareto_comfort == "heave_acc_rms_wk_mean" and spec.pareto_power == "harvested_power_mean"
    other = load_spec(_spec(tmp_path, simulation="seeds = 3", name="b.toml"))
    assert other.simulation.seeds == (0, 1, 2) and other.fingerprint() != spec.fingerprint()


@pytest.mark.parametrize("simulation, extra, key", [
    ("method = \"Euler\"", "", "simulation.method"),
    ("seeds = 0", "", "simulation.seeds"),
    ("duration = -1", "", "simulation.duration"),
    ("start = \"up\"", "", "simulation.start"),
    ("laws = \"linear\"\ncharge_pressure = 1e6", "", "simulation.charge_pressure"),
    ("colour = 1", "", "simulation.colour"),
    ("duration = 1e9", "", "simulation.duration"),
    ("dt = 1.0", "", "simulation.dt"),
    ("dt = 0.0007", "", "simulation.dt"),
    ("duration = 1e-300", "", "simulation.duration"),      # no output sample to summarise: every row NaN
    ("warmup = 1e300", "", "simulation.warmup"),           # its memory check named the duration
    ("dt = 1e-300", "", "simulation.dt"),                 # its memory check named the duration
    ("vapour_pressure = \"1e300 Pa\"", "", "simulation.vapour_pressure"),
    ("charge_pressure = \"1e300 Pa\"", "", "simulation.charge_pressure"),   # LAPACK's complaints, then NaN rows
    ("", "coherence = \"coherent\"", "metrics.coherence"),
])
def test_bad_settings_name_their_key(tmp_path, simulation, extra, key):
    with pytest.raises(ConfigError) as err:
        load_spec(_spec(tmp_path, simulation=simulation, extra=extra))
    assert err.value.key == key


def test_a_statistic_the_simulation_lacks_and_a_stray_table_are_refused(tmp_path):
    path = _spec(tmp_path)
    path.write_text(path.read_text("utf-8").replace('"heave_acc_rms",', '"heave_acc_peak_hz",'), "utf-8")
    with pytest.raises(ConfigError) as err:
        load_spec(path)
    assert err.value.key == "metrics.names.0"
    path.write_text(path.read_text("utf-8").replace('"heave_acc_peak_hz",', '"heave_acc_rms",')
                    .replace('linearisation = "simulation"', ""), "utf-8")
    with pytest.raises(ConfigError) as err:
        load_spec(path)
    assert err.value.key == "simulation"


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The campaign in this process, interrupted after its first chunk and resumed."""
    tmp = tmp_path_factory.mktemp("serial")
    spec = load_spec(_spec(tmp))

    def stop(k):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out=tmp / "serial.csv", workers=1, quiet=True, on_chunk=stop)
    assert len(list(parts_folder(tmp / "serial.csv").glob("chunk-*.csv"))) == 1
    res = run_sweep(spec, out=tmp / "serial.csv", workers=1, quiet=True, resume=True)
    assert (res.computed, res.skipped, res.backend) == (2, 1, "serial")
    return spec, tmp / "serial.csv"


def test_rows_hold_the_ensemble_and_a_failed_design_keeps_its_row(serial):
    spec, path = serial
    header, values, units = read_csv(path, units=True)
    assert values.shape[0] == 3
    col = dict(zip(header, values.T))
    unit = dict(zip(header, units))
    assert unit["heave_acc_rms_wk_mean"] == "m/s^2" and unit["mean_pressure[hp]_ci95"] == "Pa"
    assert unit["cavitation_time_mean"] == "s" and unit["converged"] == "1" and unit["failure"] is None
    np.testing.assert_array_equal(col["converged"], [1.0, 1.0, 0.0])
    np.testing.assert_array_equal(col["runs_failed"], [0.0, 0.0, 2.0])
    # the design whose accumulator pre-charge is above the charge cannot be built: NaN, the reason in its row
    assert all(math.isnan(col[c][2]) for c in header if c.endswith(("_mean", "_ci95")))
    frame = read_frame(path)
    assert frame["failure"].iloc[:2].tolist() == ["", ""]
    assert frame["failure"].iloc[2].startswith("seed 0: design: ConfigError") and "pre-charge" in frame["failure"].iloc[2]
    assert np.all(col["heave_acc_rms_mean"][:2] > 0) and np.all(col["energy_residual_mean"][:2] < 1e-3)
    assert np.all(col["mean_pressure[hp]_mean"][:2] > 1e6)


def test_the_interval_is_student_t_over_the_seeds(tmp_path, serial):
    from hiirs.analysis.campaign_run import run_case
    from hiirs.config import build_model, load_config, with_overrides

    spec, path = serial
    header, values = read_csv(path)
    col = dict(zip(header, values.T))
    cfg = with_overrides(load_config("physical_hiirs", ()), ["components.la.precharge_pressure=900000.0"])
    model = build_model(cfg)
    x = [run_case(model, cfg, "C", 72.0, s, spec.simulation, ["harvested_power"], band=spec.band)
         .values["harvested_power"] for s in (0, 1)]
    np.testing.assert_allclose(col["harvested_power_mean"][1], np.mean(x), rtol=1e-12, atol=0)
    np.testing.assert_allclose(col["harvested_power_ci95"][1], stats.t.ppf(0.975, 1) * np.std(x, ddof=1) / math.sqrt(2),
                               rtol=1e-10, atol=0)


def test_process_pool_and_dask_give_the_serial_rows(tmp_path, serial):
    spec, path = serial
    res = run_sweep(spec, out=tmp_path / "pool.csv", workers=2, quiet=True)
    assert res.backend == "process"
    assert (tmp_path / "pool.csv").read_text("utf-8") == path.read_text("utf-8")
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, processes=False, threads_per_worker=1,
                                  dashboard_address=":0") as cluster:   # any free port
        res = run_sweep(spec, out=tmp_path / "dask.csv", scheduler=cluster.scheduler_address, quiet=True)
    assert res.backend == "dask"
    assert (tmp_path / "dask.csv").read_text("utf-8") == path.read_text("utf-8")


def test_the_table_goes_to_parquet_with_its_reasons(tmp_path, serial):
    pq = pytest.importorskip("pyarrow.parquet")
    from hiirs.output.frames import write_parquet

    _, path = serial
    frame = read_frame(path)
    write_parquet(frame, tmp_path / "c.parquet", units=frame.attrs["units"])
    back = pq.read_table(tmp_path / "c.parquet").to_pandas()
    assert back["failure"].tolist() == frame["failure"].tolist()
    np.testing.assert_array_equal(back["converged"].to_numpy(), frame["converged"].to_numpy())


@pytest.mark.parametrize("simulation, key", [("seeds = -1", "simulation.seeds"), ("rtol = 2", "simulation.rtol"),
                                             ("rtol = 1e-20", "simulation.rtol"), ("atol = 5", "simulation.atol"),
                                             ("seeds = 1000000000", "simulation.seeds")])
def test_a_bad_campaign_on_the_command_line_is_one_line_and_exit_2(tmp_path, capsys, simulation, key):
    from hiirs.cli.main import main

    spec = _spec(tmp_path, simulation=simulation)
    assert main(["sweep", "--spec", str(spec), "--quiet"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and key in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["spec.toml"]


@pytest.mark.parametrize("cached", [False, True])
def test_a_campaign_that_compiles_the_engine_says_so(tmp_path, monkeypatch, cached):
    """Its bar over the designs stands still while the engine compiles (the first run after an
    install): one line says so first; nothing when a build is cached."""
    import io

    from hiirs.numerics import kernel_cache
    from hiirs.numerics.ode.methods import COMPILED_METHOD

    monkeypatch.setattr(kernel_cache, "engine_cached", lambda: cached)
    table = "\n".join(["duration = 0.1", "warmup = 0.05", "seeds = 1", f'method = "{COMPILED_METHOD}"'])
    spec = load_spec(_spec(tmp_path, values="[0.8e6]", simulation=table))
    stream = io.StringIO()
    run_sweep(spec, out=tmp_path / "c.csv", workers=1, stream=stream)
    lines = [ln for ln in stream.getvalue().replace("\r", "\n").splitlines() if "compiling" in ln]
    assert len(lines) == (0 if cached else 1)
    if not cached:
        assert lines[0].startswith(f"sweep: compiling the {COMPILED_METHOD} engine")
