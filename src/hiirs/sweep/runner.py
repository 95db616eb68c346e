"""Running a sweep: chunks, checkpoints, resuming, progress and back ends.

The designs are cut into chunks of ``output.chunk_size`` consecutive rows. Each chunk
is one task: its metrics are computed (in blocks of bounded size, see
:func:`hiirs.sweep.batch.evaluate_designs`) and its rows are written atomically to the
work folder ``<output>.parts/chunk-NNNNNN.csv`` by the process that runs the sweep.
A resumed run (``resume=True``) keeps the finished chunk files of the same sweep
(same specification and configuration, checked by a fingerprint in
``<output>.parts/manifest.json``) and computes only the others. When every chunk is
there, the output CSV is assembled from them in order (streamed, written through a
temporary file and a rename), the Pareto flags are added and the work folder is
removed.

Back ends
---------
``serial``
    In this process (``workers=1``, or when only one chunk is left).
``process`` (default)
    A :class:`concurrent.futures.ProcessPoolExecutor` with ``workers`` processes
    (default: every core, ``os.cpu_count()``), started with the ``spawn`` method.
``dask``
    ``scheduler="tcp://host:port"`` (or a :class:`distributed.Client`): every chunk is
    a task on that cluster. The workers need hiirs installed; they return the rows and
    this process writes them, so no shared file system is needed.

At most ``2 × workers`` chunks are in flight at once, so the memory of the process
running the sweep stays bounded whatever the number of chunks.
"""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
import time
import tomllib
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hiirs.config import parse_config
from hiirs.errors import ConfigError, HiirsError
from hiirs.io import atomic_write_text
from hiirs.sweep.batch import DEFAULT_BLOCK_POINTS, evaluate_designs
from hiirs.sweep.designs import design_table
from hiirs.sweep.pareto import pareto_mask, plot_fronts
from hiirs.sweep.spec import RoadCase, SweepSpec

__all__ = ["ChunkTask", "SweepResult", "Progress", "evaluate_chunk", "run_sweep", "parts_folder",
           "read_csv"]

PARETO_COMFORT = "pareto_comfort_power"
PARETO_ROLL = "pareto_roll_bounce"


@dataclass(frozen=True)
class ChunkTask:
    """One chunk of a sweep: everything a worker needs (plain, picklable data)."""

    index: int
    start: int
    config_toml: str
    keys: tuple[str, ...]
    values: np.ndarray
    metrics: tuple[str, ...]
    roads: tuple[RoadCase, ...]
    n_freq: int
    band: tuple[float, float]
    coherence: str | None
    block_points: int


_CONFIGS: dict[int, object] = {}


def _config(toml_text: str):
    key = hash(toml_text)
    if key not in _CONFIGS:
        _CONFIGS.clear()
        _CONFIGS[key] = parse_config(tomllib.loads(toml_text), source="sweep")
    return _CONFIGS[key]


def _fmt(v: float) -> str:
    return repr(float(v))


def evaluate_chunk(task: ChunkTask) -> tuple[int, str]:
    """Compute a chunk; return its index and its CSV text (header and rows)."""
    cfg = _config(task.config_toml)
    cols = evaluate_designs(cfg, task.keys, task.values, task.metrics, task.roads,
                            n_freq=task.n_freq, band=task.band, coherence=task.coherence,
                            block_points=task.block_points)
    names = list(cols)
    lines = [",".join(["design", *task.keys, *names])]
    arrays = [cols[c] for c in names]
    for r in range(task.values.shape[0]):
        lines.append(",".join([str(task.start + r), *(_fmt(v) for v in task.values[r]),
                               *(_fmt(a[r]) for a in arrays)]))
    return task.index, "\n".join(lines) + "\n"


