"""Importing hiirs, or making its figures, never changes the user's matplotlib backend.

Run in a fresh interpreter with ``MPLBACKEND`` naming a non-interactive backend other
than Agg (``svg`` needs no display): every module under ``hiirs`` is imported, then a
figure is written through :mod:`hiirs.output.plotting`, and the backend must still be ``svg``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

BACKEND = "svg"

_SCRIPT = textwrap.dedent("""
    import importlib, json, pkgutil, sys, traceback
    import numpy as np
    import matplotlib
    import hiirs

    before = matplotlib.get_backend()
    failed = {}
    changed_by = []
    for info in pkgutil.walk_packages(hiirs.__path__, "hiirs."):
        try:
            importlib.import_module(info.name)
        except Exception:
            failed[info.name] = traceback.format_exc(limit=3)
            continue
        if matplotlib.get_backend() != before and not changed_by:
            changed_by.append(info.name)
    after_import = matplotlib.get_backend()

    from hiirs.config import build_system, load_config
    from hiirs.output.plotting import plot_frf
    from hiirs.system import frequency_response

    response = frequency_response(build_system(load_config()), 2j * np.pi * np.geomspace(0.5, 20.0, 20))
    plot_frf(response, sys.argv[1], title="backend check")
    after_figure = matplotlib.get_backend()
    with open(sys.argv[1], "rb") as fh:
        png = fh.read(8) == b"\\x89PNG\\r\\n\\x1a\\n"
    print(json.dumps({"before": before, "after_import": after_import, "after_figure": after_figure,
                      "changed_by": changed_by, "failed": failed, "png": png,
                      "pyplot_figures": len(sys.modules["matplotlib.pyplot"].get_fignums())
                      if "matplotlib.pyplot" in sys.modules else 0}))
""")


def _run(tmp_path) -> dict:
    env = dict(os.environ, MPLBACKEND=BACKEND)
    proc = subprocess.run([sys.executable, "-c", _SCRIPT, str(tmp_path / "frf.png")], env=env,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_importing_every_module_and_plotting_keeps_the_backend(tmp_path):
    out = _run(tmp_path)
    assert out["failed"] == {}, "modules that do not import: " + "\n".join(
        f"{k}:\n{v}" for k, v in out["failed"].items())
    assert out["before"].lower() == BACKEND
    assert out["changed_by"] == [], f"importing {out['changed_by'][0]} changed the backend"
    assert out["after_import"] == out["before"]
    assert out["after_figure"] == out["before"]
    assert out["png"]
    assert out["pyplot_figures"] == 0  # figures of hiirs.output.plotting are not registered with pyplot
