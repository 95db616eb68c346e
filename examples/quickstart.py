"""A tour of the hiirs API on the paper's car: FRF, modes, random road, harvested power.

Run with ``.venv/bin/python examples/quickstart.py [OUT_DIR]``; it prints a few numbers and
writes two PNG figures to OUT_DIR (default: the current folder).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hiirs  # noqa: E402
from hiirs.outputs import transfer  # noqa: E402
from hiirs.road import IsotropicCoherence, RoadSpectrum  # noqa: E402
from hiirs.road.speed import kmh_to_ms  # noqa: E402


def main(out: Path) -> None:
    cfg = hiirs.load_config()                                # the paper's preset
    car = hiirs.build_system(cfg)                            # HIIRS-equipped half car
    trad = hiirs.build_traditional(cfg)                      # 80 kN/m, 4400 N·s/m per side

    # 1. frequency response on a frequency grid (or at any complex s), vectorised
    grid = hiirs.FrequencyGrid.log(0.3, 60.0, 1500)
    f = grid.f
    h, ht = hiirs.frequency_response(car, grid), hiirs.frequency_response(trad, grid)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    # heave (the paper's bounce) acceleration, both tracks in phase (catalogue: hiirs.outputs)
    ax.loglog(f, np.abs(transfer(h, car.mechanics, "heave_acc").sum(axis=1)), label="HIIRS")
    ax.loglog(f, np.abs(transfer(ht, trad.mechanics, "heave_acc").sum(axis=1)), "--", label="traditional")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("heave_acc per m of road [1/s²]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "quickstart_frf.png", dpi=100)
    plt.close(fig)

    # 2. certified modes
    modes = hiirs.modal_analysis(car)
    print(f"certificate holds: {modes.certificate.holds} ({modes.certificate.found} modes)")
    for m in modes.modes:
        print(f"  {m.label:24s} {m.frequency_hz:6.3f} Hz  zeta = {m.damping_ratio:.3f}")

    # 3. random road: Class B at 72 km/h, isotropic left/right coherence
    road, coh = RoadSpectrum.iso8608("B"), IsotropicCoherence(cfg.road.track, cfg.road.waviness)
    r = hiirs.road_response(car, road, coh, kmh_to_ms(72.0), f, band=cfg.analysis.band)
    print(f"Class B, 72 km/h: heave_acc_rms {r.heave_acc_rms:.3f} m/s², roll_acc_rms {r.roll_acc_rms:.3f} rad/s²")

    # 4. harvested power: Class C at 108 km/h, and where the rest goes
    p = hiirs.road_mean_power(car, RoadSpectrum.iso8608("C"), coh, kmh_to_ms(108.0), band=cfg.analysis.band)
    print(f"Class C, 108 km/h: harvested {p.total_harvested:.1f} W of {p.total_input:.0f} W from the road")

    # 5. a variant: stiffer high-pressure accumulator
    stiff = hiirs.build_system(hiirs.with_overrides(cfg, ['components.ha.mean_pressure="3 MPa"']))
    p2 = hiirs.road_mean_power(stiff, RoadSpectrum.iso8608("C"), coh, kmh_to_ms(108.0), band=cfg.analysis.band)
    print(f"  with ha at 3 MPa: {p2.total_harvested:.1f} W")


if __name__ == "__main__":
    out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(".")
    out_dir.mkdir(parents=True, exist_ok=True)
    main(out_dir)