class Progress:
    """A one-line progress bar on a stream (stderr): designs done, rate and ETA."""

    def __init__(self, total: int, done: int = 0, *, stream=None, enabled: bool = True,
                 width: int = 28, min_interval: float = 0.2) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.width = width
        self.min_interval = min_interval
        self.t0 = time.perf_counter()
        self._last = -math.inf
        self._shown = False

    @property
    def rate(self) -> float:
        """Designs per second computed in this run."""
        dt = time.perf_counter() - self.t0
        return (self.done - self.start_done) / dt if dt > 0 else 0.0

    def line(self) -> str:
        frac = self.done / self.total if self.total else 1.0
        fill = int(round(frac * self.width))
        rate = self.rate
        left = self.total - self.done
        eta = left / rate if rate > 0 else math.inf
        eta_s = "--:--" if not math.isfinite(eta) else _clock(eta)
        return (f"sweep [{'#' * fill}{'.' * (self.width - fill)}] {self.done}/{self.total} designs "
                f"{100 * frac:5.1f}%  {rate:,.1f} designs/s  ETA {eta_s}")

    def update(self, n: int) -> None:
        self.done += n
        now = time.perf_counter()
        if self.enabled and (now - self._last >= self.min_interval or self.done >= self.total):
            self.stream.write("\r" + self.line())
            self.stream.flush()
            self._last = now
            self._shown = True

    def close(self) -> None:
        if self.enabled:
            if not self._shown:
                self.stream.write("\r" + self.line())
            self.stream.write("\n")
            self.stream.flush()


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


@dataclass(frozen=True)
class SweepResult:
    """What a run did.

    Attributes
    ----------
    path : Path
        The output CSV.
    n_design, n_chunks : int
    computed, skipped : int
        Chunks computed in this run and chunks found finished (resumed).
    columns : tuple of str
        Output columns.
    pareto : dict
        Number of non-dominated rows of each front written.
    seconds : float
    backend : str
    """

    path: Path
    n_design: int
    n_chunks: int
    computed: int
    skipped: int
    columns: tuple[str, ...]
    pareto: dict
    seconds: float
    backend: str


def parts_folder(out: str | os.PathLike) -> Path:
    """The work folder of an output file: ``<output>.parts``."""
    return Path(str(out) + ".parts")


def _chunk_path(parts: Path, k: int) -> Path:
    return parts / f"chunk-{k:06d}.csv"


def _prepare_parts(parts: Path, manifest: dict, resume: bool) -> None:
    mpath = parts / "manifest.json"
    if resume and mpath.exists():
        try:
            old = json.loads(mpath.read_text("utf-8"))
        except (OSError, ValueError):
            old = None
        if old != manifest:
            raise ConfigError("--resume", str(parts),
                              "a work folder of this same sweep (its specification or configuration "
                              "changed); run without --resume to start over")
        return
    if parts.exists():
        for p in parts.glob("chunk-*.csv"):
            p.unlink()
    parts.mkdir(parents=True, exist_ok=True)
    atomic_write_text(mpath, json.dumps(manifest, indent=1, sort_keys=True) + "\n")


def _tasks(spec: SweepSpec, designs: np.ndarray, pending: list[int], block_points: int):
    cs = spec.chunk_size
    for k in pending:
        start = k * cs
        yield ChunkTask(k, start, spec.config.toml, spec.keys, designs[start:start + cs],
                        spec.metrics, spec.roads, spec.n_freq, spec.band, spec.coherence,
                        block_points)


def _run_serial(tasks, done: Callable) -> None:
    for t in tasks:
        done(*evaluate_chunk(t))


def _run_pool(tasks, done: Callable, workers: int) -> None:
    import multiprocessing

    ex = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
    try:
        inflight = set()
        it = iter(tasks)
        exhausted = False
        while True:
            while not exhausted and len(inflight) < 2 * workers:
                try:
                    inflight.add(ex.submit(evaluate_chunk, next(it)))
                except StopIteration:
                    exhausted = True
            if not inflight:
                break
            finished, inflight = wait(inflight, return_when=FIRST_COMPLETED)
            for fut in finished:
                done(*fut.result())
    except BaseException:
        ex.shutdown(wait=False, cancel_futures=True)
        raise
    ex.shutdown(wait=True)


