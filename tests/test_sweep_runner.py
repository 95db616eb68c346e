"""Chunked, resumable sweeps: chunking, interruption and resume, back ends, Dask."""

import io
import textwrap

import numpy as np
import pytest

from hiirs.errors import ConfigError
from hiirs.sweep.runner import parts_folder, read_csv, run_sweep
from hiirs.sweep.spec import load_spec

SPEC = """
[[parameters]]
key = "components.ha.mean_pressure"
low = "1 MPa"
high = "4 MPa"
scale = "log"

[[parameters]]
key = "components.motor.load_resistance"
values = ["5 ohm", 10, 20]

[sampling]
method = "lhs"
n = 23
seed = 3

[metrics]
names = ["heave_acc_rms", "roll_acc_rms_we", "harvested_power"]
roads = [{{class = "B", speed_kmh = 72}}]
n_freq = 48

[output]
path = "out.csv"
chunk_size = {chunk}
"""


def spec_file(tmp_path, chunk=5, name="spec.toml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(SPEC.format(chunk=chunk)))
    return load_spec(p)


def rows(path):
    return read_csv(path)


def test_chunked_equals_one_go_row_for_row(tmp_path):
    a = run_sweep(spec_file(tmp_path, chunk=5), out=tmp_path / "a.csv", workers=1, quiet=True)
    b = run_sweep(spec_file(tmp_path, chunk=100), out=tmp_path / "b.csv", workers=1, quiet=True)
    assert a.n_chunks == 5 and b.n_chunks == 1
    assert (tmp_path / "a.csv").read_text() == (tmp_path / "b.csv").read_text()
    header, data = rows(tmp_path / "a.csv")
    assert header[:3] == ["design", "components.ha.mean_pressure", "components.motor.load_resistance"]
    assert header[-2:] == ["pareto_comfort_power", "pareto_roll_bounce"]
    assert data.shape[0] == 23 and list(data[:, 0]) == list(range(23))
    assert not parts_folder(tmp_path / "a.csv").exists()


def test_interrupt_then_resume_equals_uninterrupted(tmp_path):
    spec = spec_file(tmp_path, chunk=4)
    ref = run_sweep(spec, out=tmp_path / "ref.csv", workers=1, quiet=True)
    out = tmp_path / "run.csv"
    seen = []

    def stop_after_two(k):
        seen.append(k)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out=out, workers=1, quiet=True, on_chunk=stop_after_two)
    parts = parts_folder(out)
    assert sorted(p.name for p in parts.glob("chunk-*.csv")) == ["chunk-000000.csv", "chunk-000001.csv"]
    assert not out.exists()
    computed = []
    res = run_sweep(spec, out=out, workers=1, quiet=True, resume=True, on_chunk=computed.append)
    assert res.skipped == 2 and res.computed == ref.n_chunks - 2
    assert computed == list(range(2, ref.n_chunks))
    assert out.read_text() == (tmp_path / "ref.csv").read_text()


def test_resume_refuses_a_changed_sweep(tmp_path):
    spec = spec_file(tmp_path, chunk=4)
    out = tmp_path / "run.csv"

    def stop(k):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out=out, workers=1, quiet=True, on_chunk=stop)
    other = spec_file(tmp_path, chunk=6, name="other.toml")
    with pytest.raises(ConfigError, match="--resume"):
        run_sweep(other, out=out, workers=1, quiet=True, resume=True)
    # without --resume the stale chunks are discarded
    res = run_sweep(other, out=out, workers=1, quiet=True)
    assert res.skipped == 0


def test_progress_bar_shows_rate_and_eta(tmp_path):
    buf = io.StringIO()
    run_sweep(spec_file(tmp_path, chunk=8), out=tmp_path / "p.csv", workers=1, stream=buf)
    text = buf.getvalue()
    assert "23/23 designs" in text and "designs/s" in text and "ETA" in text


def test_process_pool_equals_serial(tmp_path):
    spec = spec_file(tmp_path, chunk=8)
    run_sweep(spec, out=tmp_path / "s.csv", workers=1, quiet=True)
    res = run_sweep(spec, out=tmp_path / "p.csv", workers=2, quiet=True)
    assert res.backend == "process"
    assert (tmp_path / "p.csv").read_text() == (tmp_path / "s.csv").read_text()


def test_dask_cluster_equals_local_run(tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = spec_file(tmp_path, chunk=6)
    run_sweep(spec, out=tmp_path / "local.csv", workers=1, quiet=True)
    with distributed.LocalCluster(n_workers=2, processes=False, threads_per_worker=1,
                                  dashboard_address=":0") as cluster:   # any free port
        res = run_sweep(spec, out=tmp_path / "dask.csv", scheduler=cluster.scheduler_address,
                        quiet=True)
    assert res.backend == "dask"
    assert (tmp_path / "dask.csv").read_text() == (tmp_path / "local.csv").read_text()


def test_pareto_png_written(tmp_path):
    png = tmp_path / "front.png"
    run_sweep(spec_file(tmp_path), out=tmp_path / "f.csv", workers=1, quiet=True, pareto_png=png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    header, data = rows(tmp_path / "f.csv")
    flag = data[:, header.index("pareto_comfort_power")]
    assert 1 <= flag.sum() < data.shape[0]


def test_a_fork_server_that_cannot_start_gives_spawned_workers(monkeypatch):
    from multiprocessing import forkserver

    from hiirs.numerics import parallel

    def refuse():
        raise OSError(97, "Address family not supported by protocol")

    monkeypatch.setattr(forkserver, "ensure_running", refuse)
    assert parallel.process_context().get_start_method() == "spawn"
