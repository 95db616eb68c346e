"""Running a sweep: chunks, checkpoints, resuming, progress and back ends.

The designs are cut into chunks of ``output.chunk_size`` consecutive rows. Each chunk
is one task: its metrics are computed (in blocks of bounded size, see
:func:`hiirs.sweep.evaluate.evaluate_designs`) and its rows are written atomically to the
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
    (default: every core, ``os.cpu_count()``), forked from a fork server that has
    imported hiirs once (:func:`hiirs.numerics.parallel.process_context`).
``dask``
    ``scheduler="tcp://host:port"`` (or a :class:`distributed.Client`): every chunk is
    a task on that cluster. The workers need hiirs installed; they return the rows and
    this process writes them, so no shared file system is needed.

At most ``2 × workers`` chunks are in flight at once, so the memory of the process
running the sweep stays bounded whatever the number of chunks. The size of the design
table is checked against the memory limit before it is made, and the output paths
before anything is computed.

Interrupts
----------
SIGINT or SIGTERM (to the main process alone or to the whole process group) stops the
workers, keeps the finished chunks and re-raises the interrupt with ``kept = (chunks,
work folder)`` attached, from which the command line prints the ``--resume`` command.
A run that fails before any chunk is finished removes the work folder it created.
"""

from __future__ import annotations

import os
import time
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hiirs.analysis.road_response import BYTES_PER_POINT
from hiirs.config import parse_config
from hiirs.errors import ConfigError
from hiirs.numerics.kernel_cache import compile_notice
from hiirs.output import atomic_write_text, check_output_path
from hiirs.output.guards import check_memory
from hiirs.output.progress import Progress
from hiirs.sweep.assemble import assemble, chunk_path, parts_folder, prepare_parts, read_csv, read_frame
from hiirs.sweep.backends import run_dask, run_pool, run_serial
from hiirs.sweep.designs import design_table
from hiirs.sweep.evaluate import DEFAULT_BLOCK_POINTS, evaluate_designs
from hiirs.sweep.spec import RoadCase, SweepSpec

__all__ = ["ChunkTask", "SweepResult", "Progress", "evaluate_chunk", "run_sweep", "parts_folder",
           "read_csv"]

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
    linearisation: str
    simulation: object = None
    leg_law: str = "relay"


_CONFIGS: dict[int, object] = {}


def _config(toml_text: str):
    key = hash(toml_text)
    if key not in _CONFIGS:
        _CONFIGS.clear()
        _CONFIGS[key] = parse_config(tomllib.loads(toml_text), source="sweep")
    return _CONFIGS[key]


def _fmt(v) -> str:
    if isinstance(v, str):                     # a text cell (a campaign's failure reasons): one CSV cell
        return v.replace(",", ";").replace("\n", " ").replace("\r", " ")
    return repr(float(v))


def evaluate_chunk(task: ChunkTask) -> tuple[int, str]:
    """Compute a chunk.

    Parameters
    ----------
    task : ChunkTask

    Returns
    -------
    index : int
    text : str
        Its CSV text (header and rows).
    """
    cfg = _config(task.config_toml)
    cols = evaluate_designs(cfg, task.keys, task.values, task.metrics, task.roads,
                            n_freq=task.n_freq, band=task.band, coherence=task.coherence,
                            block_points=task.block_points, linearisation=task.linearisation,
                            simulation=task.simulation, leg_law=task.leg_law)
    names = list(cols)
    lines = [",".join(["design", *task.keys, *names])]
    arrays = [cols[c] for c in names]
    for r in range(task.values.shape[0]):
        lines.append(",".join([str(task.start + r), *(_fmt(v) for v in task.values[r]),
                               *(_fmt(a[r]) for a in arrays)]))
    return task.index, "\n".join(lines) + "\n"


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
    pareto : Mapping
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
    pareto: Mapping
    seconds: float
    backend: str

    def to_dataframe(self):
        """The output table, read back from :attr:`path` (needs ``pip install hiirs[io]``).

        Returns
        -------
        pandas.DataFrame
            As :func:`hiirs.sweep.assemble.read_frame`: index ``design``, one column per
            swept key and metric, units in ``attrs["units"]``.
        """
        return read_frame(self.path)

    def to_parquet(self, path: str | os.PathLike) -> None:
        """Write the output table as Parquet (atomically; needs pyarrow: ``pip install hiirs[io]``).

        Parameters
        ----------
        path : str or path-like
            The Parquet file; its metadata holds the units and the current provenance.
        """
        from hiirs.output.frames import write_parquet

        df = self.to_dataframe()
        write_parquet(df, path, units=df.attrs["units"])

    def _repr_html_(self) -> str:
        """What the run did: designs, chunks, back end, output columns and Pareto rows."""
        from hiirs.output import html

        rows = [("output", str(self.path)), ("designs", self.n_design),
                ("chunks", f"{self.n_chunks} ({self.computed} computed, {self.skipped} resumed)"),
                ("back end", self.backend), ("seconds", self.seconds),
                ("columns", ", ".join(self.columns))]
        rows += [(f"Pareto rows: {k}", v) for k, v in self.pareto.items()]
        return html.block("SweepResult", html.table(rows, caption="sweep"))


