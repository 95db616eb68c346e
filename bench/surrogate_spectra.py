"""Where the surrogate's variance goes missing: band variances of the simulation against the statistical linearisation.

Run: ``python bench/surrogate_spectra.py [--road-class C] [--speed 72] [--seeds 2] [--law relay]``.

``physical_hiirs`` is simulated as ``bench/physical_ensemble.py`` simulates it (seeds 1 … N,
2 s start-up left out, 30 s compared, ``rtol = atol = 1e-4``, the compiled engine), and
its statistical linearisation (:func:`hiirs.statlin.fixedpoint.fixed_point` with the leg
law ``--law``) is evaluated on the same road. Printed, for the heave and roll
accelerations and the pressures of the chambers and of the motor's two accumulator nodes:
the variance in each frequency band (a Welch spectrum of 8.2 s segments per seed,
integrated between the band edges; their mean over the seeds with its Student t 95 %
interval; the equivalent circuit's spectra on a 4 000
point grid, without the response to the remnant of the ``stick-slip-remnant`` law), and the
total σ over 0.5–50 Hz.

Then the rectifier legs' pulsation pumped into the sides, tried here and not in the code
(the ``relay-pulsation`` leg law, :mod:`hiirs.statlin.pulsation`, takes only its correlation
with each leg's flow, as a resistance): the flow a leg sends
to the high side is ``q⁺ = (q + |q|)/2`` and the flow it draws from the low side
``q⁻ = (|q| − q)/2``. The equivalent circuit carries their common linear part ``± q/2``;
the rest, ``r = (|q| − E|q|)/2``, is pumped from the low side to the high side by every leg
at once. Its cross-spectra follow from the Gaussian flows of the equivalent circuit,
``Cov(|q_k(t)|, |q_l(t + τ)|) = (2 σ_k σ_l/π)(ρ arcsin ρ + √(1 − ρ²) − 1)``, and its response is
solved as flow sources between the two sides (:func:`hiirs.statlin.pulsation.pumping_response`).
The printed line gives the σ of the heave and roll accelerations and of the two accumulator
nodes' pressures without and with that response added.
"""

from __future__ import annotations

import argparse
import os
import sys

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402
from scipy.integrate import cumulative_trapezoid  # noqa: E402
from scipy.signal import welch  # noqa: E402
from scipy.stats import t as t_dist  # noqa: E402

from hiirs.analysis.road_response import road_response  # noqa: E402
from hiirs.config import build_model, load_config  # noqa: E402
from hiirs.numerics.grid import FrequencyGrid, hz_to_rad  # noqa: E402
from hiirs.road.settings import coherence_model, road_spectrum  # noqa: E402
from hiirs.road.speed import kmh_to_ms  # noqa: E402
from hiirs.road.tracks import wheel_positions_psd  # noqa: E402
from hiirs.road.wheels import synthesize_wheel_tracks  # noqa: E402
from hiirs.simulation.simulate import RoadInput, simulate  # noqa: E402
from hiirs.spectra import band_integral  # noqa: E402
from hiirs.statlin.fixedpoint import fixed_point  # noqa: E402
from hiirs.statlin.leg_laws import LEG_LAWS  # noqa: E402
from hiirs.statlin.pulsation import leg_flow_spectra, pulsation_spectra, pumping_response  # noqa: E402

BANDS = ((0.5, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 5.0), (5.0, 8.0), (8.0, 12.0), (12.0, 20.0), (20.0, 50.0))
WARMUP, DURATION, DT, RTOL, SEGMENT = 2.0, 30.0, 1e-3, 1e-4, 8192
NODES = ("left_upper", "left_lower", "right_upper", "right_lower", "motor_in", "motor_out")


