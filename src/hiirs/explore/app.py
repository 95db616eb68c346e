"""The explorer's web application (Starlette): one page, its scripts, and a JSON API.

Routes
------
``GET /``                       the page (``static/index.html``)
``GET /static/<file>``          its script and style sheet (only the files of ``static/``)
``GET /vendor/plotly.min.js``   plotly.js, from the installed ``plotly`` package
``GET /api/controls``           the sweepable keys with unit, bound and configured value
``GET /api/circuit.svg``        the schematic ``hiirs circuit`` draws (``POST``: of a design)
``POST /api/linear``            frequency response, RMS responses and harvested power over speed
                                (``views``: ``["frf"]``, ``["road"]`` or both, the default)
``POST /api/modes``             the certified modes of both cars
``POST /api/simulate``          start a simulation; answers its id and the statistical linearisation
``GET /api/jobs/<id>``          a simulation's progress and result; ``POST .../cancel`` ends it
``POST /api/export/toml``       the design as a TOML configuration
``POST /api/export/<view>.<fmt>``  a plot's data as CSV or JSON

Every error is a JSON answer ``{"error": one line, "key": ...}`` (400 for bad input, 500
otherwise), never a traceback. Computations run one at a time (the provenance stamped on
their results is the process's current one); each answer carries its computing time
(``compute_s`` and a ``Server-Timing`` header) and when the server had the request and the
answer (``served_s``, seconds on the server's monotonic clock: differences only).
"""

from __future__ import annotations

import importlib.util
import json
import tempfile
import threading
import time
from contextlib import asynccontextmanager
from dataclasses import replace
from pathlib import Path

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Route

from hiirs.config.physical import model_from_options
from hiirs.errors import ConfigError, HiirsError
from hiirs.explore.ahead import ModesAhead
from hiirs.explore.design import Design
from hiirs.explore.exports import FORMATS, clean, export_text
from hiirs.explore.jobs import DEFAULT_DURATION, Jobs, SimulationRequest
from hiirs.explore.views import (FRF_POINTS, ROAD_POINTS, check_speeds, frf_grid, frf_view, road_view,
                                 statlin_estimate, systems)
from hiirs.export.circuit import write_circuit
from hiirs.output import set_current
from hiirs.road.settings import road_spectrum

__all__ = ["create_app", "STATIC", "plotly_js", "DEFAULT_SPEEDS"]

STATIC = Path(__file__).resolve().parent / "static"
#: the files of the page
STATIC_FILES = ("index.html", "app.js", "style.css")
#: speeds of the road and power plots until the page asks for others, km/h
DEFAULT_SPEEDS = (20.0, 40.0, 60.0, 80.0, 100.0, 120.0)

#: the linear views a request may ask for (``views``): the frequency response; the road's RMS
#: responses and harvested power over speed. The page asks for each on its own, and draws the
#: first answered while the server computes the other
LINEAR_VIEWS = ("frf", "road")


def plotly_js() -> Path:
    """plotly.min.js of the installed ``plotly`` package (its package data)."""
    spec = importlib.util.find_spec("plotly")
    if spec is None or not spec.submodule_search_locations:
        raise ConfigError("plotly", None, "the plotly package: pip install 'hiirs[explore]'")
    path = Path(list(spec.submodule_search_locations)[0]) / "package_data" / "plotly.min.js"
    if not path.is_file():
        raise ConfigError("plotly", str(path), "a plotly package with package_data/plotly.min.js")
    return path


def _json(data, status: int = 200, compute_s: float | None = None) -> Response:
    headers = {} if compute_s is None else {"Server-Timing": f"compute;dur={1e3 * compute_s:.3f}"}
    body = json.dumps(clean(data), allow_nan=False, separators=(",", ":"))
    return Response(body, status_code=status, media_type="application/json", headers=headers)


def _error(exc: BaseException, status: int) -> Response:
    doc = {"error": " ".join(str(exc).split()) or type(exc).__name__}
    if isinstance(exc, ConfigError):
        doc.update(key=exc.key, value=repr(exc.value) if not isinstance(exc.value, str) else exc.value,
                   expected=exc.expected)
    return _json(doc, status)


async def _body(request: Request) -> dict:
    try:
        doc = await request.json()
    except (ValueError, UnicodeDecodeError, RecursionError):     # nested past the parser's depth too
        raise ConfigError("request", "(body)", "a JSON object") from None
    if not isinstance(doc, dict):
        raise ConfigError("request", doc, "a JSON object")
    return doc


