"""``hiirs explore``: an interactive design explorer in the browser (needs ``pip install hiirs[explore]``).

* :mod:`hiirs.explore.design`: the controls (sweepable keys) and the designs made from them;
* :mod:`hiirs.explore.views`: the linear views, computed by the functions of the commands;
* :mod:`hiirs.explore.jobs`: simulations in worker processes, with progress, cancellable;
* :mod:`hiirs.explore.exports`: each plot's data as CSV or JSON with units and provenance;
* :mod:`hiirs.explore.app`: the Starlette application (the only module that imports starlette);
* ``static/``: the page (index.html, app.js, style.css); plotly.js comes from the plotly package.

docs/explore.md describes the page.
"""