def band_variances(f: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """The variance of a one-sided PSD in each of :data:`BANDS` (cumulative trapezoid read at the edges)."""
    c = cumulative_trapezoid(psd, f, initial=0.0)
    return np.array([np.interp(hi, f, c) - np.interp(lo, f, c) for lo, hi in BANDS])


def simulated(model, cfg, road_class: str, speed: float, seeds: int) -> dict[str, np.ndarray]:
    """Band variances of the simulated signals, ``(seeds, len(BANDS))`` each (a Welch spectrum per seed)."""
    mech, band = model.system.mechanics, tuple(cfg.analysis.band)
    out: dict[str, list] = {}
    span = WARMUP + DURATION
    for seed in range(1, seeds + 1):
        tracks = synthesize_wheel_tracks(road_spectrum(cfg.road, road_class), coherence_model(cfg.road),
                                         mech.wheel_positions, speed, span, DT, seed, band=band)
        t_eval = np.minimum(DT * np.arange(int(round(span / DT)) + 1), span)
        sim = simulate(model, RoadInput.from_tracks(tracks), (0.0, span), t_eval, method="RadauIIA-numba",
                       rtol=RTOL, atol=RTOL)
        keep = sim.t >= WARMUP
        signals = {"heave_acc": sim.acceleration[keep, mech.role_index("heave")],
                   "roll_acc": sim.acceleration[keep, mech.role_index("roll")]}
        signals.update({n: sim.node_pressure[keep, sim.node_names.index(n)] for n in NODES})
        for name, x in signals.items():
            f, p = welch(x - x.mean(), fs=1.0 / DT, nperseg=SEGMENT)
            out.setdefault(name, []).append(band_variances(f, p))
    return {name: np.array(v) for name, v in out.items()}


def pulsation(fp, cfg, road_class: str, speed: float) -> dict[str, float]:
    """The variance the legs' pulsation adds to the heave and roll accelerations and the motor's two nodes."""
    band = tuple(cfg.analysis.band)
    f = FrequencyGrid.from_band(band, 2000).f
    psd = wheel_positions_psd(fp.system.mechanics, road_spectrum(cfg.road, road_class), coherence_model(cfg.road),
                              speed, f)
    s_r = pulsation_spectra(f, leg_flow_spectra(fp.equivalent, fp.circuit, f, psd), band)
    disp, pres = pumping_response(fp.equivalent, fp.circuit, f)
    nodes = list(fp.equivalent.network.all_nodes)
    mech = fp.equivalent.mechanics
    acc = -(hz_to_rad(f) ** 2)[:, None, None] * disp
    rows = {"heave_acc": acc[:, mech.role_index("heave")], "roll_acc": acc[:, mech.role_index("roll")],
            "motor_in": pres[:, nodes.index("motor_in")], "motor_out": pres[:, nodes.index("motor_out")]}
    return {k: float(band_integral(f, np.real(np.einsum("fj,fjk,fk->f", np.conj(h), s_r, h)), band))
            for k, h in rows.items()}


def _print_row(label: str, kind: str, v: np.ndarray, scale: float) -> None:
    print(f"{label:<12}{kind:<19}" + "".join(f"{x * scale:>10.4g}" for x in v) + f"{np.sqrt(v.sum() * scale):>10.4g}")


def _half_width(samples: np.ndarray) -> np.ndarray:
    """Student t 95 % half-width of the mean over the first axis (NaN for one sample)."""
    n = samples.shape[0]
    if n < 2:
        return np.full(samples.shape[1:], np.nan)
    return t_dist.ppf(0.975, n - 1) * samples.std(axis=0, ddof=1) / np.sqrt(n)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--road-class", default="C")
    ap.add_argument("--speed", type=float, default=72.0, help="km/h")
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--law", default="relay", choices=LEG_LAWS)
    args = ap.parse_args(argv)
    cfg = load_config("physical_hiirs", ())
    model = build_model(cfg)
    speed, band = kmh_to_ms(args.speed, "speed"), tuple(cfg.analysis.band)
    sim = simulated(model, cfg, args.road_class, speed, args.seeds)
    fp = fixed_point(model, road_spectrum(cfg.road, args.road_class), coherence_model(cfg.road), speed,
                     band=band, leg_law=args.law)
    grid = FrequencyGrid.from_band((0.3, 60.0), 4000)
    rr = road_response(fp.equivalent, road_spectrum(cfg.road, args.road_class), coherence_model(cfg.road), speed,
                       grid, band=band, nodes=NODES)
    print(f"physical_hiirs, Class {args.road_class} at {args.speed:g} km/h: {args.seeds} seeds x {DURATION:g} s "
          f"simulated against the {args.law} law (variances per band; last column the total sigma)")
    print(f"{'':<31}" + "".join(f"{f'{lo:g}-{hi:g} Hz':>10}" for lo, hi in BANDS) + f"{'sigma':>10}")
    for name in ("heave_acc", "roll_acc", *NODES):
        scale = 1.0 if name.endswith("_acc") else 1e-12          # (m/s²)², (rad/s²)², MPa²
        key = name if name.endswith("_acc") else f"pressure[{name}]"
        _print_row(name, "sim", sim[name].mean(axis=0), scale)
        print(f"{'':<12}{'± 95 %':<19}" + "".join(f"{x * scale:>10.2g}" for x in _half_width(sim[name])))
        _print_row("", args.law, band_variances(grid.f, np.asarray(rr.psd[key])), scale)
    added = pulsation(fp, cfg, args.road_class, speed)
    base = {"heave_acc": rr.rms["heave_acc"], "roll_acc": rr.rms["roll_acc"],
            "motor_in": rr.rms["pressure[motor_in]"], "motor_out": rr.rms["pressure[motor_out]"]}
    print("with the legs' Gaussian pulsation: " + "; ".join(
        f"{k} {base[k] * (1 if k.endswith('_acc') else 1e-6):.4g} -> "
        f"{np.sqrt(base[k] ** 2 + added[k]) * (1 if k.endswith('_acc') else 1e-6):.4g}" for k in base)
        + " (m/s², rad/s², MPa)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
