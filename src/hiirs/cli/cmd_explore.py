"""``hiirs explore``: the interactive design explorer, a local web page (docs/explore.md).

Serves the page on 127.0.0.1 (another interface only with ``--host``) and opens it in the
browser. Needs the ``explore`` extra (starlette, uvicorn, plotly); without it the command
says in one line how to install it. Ctrl-C stops the server and its simulations.
"""

from __future__ import annotations

import argparse
import importlib.util
import socket
import threading
import webbrowser

from hiirs.errors import ConfigError
from hiirs.output.frames import MissingDependencyError

NAME = "explore"
HELP = "interactive design explorer in the browser: controls, live plots, simulations"
#: the packages of the explore extra
EXTRA = ("starlette", "uvicorn", "plotly")
DEFAULT_PORT = 8765


def port(text: str) -> int:
    """An argparse type for a TCP port: a whole number from 1 to 65535.

    Parameters
    ----------
    text : str

    Returns
    -------
    int
    """
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a port number from 1 to 65535, got {text!r}") from None
    if not 1 <= v <= 65535:
        raise argparse.ArgumentTypeError(f"expected a port number from 1 to 65535, got {text!r}")
    return v


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="A local web page for one configuration: its circuit, a control for "
                                   "every sweepable key, the body accelerations' frequency response, the "
                                   "certified modes, RMS responses and harvested power over speed (all "
                                   "computed as hiirs frf, modes, road and power compute them), simulations "
                                   "with progress, and exports (TOML, CSV, JSON). Needs pip install "
                                   "'hiirs[explore]'.")
    p.add_argument("--port", type=port, default=DEFAULT_PORT, help=f"TCP port (default {DEFAULT_PORT})")
    p.add_argument("--host", default="127.0.0.1",
                   help="interface to serve on (default 127.0.0.1: this computer only)")
    p.add_argument("--no-browser", action="store_true", help="do not open the page in a browser")


def missing_extra() -> list[str]:
    """The packages of the explore extra that are not installed."""
    return [name for name in EXTRA if importlib.util.find_spec(name) is None]


def _socket(host: str, number: int) -> socket.socket:
    """A listening socket on ``host:number``, or a one-line error naming the option."""
    try:
        infos = socket.getaddrinfo(host, number, type=socket.SOCK_STREAM)
    except socket.gaierror as exc:
        raise ConfigError("--host", host, f"an interface of this computer ({exc.strerror})") from None
    family, _, _, _, address = infos[0]
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(address)
    except OSError as exc:
        sock.close()
        raise ConfigError("--port", number, f"a free port on {host} ({exc.strerror})") from None
    sock.listen(64)
    return sock


def run(args) -> int:
    missing = missing_extra()
    if missing:
        raise MissingDependencyError(f"the explorer needs {', '.join(missing)}: pip install 'hiirs[explore]'")
    import uvicorn

    from hiirs.explore.app import create_app
    from hiirs.explore.design import Design
    from hiirs.output.guards import set_memory_limit

    set_memory_limit(args.memory_limit)
    design = Design(args.config, args.overrides)
    sock = _socket(args.host, args.port)
    app = create_app(design)
    shown = f"[{args.host}]" if ":" in args.host else args.host
    url = f"http://{shown}:{sock.getsockname()[1]}/"
    print(f"hiirs explore: {app.state.explorer.design.base.name} on {url} (Ctrl-C to stop)", flush=True)
    if not args.no_browser:
        threading.Timer(0.5, webbrowser.open, args=(url,)).start()
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", access_log=False, lifespan="on"))
    try:
        server.run(sockets=[sock])
    finally:
        app.state.explorer.jobs.close()
        sock.close()
    return 0
