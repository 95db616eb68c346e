"""Time-domain simulation: integrators compared in one run, and the physical rectifier.

Run: ``python bench/bench_timedomain.py [--skip-paper]``.

**Paper preset, linear laws.** The HIIRS half car of the built-in preset on a
synthesised ISO class C road at 20 m/s (0.5–50 Hz, 1 ms samples), simulated by

* ``RadauIIA``, the simulator's own Radau IIA (:mod:`hiirs.numerics.ode.radau`: the
  linear part's matrices factorised once per step size, Newton's method on the
  nonlinear laws' states alone), the default,
* ``Radau`` and ``BDF`` of ``solve_ivp`` given the exact sparse Jacobian (constant for the linear laws),
* ``LSODA`` given the dense Jacobian (LSODA takes no sparse one), on a shorter span,
* the explicit Runge–Kutta ``RK45`` baseline, on a shorter span,

and ``RadauIIA`` and ``Radau`` once more with the nonlinear laws about a 1.77 MPa charge
pressure (both accumulators there). For the runs over the full span it prints the RMS difference of
the body heave acceleration from the frequency model's steady response to the same
realisation (last period of two). Exits with status 1 if a Radau run misses the 1 %
linear-limit target.

**Physical preset, nonlinear laws** (the real-time benchmark). 30 s of class C at
72 km/h on ``physical_hiirs`` (two four-valve rectifiers, one-way valves, polytropic
gas) from the charged operating point with ``RadauIIA`` and ``solve_ivp``'s ``Radau``
(``rtol = atol = 1e-3``: tightened
tenfold it moves the mean power and the RMS accelerations by less than 1e-4 relative,
``tests/test_timedomain_physical.py``), against the explicit ``RK45`` on a short span of
the same run. Target: at least 1 simulated second per wall-clock second on one core (the
BLAS threads are held to one) for the default method; a miss is reported, not a failure.
The default method's run is repeated ``REPEATS`` times (the runs are identical: same
steps, same results) and, as ``timeit`` does, the verdict takes the fastest, since other
load on the machine can only slow a run down; every repetition and their median are
printed, and the ratios to the other methods use the median.

For every run: simulated seconds per wall-clock second, right-hand-side evaluations,
and the peak resident memory of the process so far (``resource.getrusage``).
"""

from __future__ import annotations

import os

# the target is for one core: the linear algebra's threads are held to one before numpy loads
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import resource  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402

from hiirs.config import build_model, load_config  # noqa: E402
from hiirs.road import RoadSpectrum  # noqa: E402
from hiirs.road.settings import coherence_model  # noqa: E402
from hiirs.road.wheels import synthesize_wheel_tracks  # noqa: E402
from hiirs.analysis.linear_limit import periodic_response, relative_rms_error  # noqa: E402
from hiirs.numerics.ode.methods import DEFAULT_METHOD  # noqa: E402
from hiirs.simulation.simulate import RoadInput, simulate  # noqa: E402

PERIOD = 4.0
DT = 1e-3
SHORT = 0.5
RTOL = ATOL = 1e-5
TARGET = 0.01
#: the physical benchmark: span, speed, tolerance, explicit baseline span
PHYSICAL_SPAN = 30.0
PHYSICAL_SPEED = 72.0 / 3.6
PHYSICAL_RTOL = 1e-3
PHYSICAL_RK45_SPAN = 0.2
REAL_TIME = 1.0
REPEATS = 3


def _peak_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _row(label: str, span: float, sim, err: str = "") -> None:
    print(f"{label:<24}{span:>8.2f}{span / sim.wall_time:>16.3f}{sim.n_rhs:>11d}{err:>11}{_peak_mib():>11.0f}")


HEADER = f"{'method':<24}{'span s':>8}{'sim s / wall s':>16}{'rhs evals':>11}{'heave err':>11}{'peak MiB':>11}"


