"""Transfer functions estimated from a simulation (H1, Welch) against the frequency response.

The road record is periodic (period ``PERIOD``), so after the start-up transient the
simulated response is periodic too. H1 = S_xy / S_xx by Welch's method with one
rectangular segment per period is then free of leakage: any difference from the FRF is
the simulation's (integration, line model, the chamber compliance the frequency model
lacks), not the estimator's. (With Hann segments a few seconds long the estimator alone
errs by 3–18 % at 0.5–2 Hz on a 24–128 s record, measured on the frequency model's own
steady response.) One run drives both wheels in phase (heave), one in anti-phase (roll).
The runs take hiirs's Radau IIA; scipy's ``Radau`` meets the frequency model in
tests/test_timedomain_simulate.py.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from hiirs.config import build_model, load_config
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.system import frequency_response
from hiirs.simulation.simulate import RoadInput, simulate

DT, PERIOD, WARM, FS_OUT = 1e-3, 8.0, 3.0, 250.0


@pytest.mark.parametrize("sign, role", [(1.0, "heave"), (-1.0, "roll")])
def test_h1_estimates_from_the_linear_simulation_match_the_frf(sign, role):
    cfg = load_config()
    model = build_model(cfg, linear=True)
    system = model.system
    mech = system.mechanics
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road, "coherent"),
                                     mech.wheel_positions, 20.0, PERIOD, DT, 11, band=(0.3, 50.0))
    elevation = tracks.elevation * np.array([1.0, sign])
    road = RoadInput(DT, elevation)
    t = WARM + np.arange(int(PERIOD * FS_OUT)) / FS_OUT
    sim = simulate(model, road, (0.0, WARM + PERIOD), t, method="RadauIIA", rtol=1e-6, atol=1e-6)
    x = road(t)[road.n_wheels]                     # the left wheel's road velocity (flat spectrum)
    y = sim.acceleration[:, mech.role_index(role)]
    kw = dict(fs=FS_OUT, window="boxcar", nperseg=t.size, noverlap=0, detrend=False)
    f, sxx = signal.welch(x, **kw)
    _, sxy = signal.csd(x, y, **kw)
    band = (f >= 0.5) & (f <= 20.0)
    h1 = sxy[band] / sxx[band]
    w = 2 * np.pi * f[band]
    d = np.asarray(frequency_response(system, 1j * w).displacement)[:, mech.role_index(role), :]
    h = 1j * w * (d[:, 0] + sign * d[:, 1])        # acceleration per road velocity
    assert np.max(np.abs(np.abs(h1) / np.abs(h) - 1.0)) < 0.02
    assert np.max(np.abs(np.degrees(np.angle(h1 / h)))) < 2.0