def _remove_parts(parts: Path) -> None:
    for p in parts.glob("chunk-*.csv"):
        p.unlink()
    (parts / "manifest.json").unlink(missing_ok=True)
    try:
        parts.rmdir()
    except OSError:
        pass


def _tasks(spec: SweepSpec, designs: np.ndarray, pending: list[int], block_points: int):
    cs = spec.chunk_size
    for k in pending:
        start = k * cs
        yield ChunkTask(k, start, spec.config.toml, spec.keys, designs[start:start + cs],
                        spec.metrics, spec.roads, spec.n_freq, spec.band, spec.coherence,
                        block_points, spec.linearisation, spec.simulation, spec.leg_law)


def design_count(spec: SweepSpec) -> int:
    """The number of designs of a sweep, computed without making the design table.

    Parameters
    ----------
    spec : SweepSpec

    Returns
    -------
    int
    """
    if spec.method != "grid":
        return int(spec.n)
    n = 1
    for p in spec.parameters:
        n *= len(p.values) if p.values else (p.points if p.points is not None else spec.n)
    return int(n)


def _check_size(spec: SweepSpec, block_points: int) -> None:
    nd = design_count(spec)
    d = max(1, len(spec.parameters))
    key = "sampling.n" if spec.method != "grid" else "sampling.n / parameters.*.points"
    check_memory(float(nd) * (96.0 + 16.0 * d), f"the table of {nd:.3g} designs", key, nd, "fewer designs")
    if spec.roads:                               # a block holds block_points, or one design's whole grid
        check_memory(max(spec.n_freq, block_points) * BYTES_PER_POINT, "the road response of one design",
                     "metrics.n_freq", spec.n_freq, "fewer frequency points")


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
    check_output_path(out_path, "--out")
    if pareto_png is not None:
        check_output_path(pareto_png, "--pareto")
    _check_size(spec, block_points)
    designs = design_table(spec)
    nd = designs.shape[0]
    cs = spec.chunk_size
    n_chunks = max(1, -(-nd // cs))
    parts = parts_folder(out_path)
    created = not parts.exists()
    manifest = {"fingerprint": spec.fingerprint(), "n_design": nd, "chunk_size": cs,
                "columns": ["design", *spec.keys, *spec.metric_columns()]}
    prepare_parts(parts, manifest, resume)
    finished = {k for k in range(n_chunks) if chunk_path(parts, k).exists()}
    pending = [k for k in range(n_chunks) if k not in finished]
    done_rows = sum(min(cs, nd - k * cs) for k in finished)
    progress = Progress(nd, done_rows, stream=stream, enabled=not quiet)
    if spec.linearisation == "simulation" and pending:   # the bar stands still while the engine compiles
        notice = compile_notice(spec.simulation.method)
        if notice:
            progress.note(f"sweep: {notice}")

    def done(k: int, text: str) -> None:
        atomic_write_text(chunk_path(parts, k), text)
        progress.update(min(cs, nd - k * cs))
        if on_chunk is not None:
            on_chunk(k)

    tasks = _tasks(spec, designs, pending, block_points)
    n_local = workers if workers is not None else (os.cpu_count() or 1)
    backend = "serial"
    try:
        if scheduler is not None:
            backend = "dask"
            run_dask(tasks, done, evaluate_chunk, scheduler)
        elif n_local == 1 or len(pending) <= 1:
            run_serial(tasks, done, evaluate_chunk)
        else:
            backend = "process"
            run_pool(tasks, done, evaluate_chunk, min(n_local, len(pending)))
    except KeyboardInterrupt as exc:
        progress.close()
        exc.kept = (sum(1 for _ in parts.glob("chunk-*.csv")), str(parts))
        raise
    except BaseException:
        progress.close()
        if created and not any(parts.glob("chunk-*.csv")):
            _remove_parts(parts)
        raise
    progress.close()
    columns, counts = assemble(spec, parts, n_chunks, nd, out_path, pareto_png)
    if not keep_parts:
        _remove_parts(parts)
    return SweepResult(out_path, nd, n_chunks, len(pending), len(finished), columns, counts,
                       time.perf_counter() - t0, backend)
