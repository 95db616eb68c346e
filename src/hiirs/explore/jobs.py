"""Simulations of the explorer: each in a process of its own, with progress, cancellable.

A run is what ``hiirs simulate --road-class C --speed V --duration T`` does
(:func:`hiirs.simulation.simulate.simulate` of the physical model charged as the configuration
says, started static over the road, summarised by :func:`hiirs.analysis.time_summary.summarize`),
in a process of its own: the server stays responsive, and cancelling ends the process. Where the
platform has it the process is forked from a fork server started with the server, which has
imported this module (the simulation, the road, the output) once: a run starts in milliseconds
instead of importing everything again (elsewhere each run is spawned). The child
sends its progress (simulated seconds) and then its result or a one-line error through a pipe;
a run nobody has asked about for :data:`ABANDONED_S` seconds (its tab was closed) is ended.
"""

from __future__ import annotations

import math
import signal
import threading
import time
import traceback
import uuid
from dataclasses import dataclass, field

import numpy as np

from hiirs import defaults
from hiirs.analysis.campaign_run import start_state
from hiirs.analysis.time_summary import DEFAULT_VAPOUR_PRESSURE, summarize
from hiirs.analysis.time_traces import time_series_columns
from hiirs.config import load_config, with_overrides
from hiirs.config.physical import model_from_options
from hiirs.config.plausible import check_physical
from hiirs.errors import ConfigError, HiirsError
from hiirs.numerics.kernel_cache import compile_notice
from hiirs.numerics.ode.methods import default_method
from hiirs.numerics.parallel import process_context
from hiirs.output import set_current
from hiirs.road.speed import kmh_to_ms
from hiirs.simulation.inputs import SynthesisedRoad
from hiirs.simulation.simulate import simulate

__all__ = ["SimulationRequest", "Jobs", "run_simulation", "ABANDONED_S", "MAX_DURATION", "DEFAULT_DURATION"]

#: default simulated time of a run, s (short: the page is for exploring)
DEFAULT_DURATION = 5.0
#: longest run the page starts, s
MAX_DURATION = 120.0
#: start-up interval left out of the summary: this fraction of the run, at most MAX_DISCARD s (as hiirs simulate)
DISCARD_FRACTION, MAX_DISCARD = 0.2, 2.0
#: samples of each trace sent to the page
TRACE_POINTS = 1500
#: a run not polled for this long is ended, s
ABANDONED_S = 60.0
#: seconds between progress messages of a run
PROGRESS_INTERVAL = 0.1


@dataclass(frozen=True)
class SimulationRequest:
    """What to simulate: the design (base configuration and assignments), the road and the laws.

    ``linear`` and ``charge_pressure`` are ``hiirs simulate --linear`` and ``--charge-pressure``
    (default: the nonlinear laws charged as the configuration says).
    """

    source: str | None
    base_sets: tuple[str, ...]
    sets: tuple[str, ...]
    road_class: str
    speed_kmh: float
    duration: float
    seed: int = 0
    linear: bool = False
    charge_pressure: str | float | None = None

    def check(self) -> None:
        """Refuse a duration or speed the page should not start (one-line errors naming them)."""
        d, shortest = self.duration, 4 * float(defaults.get("simulation.output_step"))
        if isinstance(d, bool) or not isinstance(d, (int, float)) or not (math.isfinite(d) and shortest <= d <= MAX_DURATION):
            raise ConfigError("duration", d, f"a simulated time in s between {shortest:g} and {MAX_DURATION:g}")
        check_physical("speed", self.speed_kmh, "speed")
        if not isinstance(self.linear, bool):
            raise ConfigError("linear", self.linear, "true or false")
        p = self.charge_pressure
        if p is not None and (isinstance(p, bool) or not isinstance(p, (int, float, str))):
            raise ConfigError("--charge-pressure", p, "an absolute pressure, e.g. '1.77 MPa'")