class Explorer:
    """The state of one server: the base design, the simulations, the computing lock."""

    def __init__(self, design: Design) -> None:
        self.design = design
        self.jobs = Jobs()
        self.ahead = ModesAhead()
        self.lock = threading.Lock()
        self._cars: tuple = ((), None)      # the last linear request's design and its cars

    def compute(self, values, fn):
        """``fn(cfg, sets)`` for the design of ``values``, one computation at a time, timed."""
        with self.lock:
            t0 = time.perf_counter()
            cfg, sets = self.design.config(values or {})
            prov = self.design.provenance(cfg, sets)
            set_current(prov)
            try:
                out = fn(cfg, sets)
            finally:
                set_current(None)
            return out, prov, time.perf_counter() - t0

    def linear(self, doc: dict):
        """The response and road views of a request's design (``values``, ``road_class``, ``speeds``,
        ``views``: a list of :data:`LINEAR_VIEWS`, default both)."""
        road_class = str(doc.get("road_class", "B")).strip().upper()
        speeds = check_speeds(doc.get("speeds", list(DEFAULT_SPEEDS)))
        views = doc.get("views", list(LINEAR_VIEWS))
        if (not isinstance(views, list) or not views or len(set(views)) != len(views)
                or not all(isinstance(v, str) and v in LINEAR_VIEWS for v in views)):
            raise ConfigError("views", views, f"a list of {' and '.join(LINEAR_VIEWS)}, each once")

        def fn(cfg, sets):
            key, cars = self._cars
            if cars is None or key != tuple(sets):   # the other view of the same design: its cars again
                cars = systems(cfg)
                self._cars = (tuple(sets), cars)
            out = {"sets": sets}
            if "frf" in views:
                out["frf"] = frf_view(cars, frf_grid(FRF_POINTS))
            if "road" in views:
                out["road"] = road_view(cfg, cars, road_class, speeds, ROAD_POINTS)
            # the modes the page asks for next, started once a view is computed: their workers,
            # running meanwhile, would slow it (docs/explore.md, Latency)
            self.ahead.start(tuple(sets), cfg, doc.get("page"))
            return out

        return self.compute(doc.get("values"), fn)

    def modes(self, doc: dict):
        """The certified modes of both cars of a request's design.

        They are computed ahead (started by a linear request of the design, or here): the request
        waits for them outside the computing lock, so that other requests (another tab's
        views, a simulation) are served meanwhile.
        """
        def fn(cfg, sets):
            self.ahead.start(tuple(sets), cfg, doc.get("page"))
            return cfg, sets

        (cfg, sets), prov, seconds = self.compute(doc.get("values"), fn)
        t1 = time.perf_counter()
        modes = self.ahead.result(tuple(sets), cfg)
        return {"modes": modes, "sets": sets}, prov, seconds + time.perf_counter() - t1

    def circuit(self, values=None) -> str:
        """The SVG ``hiirs circuit`` draws for a design (its title and the motors' loads show the values)."""

        def fn(cfg, sets):
            with tempfile.TemporaryDirectory() as tmp:
                path = Path(tmp) / "circuit.svg"
                write_circuit(cfg, path)
                return path.read_text("utf-8")

        return self.compute(values or {}, fn)[0]

    def simulate(self, doc: dict):
        """Start a simulation of a request's design (its laws and road checked first) and estimate it."""
        charge = doc.get("charge_pressure") or None
        req = SimulationRequest(self.design.source, self.design.base_sets, (), str(doc.get("road_class", "B")).upper(),
                                doc.get("speed", 72.0), doc.get("duration", DEFAULT_DURATION),
                                linear=doc.get("linear", False), charge_pressure=charge)
        req.check()

        def fn(cfg, sets):
            road_spectrum(cfg.road, req.road_class)   # an unknown class fails before anything starts
            model_from_options(cfg, linear=req.linear, charge_pressure=req.charge_pressure)   # so do the laws
            run = replace(req, sets=tuple(sets))
            estimate = statlin_estimate(cfg, req.road_class, float(req.speed_kmh))
            return {"id": self.jobs.start(run), "statlin": estimate}

        return self.compute(doc.get("values"), fn)


