"""``hiirs simulate --seeds N``: the run's statistics over several road realisations.

The first realisation (``--seed``) is the run whose time series and traces are written;
the others (``--seed + 1`` …) are simulated the same way and reduced to their
statistics only. ``summary.json`` gains ``ensemble``: each statistic's mean over the
seeds with its Student t 95 % half-width (:mod:`hiirs.analysis.ensemble`, which says
what the interval assumes) and every seed's value.
"""

from __future__ import annotations

from hiirs.analysis.ensemble import BYTES_PER_SEED
from hiirs.errors import ConfigError
from hiirs.output.guards import check_memory

__all__ = ["check_seeds", "ensemble_section"]


def check_seeds(args) -> None:
    """``--seeds`` above 1 needs a synthesised road (``--road-class``), and every seed's statistics
    must fit in memory (:data:`hiirs.analysis.ensemble.BYTES_PER_SEED` each, against the memory limit).

    Parameters
    ----------
    args : argparse.Namespace
    """
    if args.seeds < 1:
        raise ConfigError("--seeds", args.seeds, "a number of road realisations >= 1")
    if args.seeds > 1 and args.road_class is None:
        raise ConfigError("--seeds", args.seeds, "1 unless the input is a synthesised road (--road-class)")
    check_memory(args.seeds * BYTES_PER_SEED, "the statistics of every seed", "--seeds", args.seeds, "fewer seeds")


def ensemble_section(args, cfg, model, first, t, discard: float, vapour_pressure: float, progress=None) -> dict:
    """The ``ensemble`` entry of the summary: the first run's statistics and those of the other seeds.

    Parameters
    ----------
    args : argparse.Namespace
        ``road_class``, ``seed``, ``seeds``, ``dt``, ``method``, ``rtol``, ``atol``, ``energy``, ``start``,
        ``linear``.
    cfg : Config
    model : PhysicalModel
    first : tuple
        ``(simulation, road)`` of the run of ``--seed``.
    t : numpy.ndarray
        Output times.
    discard : float
        s left out.
    vapour_pressure : float
        Pa.
    progress : callable, optional
        Called with the simulated seconds of all runs so far (the first run's included).

    Returns
    -------
    dict
    """
    from hiirs.analysis.campaign_run import run_values, start_state
    from hiirs.analysis.ensemble import ensemble, ensemble_document
    from hiirs.simulation.inputs import SynthesisedRoad
    from hiirs.simulation.simulate import simulate

    system = model.system
    options = {"discard": discard, "band": tuple(cfg.analysis.band), "linear": args.linear,
               "vapour_pressure": vapour_pressure}
    sim, road = first
    rows = [run_values(sim, system, road, **options)]
    seeds = [args.seed + k for k in range(args.seeds)]
    span = float(t[-1])
    for k, seed in enumerate(seeds[1:], start=1):
        road = SynthesisedRoad.from_config(cfg, system.mechanics, road.road_class, road.speed, road.duration,
                                           seed, args.dt)
        at = None if progress is None else (lambda x, before=k * span: progress(before + x))
        sim = simulate(model, road, (0.0, span), t, method=args.method, rtol=args.rtol, atol=args.atol,
                       max_step=road.max_step, progress=at, energy=args.energy,
                       initial_state=start_state(model, road, args.start))
        rows.append(run_values(sim, system, road, **options))
    return ensemble_document(ensemble(rows), seeds)