def _traces(columns, n: int = TRACE_POINTS) -> dict:
    """The body accelerations, pressures, motor speeds and electrical powers, thinned to ``n`` samples."""
    t = columns[0][2]
    pick = np.unique(np.linspace(0, t.size - 1, min(n, t.size)).astype(int))
    keep = ("heave_acc", "roll_acc", "pitch_acc", "pressure[", "motor_speed[", "electrical_power[")
    return {"t": t[pick], "series": [{"name": name, "unit": unit, "values": v[pick]} for name, unit, v in columns[1:]
                                     if name.startswith(keep)]}


def run_simulation(req: SimulationRequest, progress=None, note=None) -> dict:
    """Simulate a design on a synthesised road; the result as the page shows it.

    Parameters
    ----------
    req : SimulationRequest
    progress : callable, optional
        Called with the simulated time reached, s.
    note : callable, optional
        Called with one line before a run that compiles the engine first (its first run after
        an install, about a minute in which the progress stands still).

    Returns
    -------
    dict
        ``summary`` (``summary.json`` of ``hiirs simulate``, energy balance included), ``traces``
        and ``run`` (input, duration, counts).
    """
    req.check()
    cfg = load_config(req.source, req.base_sets)
    if req.sets:
        cfg = with_overrides(cfg, req.sets)
    model = model_from_options(cfg, linear=req.linear, charge_pressure=req.charge_pressure)
    system = model.system
    speed = kmh_to_ms(req.speed_kmh, "speed")
    dt = float(defaults.get("simulation.output_step"))   # that of hiirs simulate
    road = SynthesisedRoad.from_config(cfg, system.mechanics, req.road_class, speed, req.duration, req.seed, dt)
    t = dt * np.arange(int(math.floor(req.duration / dt + 1e-9)) + 1)
    discard = min(MAX_DISCARD, DISCARD_FRACTION * req.duration)
    method = default_method()                    # the compiled engine where numba is installed, as campaigns
    notice = compile_notice(method, linear=req.linear)
    if notice and note is not None:
        note(notice)
    sim = simulate(model, road, (0.0, float(t[-1])), t, method=method, rtol=1e-5, atol=1e-5,
                   max_step=road.max_step, progress=progress, energy=True,
                   initial_state=start_state(model, road, "road"))
    summary = summarize(sim, system, discard=discard, band=tuple(cfg.analysis.band), linear=req.linear,
                        vapour_pressure=DEFAULT_VAPOUR_PRESSURE)
    return {"summary": summary.to_dict(), "traces": _traces(time_series_columns(sim, system, road)),
            "run": {"road_class": req.road_class, "speed_kmh": req.speed_kmh, "duration_s": float(t[-1]),
                    "dt_s": dt, "discard_s": discard, "seed": req.seed, "method": method, "engine": sim.engine,
                    "laws": "linear" if req.linear else "nonlinear",
                    "charge_pressure_pa": model.charge_pressure, "wall_time_s": sim.wall_time,
                    "rhs_evaluations": sim.n_rhs}}


def _child(conn, req: SimulationRequest) -> None:
    """The run: progress messages, then ``("done", result)`` or ``("error", line)``."""
    set_current(None)
    last = [0.0]

    def progress(done: float) -> None:
        now = time.monotonic()
        if now - last[0] >= PROGRESS_INTERVAL:
            last[0] = now
            conn.send(("progress", float(done)))

    try:
        conn.send(("done", run_simulation(req, progress, note=lambda text: conn.send(("note", text)))))
    except HiirsError as exc:
        conn.send(("error", " ".join(str(exc).split())))
    except Exception as exc:  # noqa: BLE001 - any failure of the run is reported on the page, in one line
        where = traceback.extract_tb(exc.__traceback__)[-1]
        conn.send(("error", f"the simulation failed: {type(exc).__name__}: {' '.join(str(exc).split())} "
                            f"(in {where.name})"))
    finally:
        conn.close()


