"""The reproduction report's time-domain section: where the linear model holds (short runs).

The paper's model is linear: every check valve a resistance in both directions, the
accumulators at assumed mean pressures. This section runs
:func:`hiirs.analysis.validity.validate_linear` on the ``physical_hiirs`` preset (the
paper's car with the rectifiers of Figure 1), whatever configuration the report is for,
on short records so that ``make reproduce`` stays quick; ``hiirs validate-linear`` gives
the full table (Class B and C at 36, 72 and 108 km/h over 16 s) and ``docs/time-domain.md``
quotes it.
"""

from __future__ import annotations

from hiirs.config import Config, build_model, load_config
from hiirs.report.document import Section, Table

__all__ = ["timedomain_section", "REPORT_CLASSES", "REPORT_SPEEDS_KMH", "REPORT_DURATION", "REPORT_WARMUP",
           "HOLDS_WITHIN", "REPORT_RTOL"]

#: the roads of the report's short runs
REPORT_CLASSES = ("B", "C")
REPORT_SPEEDS_KMH = (72.0,)
#: compared window and start-up of the report's runs, s
REPORT_DURATION = 1.5
REPORT_WARMUP = 0.5
#: integrator tolerance of the report's runs (1e-4 against it: < 3e-5 relative, docs/time-domain.md)
REPORT_RTOL = 1e-3
#: relative difference of power or RMS acceleration within which the linear model is said to hold
HOLDS_WITHIN = 0.10


def timedomain_section(cfg: Config, ctx: dict) -> Section:
    """Frequency model against the nonlinear simulation of the physical rectifier, short runs.

    Parameters
    ----------
    cfg : Config
        The report's configuration (not used: the section is about the physical preset).
    ctx : dict
        Shared report context (unused).

    Returns
    -------
    Section
    """
    from hiirs.analysis.validity import validate_linear

    phys = load_config("physical_hiirs")
    table = validate_linear(build_model(phys), phys.road, phys.analysis.band, classes=REPORT_CLASSES, speeds_kmh=REPORT_SPEEDS_KMH, duration=REPORT_DURATION,
                            warmup=REPORT_WARMUP, rtol=REPORT_RTOL)
    rows = []
    for case in table.cases:
        for c in case.comparisons:
            rows.append((f"{case.road_class} {case.speed_kmh:g} km/h", c.name, c.unit, c.frequency, c.time,
                         c.difference, c.relative))
    t = Table("validate_linear", "Frequency model against the nonlinear simulation (physical_hiirs, short runs)",
              ("road", "quantity", "unit", "frequency model", "simulation", "difference", "relative"), tuple(rows),
              note=f"Records of {REPORT_WARMUP:g} s start-up + {REPORT_DURATION:g} s compared (seed {table.seed}, "
                   f"rtol {table.rtol:g}): short runs for the report; the mean pressures have not settled in "
                   "so short a window. `hiirs validate-linear` runs the full table.")
    c72 = next(c for c in table.cases if c.road_class == "C")
    power = c72.comparison("harvested_power")
    backwards = any(c.turns_backwards for c in table.cases)
    worst = max(abs(c.comparison(k).relative) for c in table.cases
                for k in ("harvested_power", "heave_acc_rms", "roll_acc_rms"))
    verdict = "holds" if worst <= HOLDS_WITHIN else "does not hold"
    text = ("The paper's frequency-domain model treats every check valve as a resistance in both directions. "
            "With the physical rectifier of Figure 1 (preset `physical_hiirs`: two four-valve bridges, one motor, "
            "charged to "
            f"{table.charge_pressure / 1e6:.3g} MPa), the linearised bridge lets the flow bypass the motor "
            "through the valves, while the one-way valves of the simulation send it all through the motor: "
            f"on Class C at 72 km/h the frequency model gives {power.frequency:.3g} W, the simulation "
            f"{power.time:.3g} W. The motor {'turned backwards' if backwards else 'never turned backwards'} "
            "beyond the valves' reverse leakage. The largest difference in harvested power or RMS "
            f"acceleration is {100 * worst:.3g} %: against a {100 * HOLDS_WITHIN:g} % criterion the linear "
            f"model {verdict} for the rectifier. `docs/time-domain.md` has the full table and the discussion.")
    numbers = table.to_dict()
    for case in numbers["cases"]:      # run times differ from run to run: kept out of results.json
        case.pop("wall_time_s")
        case.pop("rhs_evaluations")
    return Section("timedomain", "Where the linear model holds (time domain, short runs)", text, (t,),
                   numbers=numbers)
