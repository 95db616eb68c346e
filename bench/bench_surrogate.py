"""The statistical linearisation against the simulation ensemble: the surrogate's accuracy table.

Run: ``python bench/bench_surrogate.py [--reference PATH] [--laws relay,stick-slip,...]``.

For every road of ``tests/data/physical_ensemble.json`` (``physical_hiirs`` on ISO 8608
Class B and C at 36, 72 and 108 km/h, 16 seeds x 30 s each, made by
``bench/physical_ensemble.py``, described in tests/data/README.md) the statistical
linearisation (:func:`hiirs.statlin.fixedpoint.statistical_linearisation`) is run with
each leg law of :data:`hiirs.statlin.fixedpoint.LEG_LAWS` (best of three wall times),
and each compared quantity is printed against the ensemble mean with its 95 % interval:
mean harvested power, band RMS heave and roll accelerations, the mean pressures at the
motor's inlet and outlet accumulators and in the four chambers. ``rel. %`` is
statistical − ensemble mean, relative to the mean; ``5 %`` marks whether it is within
the surrogate's 5 % target (docs/statistical-linearisation.md, Section 8).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from hiirs.config import build_model, load_config
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.statlin.fixedpoint import LEG_LAWS, statistical_linearisation

REFERENCE = Path(__file__).resolve().parents[1] / "tests" / "data" / "physical_ensemble.json"
#: the compared quantities: (label, reference statistic, unit scale, unit)
QUANTITIES = (("harvested power", "harvested_power", 1.0, "W"),
              ("heave RMS", "heave_acc_rms", 1.0, "m/s2"),
              ("roll RMS", "roll_acc_rms", 1.0, "rad/s2"),
              ("motor inlet", "mean_pressure[motor_in]", 1e-6, "MPa"),
              ("motor outlet", "mean_pressure[motor_out]", 1e-6, "MPa"),
              ("left upper", "mean_pressure[left_upper]", 1e-6, "MPa"),
              ("left lower", "mean_pressure[left_lower]", 1e-6, "MPa"),
              ("right upper", "mean_pressure[right_upper]", 1e-6, "MPa"),
              ("right lower", "mean_pressure[right_lower]", 1e-6, "MPa"))
TOLERANCE = 0.05


def surrogate_values(result) -> dict[str, float]:
    """The compared quantities of a :class:`~hiirs.statlin.result.StatLinResult`, by reference name."""
    out = {"harvested_power": result.harvested_power, "heave_acc_rms": result.heave_acc_rms,
           "roll_acc_rms": result.roll_acc_rms}
    out.update({f"mean_pressure[{n}]": float(p) for n, p in result.mean_pressure.items()})
    return out


def run(cfg, model, road_class: str, speed_kmh: float, law: str, repeats: int = 3):
    """The statistical linearisation of one road with one leg law, and its best wall time."""
    spectrum, coherence = road_spectrum(cfg.road, road_class), coherence_model(cfg.road)
    best, result = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = statistical_linearisation(model, spectrum, coherence, kmh_to_ms(speed_kmh, "speed"),
                                           band=cfg.analysis.band, leg_law=law)
        best = min(best, time.perf_counter() - t0)
    return result, best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", default=str(REFERENCE), help="the ensemble JSON")
    ap.add_argument("--laws", default=",".join(LEG_LAWS), help="comma-separated leg laws")
    args = ap.parse_args(argv)
    laws = [s.strip() for s in args.laws.split(",") if s.strip()]
    ref = json.loads(Path(args.reference).read_text("utf-8"))
    cfg = load_config(ref["configuration"], ())
    model = build_model(cfg)
    print(f"reference: {args.reference} ({ref['source']['command']}, {ref['source']['date']}; "
          f"{len(ref['roads'][0]['seeds'])} seeds x {ref['duration_s']:g} s after {ref['warmup_s']:g} s)")
    for road in ref["roads"]:
        cls, v = road["road_class"], road["speed_kmh"]
        results = {law: run(cfg, model, cls, v, law) for law in laws}
        print(f"\nClass {cls} at {v:g} km/h: " + ", ".join(f"{law} {r.iterations} iterations {wall:.3f} s"
                                                       for law, (r, wall) in results.items()))
        print(f"{'quantity':<16}{'ensemble':>22}" + "".join(f"{law:>20}{'rel. %':>8}{'5 %':>5}" for law in laws))
        for label, key, scale, unit in QUANTITIES:
            stat = road["values"][key]
            line = f"{label:<16}{stat['mean'] * scale:>12.4f} ± {stat['ci95'] * scale:<7.4f}"
            for law in laws:
                value = surrogate_values(results[law][0])[key]
                rel = value / stat["mean"] - 1.0
                line += f"{value * scale:>14.4f} {unit:<5}{100 * rel:>+8.1f}{'yes' if abs(rel) <= TOLERANCE else 'no':>5}"
            print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
