"""The report section of a comfort–energy front (``hiirs report --front DIR``): the front that
``hiirs optimise`` wrote into ``DIR/front.json``, drawn and tabulated against the traditional
car and the paper preset's linear prediction (docs/optimise.md)."""

from __future__ import annotations

import json
from pathlib import Path

from hiirs.config import Config
from hiirs.errors import ConfigError
from hiirs.optimise.figure import plot_front
from hiirs.output.files import check_input_path
from hiirs.output.plotting import figure_png
from hiirs.report.document import Figure, Section, Table

__all__ = ["read_front", "front_step"]

_NEEDED = ("configuration", "objectives", "roads", "points", "base", "references", "units", "search", "verification")


def read_front(folder: str | Path, key: str = "--front") -> dict:
    """The document of an ``hiirs optimise`` output folder, checked before any report is made.

    Parameters
    ----------
    folder : path
        The folder (its ``front.json``).
    key : str
        The option that named it.

    Returns
    -------
    dict
    """
    path = check_input_path(Path(folder) / "front.json", key)
    try:
        doc = json.loads(path.read_text("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(key, str(folder), f"a folder written by hiirs optimise ({exc})") from None
    if not isinstance(doc, dict) or any(k not in doc for k in _NEEDED):
        raise ConfigError(key, str(folder), f"a folder written by hiirs optimise (front.json with {list(_NEEDED)})")
    return doc


def _rows(doc: dict) -> tuple:
    comfort, power = doc["objectives"]["comfort"], doc["objectives"]["power"]
    rows = []
    for label, p in [(str(p["design"]), p) for p in doc["points"]] + [(doc["configuration"], doc["base"])]:
        for road in doc["roads"]:
            c, w = p["metrics"][comfort][road], p["metrics"][power][road]
            rows.append((label, road, p.get("rank"), "yes" if p["verified"] else "no",
                         c["surrogate"], c["simulated_mean"], c["simulated_ci95"], c["difference"],
                         w["surrogate"], w["simulated_mean"], w["simulated_ci95"], w["difference"]))
    return tuple(rows)


def _text(doc: dict) -> str:
    sr, v, refs = doc["search"], doc["verification"], doc["references"]
    comfort, power = doc["objectives"]["comfort"], doc["objectives"]["power"]
    road = doc["objectives"]["road"]
    trad = refs["traditional"][road][comfort]
    lin = {k: r for k, r in refs.items() if k != "traditional"}
    lin_text = "; ".join(f"the {k.replace('_', ' ')} model {r[road][comfort]:.3g} {doc['units'][comfort]} "
                         f"and {r[road][power]:.3g} {doc['units'][power]}" for k, r in lin.items())
    return (f"The comfort–energy front of `{doc['configuration']}` written by `hiirs optimise`: "
            f"{sr['algorithm']} on the {sr['surrogate']} ({sr['population']} designs × {sr['generations'] + 1} "
            f"generations, {sr['evaluations']} evaluated, {sr['feasible']} feasible, {sr['wall_time_s']:.1f} s), "
            f"minimising `{comfort}` and maximising `{power}` on {road.replace('_', ' ')}. Every one of the "
            f"{v['points']} front points and the configuration itself were simulated ({v['seeds']} seeds × "
            f"{v['duration_s']:g} s after {v['warmup_s']:g} s, `{v['method']}`, {v['wall_time_s']:.1f} s); "
            f"{v['verified']} are within {100 * v['tolerance']:g} % of their ensemble mean in comfort and power on "
            f"every road, the others are marked. On {road.replace('_', ' ')} the traditional car rides at "
            f"{trad:.3g} {doc['units'][comfort]}; {lin_text} (linear prediction).")


def front_step(doc: dict):
    """The report step (``(cfg, ctx) -> Section``) of a front document.

    Parameters
    ----------
    doc : dict
        :func:`read_front`.

    Returns
    -------
    callable
    """
    comfort, power = doc["objectives"]["comfort"], doc["objectives"]["power"]
    cu, pu = doc["units"][comfort], doc["units"][power]

    def step(cfg: Config, ctx: dict) -> Section:
        table = Table("front", "Comfort–energy front: surrogate against the simulation ensemble",
                      ("design", "road", "rank", "verified", f"{comfort} surrogate", f"{comfort} simulated",
                       f"{comfort} ±95 %", f"{comfort} difference", f"{power} surrogate", f"{power} simulated",
                       f"{power} ±95 %", f"{power} difference"), _rows(doc),
                      note="difference: (surrogate − ensemble mean) / ensemble mean.",
                      units=(None, None, "1", None, cu, cu, cu, "1", pu, pu, pu, "1"))
        fig = Figure("front", "Comfort–energy front", figure_png(plot_front(doc)),
                     "Open circles: the surrogate's front; squares: the simulation ensemble means with their 95 % "
                     "intervals (red: outside the tolerance); star: the configuration as given; dashed: the "
                     "traditional car; diamond: the paper preset's linear prediction.")
        return Section("front", "Comfort–energy front", _text(doc), (table,), (fig,),
                       {"front": {k: doc[k] for k in ("objectives", "search", "verification", "references")}})
    return step