def _worker(conn, req: SimulationRequest) -> None:
    """The worker process. Ctrl-C in the terminal reaches the whole process group: the worker
    ignores it, and the server, which prints the one line, ends it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _child(conn, req)


@dataclass
class _Job:
    process: object
    conn: object
    total: float
    done: float = 0.0
    state: str = "running"
    result: dict | None = None
    error: str | None = None
    note: str = ""
    seen: float = field(default_factory=time.monotonic)


class Jobs:
    """The simulations of one server, by id."""

    def __init__(self) -> None:
        self._ctx = process_context([__name__])
        self._jobs: dict[str, _Job] = {}
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._reaper = threading.Thread(target=self._watch, name="hiirs-explore-reaper", daemon=True)
        self._reaper.start()

    def _watch(self) -> None:
        """Every few seconds, end the runs nobody asks about (:data:`ABANDONED_S`)."""
        while not self._stop.wait(min(10.0, ABANDONED_S / 4)):
            with self._lock:
                self._reap()

    def start(self, req: SimulationRequest) -> str:
        """Start a run in a process of its own.

        Parameters
        ----------
        req : SimulationRequest

        Returns
        -------
        str
            The run's id.
        """
        req.check()
        parent, child = self._ctx.Pipe(duplex=False)
        proc = self._ctx.Process(target=_worker, args=(child, req), daemon=True)
        proc.start()
        child.close()
        job_id = uuid.uuid4().hex
        with self._lock:
            self._reap()
            self._jobs[job_id] = _Job(proc, parent, float(req.duration))
        return job_id

    def status(self, job_id: str) -> dict:
        """State (running, done, failed, cancelled), progress, and the result or error when there.

        Parameters
        ----------
        job_id : str

        Returns
        -------
        dict
            ``id``, ``state``, ``done_s``, ``total_s``, ``note`` (what the run is doing before its
            first step, e.g. compiling the engine; ``""`` otherwise), and ``result`` or ``error``.
        """
        with self._lock:
            job = self._job(job_id)
            job.seen = time.monotonic()
            self._drain(job)
            out = {"id": job_id, "state": job.state, "done_s": job.done, "total_s": job.total, "note": job.note}
            if job.state == "done":
                out["result"] = job.result
            if job.error is not None:
                out["error"] = job.error
            return out

    def cancel(self, job_id: str) -> dict:
        """End a run (its process).

        Parameters
        ----------
        job_id : str

        Returns
        -------
        dict
            ``id`` and ``state``.
        """
        with self._lock:
            job = self._job(job_id)
            self._drain(job)
            if job.state == "running":
                self._end(job, "cancelled")
            return {"id": job_id, "state": job.state}

    def close(self) -> None:
        """End every run (the server stops)."""
        self._stop.set()
        with self._lock:
            for job in self._jobs.values():
                if job.state == "running":
                    self._end(job, "cancelled")

    def _job(self, job_id: str) -> _Job:
        job = self._jobs.get(job_id)
        if job is None:
            raise ConfigError("job", job_id, "the id of a simulation this server started")
        return job

    def _drain(self, job: _Job) -> None:
        if job.state != "running":
            return
        try:
            while job.conn.poll():
                kind, payload = job.conn.recv()
                if kind == "progress":
                    job.done = max(job.done, payload)
                elif kind == "note":
                    job.note = payload
                elif kind == "done":
                    job.result, job.done, job.state = payload, job.total, "done"
                else:
                    job.error, job.state = payload, "failed"
        except (EOFError, OSError):
            pass
        if job.state == "running" and not job.process.is_alive() and not job.conn.poll():
            job.error = f"the simulation process ended without a result (exit code {job.process.exitcode})"
            job.state = "failed"
        if job.state != "running":
            job.conn.close()
            job.process.join(timeout=1.0)

    def _end(self, job: _Job, state: str) -> None:
        job.process.terminate()
        job.process.join(timeout=5.0)
        job.conn.close()
        job.state = state

    def _reap(self) -> None:
        """End the runs nobody polled for :data:`ABANDONED_S` and forget finished ones polled long ago."""
        now = time.monotonic()
        for job_id, job in list(self._jobs.items()):
            if now - job.seen > ABANDONED_S:
                if job.state == "running":
                    self._end(job, "cancelled")
                del self._jobs[job_id]