def paper_runs() -> int:
    cfg = load_config()
    model = build_model(cfg, linear=True)
    system = model.system
    asm = model.assembly()
    print(f"paper system: {asm.z0.size} states, Jacobian {asm.a.nnz} non-zeros")
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     system.mechanics.wheel_positions, 20.0, PERIOD, DT, 3, band=(0.5, 50.0))
    road = RoadInput.from_tracks(tracks)
    ref = periodic_response(system, tracks.elevation, DT)
    heave = system.mechanics.role_index("heave")
    status = 0
    runs = [("RadauIIA", 2 * PERIOD, None), ("Radau", 2 * PERIOD, None), ("BDF", 2 * PERIOD, None),
            ("LSODA", SHORT, None), ("RK45", SHORT, None),
            ("RadauIIA", 2 * PERIOD, 1.77e6), ("Radau", 2 * PERIOD, 1.77e6)]
    print(HEADER)
    for method, span, charge in runs:
        t_eval = PERIOD + ref.t if span == 2 * PERIOD else np.linspace(0.0, span, 51)
        if charge is not None:
            charged = build_model(load_config(None, ("components.la.mean_pressure=1.77 MPa",)),
                                  charge_pressure=charge)
            sim = simulate(charged, road, (0.0, span), t_eval, method=method, rtol=RTOL, atol=ATOL,
                           initial_state=charged.assembly().z0)      # from the uniform charge
            label = f"{method} nonlinear"
        else:
            sim = simulate(model, road, (0.0, span), t_eval, method=method, rtol=RTOL, atol=ATOL)
            label = method
        err = ""
        if span == 2 * PERIOD and charge is None:
            e = relative_rms_error(sim.acceleration[:, heave], ref.acceleration[:, heave])
            err = f"{e:.2e}"
            if method in ("Radau", DEFAULT_METHOD) and e > TARGET:
                status = 1
        _row(label, span, sim, err)
    return status


def physical_runs() -> None:
    cfg = load_config("physical_hiirs")
    model = build_model(cfg)
    system, p0, asm = model.system, model.charge_pressure, model.assembly()
    print(f"\nphysical_hiirs: {asm.z0.size} states, {len(asm.nonlinear)} nonlinear laws, charge {p0 / 1e6:g} MPa; "
          f"class C at {PHYSICAL_SPEED * 3.6:g} km/h, rtol = atol = {PHYSICAL_RTOL:g}")
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     system.mechanics.wheel_positions, PHYSICAL_SPEED, PHYSICAL_SPAN, DT, 1,
                                     band=cfg.analysis.band)
    road = RoadInput.from_tracks(tracks)
    print(HEADER)
    rates: dict = {}
    runs = [(DEFAULT_METHOD, PHYSICAL_SPAN)] * REPEATS + [("Radau", PHYSICAL_SPAN), ("RK45", PHYSICAL_RK45_SPAN)]
    for method, span in runs:
        sim = simulate(model, road, (0.0, span), np.linspace(0.0, span, int(round(span / DT)) + 1), method=method,
                       rtol=PHYSICAL_RTOL, atol=PHYSICAL_RTOL)
        _row(f"{method} physical", span, sim)
        first = method not in rates
        rates.setdefault(method, []).append(span / sim.wall_time)
        if span == PHYSICAL_SPAN and first:
            print(f"  {sim.n_rhs / span:.0f} RHS and {sim.n_jac / span:.0f} Jacobians per simulated s; "
                  f"mean electrical power {sim.electrical_power[sim.t >= 2.0].sum(axis=1).mean():.1f} W")
    own = rates[DEFAULT_METHOD]
    best, median = max(own), float(np.median(own))
    verdict = "met" if best >= REAL_TIME else "MISSED"
    print(f"target >= {REAL_TIME:g} simulated s per wall-clock s ({DEFAULT_METHOD}, the default): {verdict} "
          f"(fastest of {REPEATS} {best:.3f}, median {median:.3f}, runs "
          f"{', '.join(f'{r:.3f}' for r in own)}); median {median / rates['Radau'][0]:.2f}x solve_ivp's Radau, "
          f"{median / rates['RK45'][0]:.0f}x RK45")


def main(argv: list[str]) -> int:
    status = 0 if "--skip-paper" in argv else paper_runs()
    physical_runs()
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
