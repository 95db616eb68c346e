"""Statistical linearisation against the nonlinear simulation, side by side.

Run: ``python bench/bench_statlin.py [--all] [--duration S] [--warmup S]``.

For every road of the validity table (``hiirs.analysis.validity``: ISO 8608 Class B
and C at 36, 72 and 108 km/h, ``physical_hiirs``) the statistical linearisation
(:func:`hiirs.statlin.fixedpoint.statistical_linearisation`) is timed (best of three)
and its iterations counted, with each leg law of ``hiirs.statlin.fixedpoint.LEG_LAWS``
(the relay, the default, the stick-slip law and the stick-slip law with the legs' switching
remnant). Then the time-domain run that it stands for
(:func:`hiirs.analysis.validity.validate_linear`: the same road synthesised with seed
1, ``warmup + duration`` simulated from the charged operating point with the nonlinear
laws, ``rtol = 1e-4``) is timed on Class C at 72 km/h, or on every road with
``--all`` (about 7 minutes), and the two are compared: RMS heave and roll
acceleration, mean harvested power, mean pressures at the motor's ports and the
chambers, against the acceptance criteria (10 %, 15 %, 5 %), for both leg laws.

Last, the legs of the rectifier on Class C at 72 km/h (1.5 s start-up, 4 s): each
leg's mean valve flow, the fraction of time its valve to the high side passes more than
1 cm³/s, the fraction of time its node is more than 20 kPa below both valves' cracking
(the dead band), the node flow's kurtosis and ``E[q⁺]/σ_q``, simulated against the statistical values
(the stick-slip law's mean flows, stick fractions ``P``, ``3/(1 − P)`` and ``0.399 √(1 − P)`` beside them).

Targets: fewer than 30 iterations, under 1 s per road and speed, at least 50 times
faster than the time-domain run. The script exits with status 1 if a target is missed;
a missed accuracy criterion is reported, not a failure (docs/statistical-linearisation.md
says where and why).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from hiirs.config import build_model, load_config
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.simulate import RoadInput, simulate
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.statlin.fixedpoint import LEG_LAWS, statistical_linearisation
from hiirs.analysis.validity import CLASSES, SPEEDS_KMH, validate_linear

#: the accuracy criteria (relative)
CRITERIA = {"heave_acc_rms": 0.10, "roll_acc_rms": 0.10, "harvested_power": 0.15, "pressure": 0.05}
MAX_ITERATIONS = 30
MAX_SECONDS = 1.0
MIN_SPEED_UP = 50.0


def _statistical(cfg, model, road_class: str, speed_kmh: float, leg_law: str):
    spectrum, coherence = road_spectrum(cfg.road, road_class), coherence_model(cfg.road)
    best, result = float("inf"), None
    for _ in range(3):
        t0 = time.perf_counter()
        result = statistical_linearisation(model, spectrum, coherence, kmh_to_ms(speed_kmh, "speed"),
                                           band=cfg.analysis.band, leg_law=leg_law)
        best = min(best, time.perf_counter() - t0)
    return result, best


def _values(fp) -> dict[str, float]:
    out = {"harvested_power": fp.harvested_power, "heave_acc_rms": fp.heave_acc_rms,
           "roll_acc_rms": fp.roll_acc_rms}
    out.update({f"pressure[{n}]": p for n, p in fp.mean_pressure.items()})
    return out


def _legs(cfg, model, fp, sticky, warmup: float = 1.5, duration: float = 4.0, dt: float = 1e-3) -> None:
    """Each rectifier leg's flow statistics, simulated (Class C, 72 km/h) against the fixed points
    ``fp`` (relay) and ``sticky`` (stick-slip law)."""
    system = model.system
    spectrum, coherence, speed = road_spectrum(cfg.road, "C"), coherence_model(cfg.road), kmh_to_ms(72.0, "speed")
    tracks = synthesize_wheel_tracks(spectrum, coherence, system.mechanics.wheel_positions, speed, warmup + duration,
                                     dt, 1, band=cfg.analysis.band)
    t_eval = dt * np.arange(int(round((warmup + duration) / dt)) + 1)
    sim = simulate(model, RoadInput.from_tracks(tracks), (0.0, warmup + duration), t_eval, rtol=1e-4, atol=1e-4)
    keep = sim.t >= warmup
    flows = {v.name: v.mean_flow for v in fp.valves}
    sticky_flows = {v.name: v.mean_flow for v in sticky.valves}
    stick = {v.name: 1.0 - 2.0 * v.open_fraction for v in sticky.valves}
    print(f"\nrectifier legs, Class C at 72 km/h ({warmup:g} s start-up, {duration:g} s simulated; relay and "
          "stick-slip law, its stick fraction P beside the simulated dead band):")
    print(f"{'valve out':<10}{'valve in':<10}{'sim mean m3/s':>15}{'relay':>11}{'rel. %':>8}{'stick-slip':>12}"
          f"{'rel. %':>8}{'sim open':>10}{'dead band':>11}{'P':>7}{'kurtosis':>10}{'3/(1-P)':>9}"
          f"{'E[q+]/sigma':>13}{'0.399 sqrt(1-P)':>17}")
    pressure = {n: sim.node_pressure[keep, k] for k, n in enumerate(sim.node_names)}
    outs = [v.name for v in fp.valves if v.name.endswith("_hp")]
    for out in outs:
        branch = system.network.branches[system.network.branch_index(out)]
        node, high = branch.inlet, branch.outlet
        into, low = next((b.name, b.inlet) for b in system.network.branches if b.outlet == node and b.name in flows)
        margin = float(branch.element.cracking_pressure) - 20e3
        dead = ((pressure[node] - pressure[high] < margin) & (pressure[low] - pressure[node] < margin)).mean()
        qa = sim.branch_flow[keep, sim.branch_names.index(out)]
        q = qa - sim.branch_flow[keep, sim.branch_names.index(into)]
        sd = q.std()
        kurt = float(((q - q.mean()) ** 4).mean() / sd ** 4)
        p = stick[out]
        print(f"{out:<10}{into:<10}{qa.mean():>15.4g}{flows[out]:>11.4g}{100 * (flows[out] / qa.mean() - 1):>8.1f}"
              f"{sticky_flows[out]:>12.4g}{100 * (sticky_flows[out] / qa.mean() - 1):>8.1f}"
              f"{(qa > 1e-6).mean():>10.3f}{dead:>11.3f}{p:>7.3f}{kurt:>10.2f}{3.0 / (1.0 - p):>9.2f}"
              f"{np.maximum(q, 0).mean() / sd:>13.3f}{np.sqrt(1.0 - p) / np.sqrt(2.0 * np.pi):>17.3f}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--all", action="store_true", help="simulate every road of the table (about 7 min)")
    ap.add_argument("--duration", type=float, default=16.0, help="compared window of the simulation, s")
    ap.add_argument("--warmup", type=float, default=2.0, help="start-up left out, s")
    args = ap.parse_args(argv)
    cfg = load_config("physical_hiirs", ())
    model = build_model(cfg)
    ok = True
    fixed = {}
    print(f"{'road':<9}{'leg law':<12}{'iterations':>11}{'wall s':>9}{'harvested W':>13}{'heave m/s2':>12}"
          f"{'roll rad/s2':>13}{'motor in MPa':>14}{'motor out MPa':>15}")
    for cls in CLASSES:
        for v in SPEEDS_KMH:
            for law in LEG_LAWS:
                fp, wall = _statistical(cfg, model, cls, v, law)
                fixed[(cls, v, law)] = (fp, wall)
                ok &= fp.iterations < MAX_ITERATIONS and wall < MAX_SECONDS
                print(f"{cls} {v:<7g}{law:<12}{fp.iterations:>11d}{wall:>9.3f}{fp.harvested_power:>13.4g}"
                      f"{fp.heave_acc_rms:>12.4g}{fp.roll_acc_rms:>13.4g}"
                      f"{fp.mean_pressure['motor_in'] / 1e6:>14.4f}{fp.mean_pressure['motor_out'] / 1e6:>15.4f}")
    classes, speeds = (CLASSES, SPEEDS_KMH) if args.all else (("C",), (72.0,))
    table = validate_linear(model, cfg.road, cfg.analysis.band, classes=classes, speeds_kmh=speeds, duration=args.duration, warmup=args.warmup,
                            progress=lambda line: print(line, file=sys.stderr, flush=True))
    print(f"\nside by side with the nonlinear simulation ({args.warmup:g} s start-up, {args.duration:g} s compared, "
          f"rtol {table.rtol:g}, seed {table.seed}):")
    print(f"{'road':<9}{'quantity':<24}{'simulated':>12}" + "".join(f"{law:>13}{'rel. %':>9}{'criterion':>11}"
                                                                  for law in LEG_LAWS))
    for case in table.cases:
        road = f"{case.road_class} {case.speed_kmh:g}"
        points = [fixed[(case.road_class, case.speed_kmh, law)] for law in LEG_LAWS]
        values = [_values(fp) for fp, _ in points]
        for c in case.comparisons:
            crit = CRITERIA.get(c.name, CRITERIA["pressure"] if c.name.startswith("pressure") else None)
            line = f"{road:<9}{c.name:<24}{c.time:>12.5g}"
            for vals in values:
                rel = vals[c.name] / c.time - 1.0
                verdict = "" if crit is None else ("within" if abs(rel) <= crit else "outside")
                line += f"{vals[c.name]:>13.5g}{100 * rel:>9.1f}{verdict:>11}"
            print(line)
        for law, (_, wall) in zip(LEG_LAWS, points):
            speed_up = case.wall_time / wall
            ok &= speed_up >= MIN_SPEED_UP
            print(f"{road:<9}wall time: simulation {case.wall_time:.1f} s, statistical linearisation ({law}) "
                  f"{wall:.3f} s ({speed_up:.0f}x; target >= {MIN_SPEED_UP:g}x)")
    _legs(cfg, model, fixed[("C", 72.0, "relay")][0], fixed[("C", 72.0, "stick-slip")][0])
    if not ok:
        print("a target (iterations, time per point, speed-up) was missed", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