def create_app(design: Design) -> Starlette:
    """The application serving ``design``.

    Parameters
    ----------
    design : Design

    Returns
    -------
    starlette.applications.Starlette
        ``app.state.explorer`` holds the :class:`Explorer` (its simulations end with the app).
    """
    ex = Explorer(design)

    def api(fn):
        async def endpoint(request: Request) -> Response:
            try:
                return await fn(request)
            except HiirsError as exc:
                return _error(exc, 400)
            except MemoryError:
                return _json({"error": "out of memory: ask for a smaller computation"}, 500)
            except Exception as exc:  # noqa: BLE001 - the page shows one line, never a traceback
                return _json({"error": f"internal error: {type(exc).__name__}: {' '.join(str(exc).split())}"}, 500)
        return endpoint

    async def index(request: Request) -> Response:
        return FileResponse(STATIC / "index.html", media_type="text/html")

    async def static(request: Request) -> Response:
        name = request.path_params["path"]
        path = (STATIC / name).resolve()
        if name not in STATIC_FILES or path.parent != STATIC or not path.is_file():
            return _json({"error": f"no such file: {name!r}; the page's files are {', '.join(STATIC_FILES)}",
                          "key": "path", "value": name}, 404)
        return FileResponse(path)

    async def vendor(request: Request) -> Response:
        return FileResponse(plotly_js(), media_type="text/javascript")

    async def controls(request: Request) -> Response:
        d = ex.design
        return _json({"name": d.base.name, "source": d.source or "paper", "base_sets": list(d.base_sets),
                      "controls": [c.to_dict() for c in d.controls.values()], "road_classes": list("ABCDEFGH"),
                      "speeds_kmh": list(DEFAULT_SPEEDS), "duration_s": DEFAULT_DURATION,
                      "frf_points": FRF_POINTS, "road_points": ROAD_POINTS})

    async def circuit(request: Request) -> Response:
        values = (await _body(request)).get("values") if request.method == "POST" else None
        return Response(await run_in_threadpool(ex.circuit, values), media_type="image/svg+xml")

    def computed(method):
        async def endpoint(request: Request) -> Response:
            t_in = time.perf_counter()
            doc = await _body(request)
            out, prov, seconds = await run_in_threadpool(method, doc)
            return _json({**out, "provenance": prov.to_dict(), "compute_s": seconds,
                          "served_s": [t_in, time.perf_counter()]}, compute_s=seconds)
        return endpoint

    async def job(request: Request) -> Response:
        return _json(await run_in_threadpool(ex.jobs.status, request.path_params["id"]))

    async def cancel(request: Request) -> Response:
        return _json(await run_in_threadpool(ex.jobs.cancel, request.path_params["id"]))

    async def export_toml(request: Request) -> Response:
        doc = await _body(request)
        text = await run_in_threadpool(ex.design.toml, doc.get("values") or {})
        return Response(text, media_type="application/toml",
                        headers={"Content-Disposition": 'attachment; filename="design.toml"'})

    async def export_view(request: Request) -> Response:
        view, fmt = request.path_params["view"], request.path_params["fmt"]
        doc = await _body(request)
        text = await run_in_threadpool(_export, ex, view, fmt, doc)
        return Response(text, media_type=FORMATS[fmt],
                        headers={"Content-Disposition": f'attachment; filename="{view}.{fmt}"'})

    @asynccontextmanager
    async def lifespan(app):
        yield
        ex.jobs.close()
        ex.ahead.close()

    routes = [Route("/", index), Route("/static/{path:path}", api(static)), Route("/vendor/plotly.min.js", api(vendor)),
              Route("/api/controls", api(controls)), Route("/api/circuit.svg", api(circuit), methods=["GET", "POST"]),
              Route("/api/linear", api(computed(ex.linear)), methods=["POST"]),
              Route("/api/modes", api(computed(ex.modes)), methods=["POST"]),
              Route("/api/simulate", api(computed(ex.simulate)), methods=["POST"]),
              Route("/api/jobs/{id}", api(job)), Route("/api/jobs/{id}/cancel", api(cancel), methods=["POST"]),
              Route("/api/export/toml", api(export_toml), methods=["POST"]),
              Route("/api/export/{view}.{fmt}", api(export_view), methods=["POST"])]
    app = Starlette(routes=routes, lifespan=lifespan)
    app.state.explorer = ex
    return app


def _export(ex: Explorer, view: str, fmt: str, doc: dict) -> str:
    """The text of one export: the view recomputed for the design of the request (or a finished run)."""
    if fmt not in FORMATS:
        raise ConfigError("format", fmt, f"one of {', '.join(FORMATS)}")
    if view == "simulation":
        status = ex.jobs.status(str(doc.get("job")))
        if status["state"] != "done":
            raise ConfigError("job", doc.get("job"), "a finished simulation")
        cfg, sets = ex.design.config(doc.get("values") or {})
        return export_text(view, fmt, status["result"], ex.design.provenance(cfg, sets))
    if view in ("frf", "road"):
        out, prov, _ = ex.linear(doc)
    elif view == "modes":
        out, prov, _ = ex.modes(doc)
    else:
        raise ConfigError("view", view, "one of frf, modes, road, simulation")
    return export_text(view, fmt, out[view], prov)
