"""``hiirs power``: mean harvested electrical power on an ISO 8608 road."""

from __future__ import annotations

from hiirs import defaults
from hiirs.errors import renamed
from hiirs.analysis.random_response import kmh_to_ms
from hiirs.cli.bounds import speeds_kmh
from hiirs.cli.common import count, load_from_args, print_json, road_class
from hiirs.cli.leg_law import add_leg_law_option, leg_law_of
from hiirs.config import build_model, build_system
from hiirs.energy import road_mean_powers
from hiirs.numerics.arrays import check_count
from hiirs.numerics.grid import FrequencyGrid
from hiirs.output.guards import check_memory
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.statlin.fixedpoint import statistical_linearisation

NAME = "power"
HELP = "mean harvested power and where the vibration energy goes"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Exact mean powers (integrals of cross-spectra over the band): "
                                   "electrical power in each load, and the power dissipated in every "
                                   "element of the circuit.")
    p.add_argument("--road-class", required=True, type=road_class, metavar="CLASS", help="ISO 8608 class A..H")
    p.add_argument("--speed", required=True, help="speed(s) in km/h, comma-separated, e.g. 36,72,108 (or with a unit: '20 m/s')")
    p.add_argument("--coherence", choices=("isotropic", "coherent", "independent"), default=None,
                   help="coherence between the road inputs (default: the configuration's road.coherence)")
    points = defaults.get("cli.power_points")
    p.add_argument("--points", type=count, default=points, help=f"log-spaced frequencies in the band (default {points})")
    p.add_argument("--linearisation", choices=("linear", "statistical"), default="linear",
                   help="linear: every element about its configured operating point (default); statistical: "
                        "the Gaussian equivalent circuit at its fixed point, whose harvested power adds the "
                        "mean motor flow's (docs/statistical-linearisation.md)")
    add_leg_law_option(p)
    p.add_argument("--json", action="store_true", help="print JSON")


def run(args) -> int:
    cfg = load_from_args(args)
    speeds = speeds_kmh(args.speed, "--speed")
    speeds_ms = [kmh_to_ms(v, "--speed") for v in speeds]
    check_count("--points", args.points, 16)
    check_memory(args.points * 16.0 * 2000, "the power spectra", "--points", args.points, "fewer points")
    spectrum = road_spectrum(cfg.road, args.road_class)
    coherence = coherence_model(cfg.road, args.coherence)
    law = leg_law_of(args)
    if args.linearisation == "statistical":
        return _statistical(args, cfg, speeds, speeds_ms, spectrum, coherence, law)
    system = build_system(cfg)
    grid = FrequencyGrid.from_band(cfg.analysis.band, args.points)
    results = road_mean_powers(system, spectrum, coherence, speeds_ms, grid)
    if args.json:
        print_json({"road_class": args.road_class, "band_hz": list(cfg.analysis.band),
                    "coherence": args.coherence or cfg.road.coherence, "speeds_kmh": speeds,
                    "results": [dict(r.to_dict(), speed_kmh=v) for v, r in zip(speeds, results)]})
        return 0
    print(f"Class {args.road_class} road, band {cfg.analysis.band[0]:g}-{cfg.analysis.band[1]:g} Hz, "
          f"{args.coherence or cfg.road.coherence} {'/'.join(system.mechanics.road_names)} coherence")
    print(f"{'speed km/h':>10} {'harvested W':>12} {'from road W':>12} {'efficiency %':>13}")
    for v, r in zip(speeds, results):
        print(f"{v:10.1f} {r.total_harvested:12.3f} {r.total_input:12.3f} {100 * r.efficiency:13.3f}")
    print("\nwhere the power goes (W):")
    names = sorted(results[0].categories)
    print(f"{'':>22}" + "".join(f"{v:>10.0f}" for v in speeds))
    for n in names:
        print(f"{n:>22}" + "".join(f"{float(r.categories[n]):10.3f}" for r in results))
    return 0


def _statistical(args, cfg, speeds, speeds_ms, spectrum, coherence, law: str) -> int:
    """``--linearisation statistical``: the fixed point at each speed."""
    model = build_model(cfg)
    fps = []
    for kmh, v in zip(speeds, speeds_ms):
        with renamed("speed", "--speed", kmh):
            fps.append(statistical_linearisation(model, spectrum, coherence, v, band=cfg.analysis.band,
                                                 n_freq=min(args.points, 600), leg_law=law))
    coh = args.coherence or cfg.road.coherence
    if args.json:
        print_json({"road_class": args.road_class, "band_hz": list(cfg.analysis.band), "coherence": coh,
                    "linearisation": "statistical", "speeds_kmh": speeds,
                    "results": [{"speed_kmh": v, "total_harvested_w": fp.harvested_power,
                                 "mean_flow_harvested_w": fp.harvested_mean,
                                 "fluctuation": fp.power.to_dict(), "statistical_linearisation": fp.to_dict()}
                                for v, fp in zip(speeds, fps)]})
        return 0
    print(f"Class {args.road_class} road, band {cfg.analysis.band[0]:g}-{cfg.analysis.band[1]:g} Hz, "
          f"{coh} coherence, statistical linearisation" + ("" if law == "relay" else f" ({law} legs)"))
    print(f"{'speed km/h':>10} {'harvested W':>12} {'mean flow W':>12} {'fluct. W':>10} {'iterations':>11} "
          f"{'motor in MPa':>13} {'motor out MPa':>14}")
    for v, fp in zip(speeds, fps):
        (q_in, q_out) = _motor_pressures(fp)
        print(f"{v:10.1f} {fp.harvested_power:12.3f} {fp.harvested_mean:12.3f} {fp.power.total_harvested:10.4f} "
              f"{fp.iterations:11d} {q_in:13.4f} {q_out:14.4f}")
    return 0


def _motor_pressures(fp) -> tuple[float, float]:
    """Mean inlet and outlet pressure (MPa) of the first motor of the circuit."""
    net = fp.system.network
    motor = next(iter(fp.motor_mean_flow), None)
    if motor is None:
        return float("nan"), float("nan")
    b = net.branches[net.branch_index(motor)]
    return fp.mean_pressure[b.inlet] / 1e6, fp.mean_pressure[b.outlet] / 1e6