def _run_dask(tasks, done: Callable, scheduler) -> int:
    try:
        from distributed import Client, as_completed
    except ImportError:  # pragma: no cover - depends on the installation
        raise ConfigError("--scheduler", scheduler,
                          "dask.distributed installed (pip install 'hiirs[sweep]')") from None
    own = not isinstance(scheduler, Client)
    if own:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise ConfigError("--scheduler", scheduler, f"a reachable Dask scheduler ({exc})") from None
    else:
        client = scheduler
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        it = iter(tasks)
        futures = []
        for t in it:
            futures.append(client.submit(evaluate_chunk, t, pure=False))
            if len(futures) >= 2 * n_workers:
                break
        if not futures:
            return n_workers
        ac = as_completed(futures)
        for fut in ac:
            done(*fut.result())
            fut.release()
            nxt = next(it, None)
            if nxt is not None:
                ac.add(client.submit(evaluate_chunk, nxt, pure=False))
        return n_workers
    except BaseException:
        if own:
            client.close()
            own = False
        raise
    finally:
        if own:
            client.close()


def read_csv(path: str | os.PathLike) -> tuple[list[str], np.ndarray]:
    """Header and values (float array, one row per design) of a sweep CSV."""
    with open(path, encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
        rows = [[float(x) for x in line.split(",")] for line in fh if line.strip()]
    return header, np.array(rows, dtype=float).reshape(len(rows), len(header))


def _assemble(spec: SweepSpec, parts: Path, n_chunks: int, n_design: int, out: Path,
              pareto_png) -> tuple[tuple[str, ...], dict]:
    header: list[str] | None = None
    wanted = list(dict.fromkeys(c for c in (spec.pareto_comfort, spec.pareto_power, spec.pareto_roll,
                                            spec.pareto_bounce) if c))
    obj: dict[str, list[float]] = {c: [] for c in wanted}
    count = 0
    for k in range(n_chunks):
        with open(_chunk_path(parts, k), encoding="utf-8") as fh:
            h = fh.readline().strip().split(",")
            if header is None:
                header = h
                idx = {c: header.index(c) for c in wanted}
            elif h != header:
                raise HiirsError(f"{_chunk_path(parts, k)}: columns differ from the first chunk")
            for line in fh:
                if not line.strip():
                    continue
                cells = line.rstrip("\n").split(",")
                if int(cells[0]) != count:
                    raise HiirsError(f"{_chunk_path(parts, k)}: design {cells[0]} out of order "
                                     f"(expected {count})")
                for c in wanted:
                    obj[c].append(float(cells[idx[c]]))
                count += 1
    if count != n_design:
        raise HiirsError(f"the chunks hold {count} designs, expected {n_design}")
    assert header is not None
    flags: list[tuple[str, np.ndarray]] = []
    panels = []
    counts: dict[str, int] = {}
    if spec.pareto_comfort and spec.pareto_power:
        m = pareto_mask(obj[spec.pareto_comfort], obj[spec.pareto_power], maximise_b=True)
        flags.append((PARETO_COMFORT, m))
        panels.append((obj[spec.pareto_comfort], obj[spec.pareto_power], m,
                       f"{spec.pareto_comfort} (minimise)", f"{spec.pareto_power} (maximise)"))
    if spec.pareto_roll and spec.pareto_bounce and spec.pareto_roll != spec.pareto_bounce:
        m = pareto_mask(obj[spec.pareto_bounce], obj[spec.pareto_roll])
        flags.append((PARETO_ROLL, m))
        panels.append((obj[spec.pareto_bounce], obj[spec.pareto_roll], m,
                       f"{spec.pareto_bounce} (minimise)", f"{spec.pareto_roll} (minimise)"))
    for name, m in flags:
        counts[name] = int(m.sum())
    columns = tuple(header + [n for n, _ in flags])
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as w:
            w.write(",".join(columns) + "\n")
            row = 0
            for k in range(n_chunks):
                with open(_chunk_path(parts, k), encoding="utf-8") as fh:
                    fh.readline()
                    for line in fh:
                        if not line.strip():
                            continue
                        extra = "".join("," + ("1" if m[row] else "0") for _, m in flags)
                        w.write(line.rstrip("\n") + extra + "\n")
                        row += 1
            w.flush()
            os.fsync(w.fileno())
        os.replace(tmp, out)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    if pareto_png is not None and panels:
        plot_fronts(panels, pareto_png)
    return columns, counts


def run_sweep(spec: SweepSpec, *, out: str | os.PathLike | None = None, scheduler=None,
              workers: int | None = None, resume: bool = False, quiet: bool = False,
              stream=None, on_chunk: Callable[[int], None] | None = None,
              pareto_png: str | os.PathLike | None = None, keep_parts: bool = False,
              block_points: int = DEFAULT_BLOCK_POINTS) -> SweepResult:
    """Run (or resume) a sweep and write its CSV.

    Parameters
    ----------
    spec : SweepSpec
    out : path, optional
        Output CSV (default ``spec.output``).
    scheduler : str or distributed.Client, optional
        ``"tcp://host:port"`` of a Dask scheduler; default: local processes.
    workers : int, optional
        Local processes (default ``os.cpu_count()``; 1 runs in this process).
    resume : bool
        Keep the finished chunks of an interrupted run of the same sweep.
    quiet : bool
        No progress bar.
    stream : file, optional
        Where the progress bar goes (default stderr).
    on_chunk : callable, optional
        Called with the chunk index after each chunk file is written.
    pareto_png : path, optional
        Plot of the Pareto fronts.
    keep_parts : bool
        Keep the work folder after assembling the output.
    block_points : int
        Frequency × design points evaluated together (memory bound).

    Returns
    -------
    SweepResult
    """
    t0 = time.perf_counter()
    out_path = Path(out) if out is not None else Path(spec.output)
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ConfigError("--workers", workers, "a positive integer")
    designs = design_table(spec)
    nd = designs.shape[0]
    cs = spec.chunk_size
    n_chunks = max(1, -(-nd // cs))
    parts = parts_folder(out_path)
    manifest = {"fingerprint": spec.fingerprint(), "n_design": nd, "chunk_size": cs,
                "columns": ["design", *spec.keys, *spec.metric_columns()]}
    _prepare_parts(parts, manifest, resume)
    finished = {k for k in range(n_chunks) if _chunk_path(parts, k).exists()}
    pending = [k for k in range(n_chunks) if k not in finished]
    done_rows = sum(min(cs, nd - k * cs) for k in finished)
    progress = Progress(nd, done_rows, stream=stream, enabled=not quiet)

    def done(k: int, text: str) -> None:
        atomic_write_text(_chunk_path(parts, k), text)
        progress.update(min(cs, nd - k * cs))
        if on_chunk is not None:
            on_chunk(k)

    tasks = _tasks(spec, designs, pending, block_points)
    n_local = workers if workers is not None else (os.cpu_count() or 1)
    try:
        if scheduler is not None:
            backend = "dask"
            _run_dask(tasks, done, scheduler)
        elif n_local == 1 or len(pending) <= 1:
            backend = "serial"
            _run_serial(tasks, done)
        else:
            backend = "process"
            _run_pool(tasks, done, min(n_local, len(pending)))
    finally:
        progress.close()
    columns, counts = _assemble(spec, parts, n_chunks, nd, out_path, pareto_png)
    if not keep_parts:
        for p in parts.glob("chunk-*.csv"):
            p.unlink()
        (parts / "manifest.json").unlink(missing_ok=True)
        try:
            parts.rmdir()
        except OSError:
            pass
    return SweepResult(out_path, nd, n_chunks, len(pending), len(finished), columns, counts,
                       time.perf_counter() - t0, backend)
