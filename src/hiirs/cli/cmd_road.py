"""``hiirs road``: response of the car(s) to a random ISO 8608 road at one or more speeds."""

from __future__ import annotations

from hiirs import defaults
from hiirs.errors import renamed
from hiirs.analysis.random_response import kmh_to_ms, road_response, road_transfer
from hiirs.analysis.road_response import BYTES_PER_POINT
from hiirs.numerics.arrays import check_count
from hiirs.numerics.grid import FrequencyGrid, union_band
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.cli.bounds import speeds_kmh
from hiirs.cli.common import count, load_from_args, print_json, road_class
from hiirs.cli.leg_law import add_leg_law_option, leg_law_of
from hiirs.config import build_model, build_system, build_traditional
from hiirs.output import unit_text
from hiirs.output.guards import check_memory
from hiirs.statlin.fixedpoint import statistical_linearisation

NAME = "road"
HELP = "RMS body accelerations, deflections and tyre loads on a random road"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="One-sided PSDs (Eq. 55) of the response to a random two-track "
                                   "ISO 8608 road; RMS values over the configured analysis band, "
                                   "PSD peak frequencies, ISO 2631-1 weighted RMS (Wk heave, "
                                   "We roll), suspension travel and dynamic tyre load; "
                                   "quantities named as in hiirs.outputs.")
    p.add_argument("--road-class", required=True, metavar="CLASS", type=road_class,
                   help="ISO 8608 road class, A..H (B: G_d(n0) = 64e-6 m^3)")
    p.add_argument("--speed", required=True, metavar="KMH",
                   help="vehicle speed(s) in km/h (> 0), comma-separated, e.g. 36,72,108 (or with a unit: '20 m/s')")
    p.add_argument("--suspension", choices=("hiirs", "traditional", "both"), default="both",
                   help="which car (default both)")
    p.add_argument("--coherence", choices=("isotropic", "coherent", "independent"), default=None,
                   help="coherence between the road inputs (default: road.coherence of the configuration)")
    points = defaults.get("cli.road_points")
    p.add_argument("--points", type=count, default=points,
                   help=f"log-spaced frequencies over the band (default {points})")
    p.add_argument("--linearisation", choices=("linear", "statistical"), default="linear",
                   help="linear: every element about its configured operating point (default); statistical: "
                        "check valves and accumulators replaced by their Gaussian equivalents at the fixed "
                        "point of the mean and fluctuation problems (docs/statistical-linearisation.md)")
    add_leg_law_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")


def _rows(res) -> list[tuple[str, str, float]]:
    """Every statistic of the JSON's ``values``, by its catalogue name, with its unit."""
    d = res.to_dict()
    edge = {name: "" if inside else " (band edge)" for name, inside in d["peak_interior"].items()}
    return [(name + edge.get(name, ""), unit_text(d["units"][name]), value) for name, value in d["values"].items()]


def _dict(res) -> dict:
    d = res.to_dict()
    d["units"] = {k: unit_text(u) for k, u in d["units"].items()}
    return d


def run(args) -> int:
    cfg = load_from_args(args)
    spectrum = road_spectrum(cfg.road, args.road_class)
    speeds = speeds_kmh(args.speed, "--speed")
    speeds_ms = [kmh_to_ms(v, "--speed") for v in speeds]
    coh = coherence_model(cfg.road, args.coherence)
    check_count("--points", args.points, 16)
    check_memory(args.points * BYTES_PER_POINT, "the road response", "--points", args.points, "fewer points")
    band = cfg.analysis.band
    peak_band = defaults.get("road.peak_band")
    grid = FrequencyGrid.from_band(union_band(band, peak_band), args.points)
    builders = {"hiirs": build_system, "traditional": build_traditional}
    names = ("hiirs", "traditional") if args.suspension == "both" else (args.suspension,)
    strokes = {name: spec.stroke for name, spec in cfg.cylinders}
    statistical, law = args.linearisation == "statistical", leg_law_of(args)
    transfers = {name: road_transfer(builders[name](cfg), grid) for name in names
                 if not (statistical and name == "hiirs")}
    per_speed, fixed_points = [], []
    model = build_model(cfg) if statistical and "hiirs" in names else None
    for kmh, speed in zip(speeds, speeds_ms):
        if model is not None:
            with renamed("speed", "--speed", kmh):
                fixed_points.append(statistical_linearisation(model, spectrum, coh, speed, band=band, leg_law=law))
            transfers["hiirs"] = road_transfer(fixed_points[-1].system, grid)
        per_speed.append({name: road_response(transfers[name], spectrum, coh, speed, band=band,
                                              peak_band=peak_band,
                                              strokes={k: v for k, v in strokes.items()
                                                       if k in transfers[name].cylinders})
                          for name in names})
    coherence_name = args.coherence or cfg.road.coherence
    if args.json:
        doc = {"road_class": args.road_class, "speeds_kmh": speeds, "coherence": coherence_name,
               "linearisation": args.linearisation,
               "results": [{"speed_kmh": v, "suspensions": {k: _dict(r) for k, r in res.items()}}
                           for v, res in zip(speeds, per_speed)]}
        for entry, fp in zip(doc["results"], fixed_points):
            entry["statistical_linearisation"] = fp.to_dict()
        if len(speeds) == 1:
            doc.update(doc["results"][0])
        print_json(doc)
        return 0
    for k, (v, results) in enumerate(zip(speeds, per_speed)):
        _print_table(args, spectrum, v, coherence_name, band, names, results)
        if fixed_points:
            print_fixed_point(fixed_points[k])
    return 0


def print_fixed_point(fp) -> None:
    """The statistical linearisation's mean state, below a table of the hiirs car."""
    print(f"statistical linearisation: converged in {fp.iterations} iterations; mean harvested power "
          f"{fp.harvested_power:.4g} W ({fp.harvested_mean:.4g} W of it from the mean motor flow)")
    print("mean pressures (MPa): " + ", ".join(f"{n} {p / 1e6:.4f}" for n, p in fp.mean_pressure.items()))
    print("valves open (fraction of time): " + ", ".join(f"{v.name} {v.open_fraction:.3f}" for v in fp.valves))


def _print_table(args, spectrum, speed, coherence_name, band, names, results) -> None:
    print(f"Class {args.road_class} road (G_d(n0) = {spectrum.coefficient:.3g} m^3), "
          f"{speed:g} km/h, {coherence_name} coherence, band {band[0]:g}-{band[1]:g} Hz, "
          f"peaks searched in {defaults.get('road.peak_band')[0]:g}-{defaults.get('road.peak_band')[1]:g} Hz")
    table = {k: _rows(v) for k, v in results.items()}
    first = table[names[0]]
    width = max(len(r[0]) for r in first) + 2
    print(f"{'quantity':<{width}}{'unit':<9}" + "".join(f"{n:>14}" for n in names))
    for i, (label, unit, _) in enumerate(first):
        print(f"{label:<{width}}{unit:<9}" + "".join(f"{table[n][i][2]:>14.5g}" for n in names))
