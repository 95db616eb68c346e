"""Time-domain simulation of the paper system: integrators compared in one run.

Run: ``python bench/bench_timedomain.py``. Builds the HIIRS half car of the built-in
preset (``load_config()`` + ``build_system``), synthesises an ISO class C road at 20 m/s
(0.5–50 Hz, sampled at 1 ms) and simulates it with the linear laws by

* ``Radau`` and ``BDF`` given the exact sparse Jacobian (constant for the linear laws),
* ``LSODA`` given the dense Jacobian (LSODA takes no sparse one), on a shorter span,
* the explicit Runge–Kutta ``RK45`` baseline, on a shorter span,

and ``Radau`` once more with the nonlinear laws about a 1.77 MPa charge pressure (both
accumulators there). For each it prints simulated seconds per wall-clock second, the
number of right-hand-side evaluations and, for the runs over the full span, the RMS
difference of the body heave acceleration from the frequency model's steady response
to the same realisation (last period of two). Exits with status 1 if the Radau run
misses the 1 % linear-limit target.
"""

from __future__ import annotations

import sys

import numpy as np

from hiirs.config import build_system, load_config
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.timedomain import LawOptions
from hiirs.timedomain.assemble import assemble, chamber_capacitances
from hiirs.timedomain.linear_limit import periodic_response, relative_rms_error
from hiirs.timedomain.simulate import RoadInput, simulate

PERIOD = 4.0
DT = 1e-3
SHORT = 0.5
RTOL = ATOL = 1e-5
TARGET = 0.01


def main() -> int:
    cfg = load_config()
    system = build_system(cfg)
    caps = chamber_capacitances(system, {n: c.stroke for n, c in cfg.cylinders}, cfg.fluid.bulk_modulus)
    asm = assemble(system, caps)
    print(f"paper system: {asm.z0.size} states, Jacobian {asm.a.nnz} non-zeros")
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     system.mechanics.wheel_positions, 20.0, PERIOD, DT, 3, band=(0.5, 50.0))
    road = RoadInput.from_tracks(tracks)
    ref = periodic_response(system, tracks.elevation, DT)
    heave = system.mechanics.role_index("heave")
    status = 0
    runs = [("Radau", 2 * PERIOD, None), ("BDF", 2 * PERIOD, None), ("LSODA", SHORT, None),
            ("RK45", SHORT, None), ("Radau", 2 * PERIOD, LawOptions(linear=False, pressure=1.77e6))]
    print(f"{'method':<18}{'span s':>8}{'sim s / wall s':>16}{'rhs evals':>11}{'heave err':>11}")
    for method, span, opts in runs:
        t_eval = PERIOD + ref.t if span == 2 * PERIOD else np.linspace(0.0, span, 51)
        if opts is not None:
            system_nl = build_system(load_config(None, ("components.la.mean_pressure=1.77 MPa",)))
            sim = simulate(system_nl, road, (0.0, span), t_eval, caps, options=opts, method=method,
                           rtol=RTOL, atol=ATOL)
            label = f"{method} nonlinear"
        else:
            sim = simulate(system, road, (0.0, span), t_eval, caps, method=method, rtol=RTOL, atol=ATOL)
            label = method
        err = ""
        if span == 2 * PERIOD and opts is None:
            e = relative_rms_error(sim.acceleration[:, heave], ref.acceleration[:, heave])
            err = f"{e:.2e}"
            if method == "Radau" and e > TARGET:
                status = 1
        print(f"{label:<18}{span:>8.2f}{span / sim.wall_time:>16.3f}{sim.n_rhs:>11d}{err:>11}")
    return status


if __name__ == "__main__":
    sys.exit(main())
