"""The analyses of the reproduction report, one function per section.

Paper values appear here only as reference data (``hiirs.paperdata``) set beside the
computed ones; every computed number comes from the model.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hiirs.config import Config, build_system, build_traditional
from hiirs.plotting import figure_png
from hiirs.report.document import COMPARISON_COLUMNS, Figure, Section, Table, comparison_row
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.system import frequency_response

__all__ = ["STEPS"]


def _systems(cfg: Config, ctx: dict):
    if "hiirs" not in ctx:
        ctx["hiirs"] = build_system(cfg)
        ctx["traditional"] = build_traditional(cfg)
    return ctx["hiirs"], ctx["traditional"]


def _png_from_writer(writer, *args) -> bytes:
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "fig.png"
        writer(*args, p)
        return p.read_bytes()


# ----------------------------------------------------------------------------- assumptions
def assumptions_section(cfg: Config, ctx: dict) -> Section:
    rows = tuple((a.key, a.value, a.reason) for a in cfg.assumptions)
    table = Table("assumptions", "Parameters the paper does not state", ("key", "value", "reason"), rows,
                  note="Change any of them with `--set key=value` or a configuration file; "
                       "`hiirs config show` prints the whole effective configuration.")
    text = (f"{len(rows)} values of the configuration are assumptions. The paper's Table 1 gives the "
            "rest; its units are read as NOTES erratum 6 says (dynamic viscosity in Pa·s, motor "
            "displacement per revolution, valve coefficients in Pa·s/m³).")
    return Section("assumptions", "Assumed parameters", text, (table,),
                   numbers={"assumptions": {a.key: a.value for a in cfg.assumptions}})


# ----------------------------------------------------------------------------- FRF
def frf_section(cfg: Config, ctx: dict) -> Section:
    hiirs, trad = _systems(cfg, ctx)
    f = np.geomspace(0.1, 50.0, 1200)
    s = 2j * np.pi * f
    rh, rt = frequency_response(hiirs, s), frequency_response(trad, s)
    ctx["frf"] = (f, rh, rt)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 6), sharex=True)
    numbers = {}
    for ax, (name, unit) in zip(axes, (("y_b", "m/s² per m"), ("theta", "rad/s² per m"))):
        for label, r, style in (("HIIRS", rh, "-"), ("traditional", rt, "--")):
            # in-phase (bounce) and anti-phase (roll) road inputs of unit amplitude
            h = r.dof(name, "acceleration")
            g = h[:, 0] + h[:, 1] if name == "y_b" else (h[:, 0] - h[:, 1]) / 2
            ax.loglog(f, np.abs(g), style, label=label)
            k = int(np.argmax(np.abs(g[f < 5])))
            numbers[f"{label}_{name}_peak_hz"] = float(f[k])
        ax.set_ylabel(f"|{name} accel.| [{unit}]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    axes[0].set_title("Body acceleration per unit road input: in phase (bounce), anti-phase (roll)")
    axes[1].set_xlabel("frequency [Hz]")
    fig.tight_layout()
    figs = (Figure("frf", "Frequency response", figure_png(fig),
                   "Bounce acceleration for equal left/right road inputs, roll acceleration for "
                   "opposite inputs of ±0.5 m (1 m left–right difference), per metre."),)
    text = ("Transfer functions `H = B(s)⁻¹ F(s)` (Eq. 43) of the coupled system and of the "
            "traditional car (Table 6 springs and dampers), evaluated on 1200 log-spaced "
            "frequencies. `hiirs frf` writes every DOF, node pressure and flow as CSV.")
    return Section("frf", "Frequency response (Section 3.2.1)", text, (), figs, numbers)


# ----------------------------------------------------------------------------- energy
def energy_section(cfg: Config, ctx: dict) -> Section:
    from hiirs import paperdata
    from hiirs.energy import plot_power_vs_load, power_trace, road_mean_power, tradeoff_study

    hiirs, _ = _systems(cfg, ctx)
    spec = road_spectrum(cfg.road, "C")
    coh = coherence_model(cfg.road)
    band = cfg.analysis.band
    speeds = paperdata.TABLE7_SPEEDS_KMH
    results = [road_mean_power(hiirs, spec, coh, v / 3.6, band=band, n_freq=3000) for v in speeds]
    rows = []
    for v, r, p_tab, p_con in zip(speeds, results, paperdata.TABLE7_POWER_W, paperdata.CONCLUSION_POWER_W):
        flag = "" if p_tab == p_con else f"the conclusion says {p_con} W"
        rows.append(comparison_row(f"Class C, {v:g} km/h", "harvested power", "W", p_tab,
                                   r.total_harvested, flag))
    t7 = Table("table7", "Table 7: energy harvesting power", COMPARISON_COLUMNS, tuple(rows),
               note="Mean electrical power in the load resistances of both motors, "
                    "`R_e E[I²]` integrated exactly over the band from the current PSD.")
    cats = sorted(results[0].categories)
    flows = Table("power_balance", "Where the vibration power goes, Class C (W)",
                  ("element", *[f"{v:g} km/h" for v in speeds]),
                  tuple((c, *[float(r.categories[c]) for r in results]) for c in cats)
                  + (("total from the road", *[r.total_input for r in results]),
                     ("harvesting efficiency", *[r.efficiency for r in results])))
    trace = power_trace(hiirs, spec, coh, speeds[-1] / 3.6, duration=20.0, dt=1e-3, seed=2021, band=band)
    fig, ax = plt.subplots(figsize=(7.5, 3.2))
    for v in speeds:
        tr = trace if v == speeds[-1] else power_trace(hiirs, spec, coh, v / 3.6, duration=20.0, dt=1e-3,
                                                       seed=2021, band=band)
        ax.plot(tr.t, tr.power.sum(axis=1), lw=0.6, label=f"{v:g} km/h (mean {tr.power.sum(axis=1).mean():.2f} W)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("harvested power [W]")
    ax.set_xlim(0, 20)
    ax.legend(fontsize=8)
    ax.set_title("Harvested power, Class C road (one seeded realisation)")
    fig.tight_layout()
    figs = [Figure("figure10", "Figure 10: harvested power in time", figure_png(fig),
                   "Inverse-FFT realisation with random phases (seed 2021) of `R_e I²` summed over "
                   "the motors; its time average converges to the exact mean of Table 7.")]
    sweep = tradeoff_study(hiirs, "load_resistance", np.geomspace(0.5, 200, 25), spec, coh,
                           72 / 3.6, band=band, n_freq=800)
    figs.append(Figure("power_vs_load", "Harvested power against load resistance",
                       _png_from_writer(plot_power_vs_load, sweep),
                       "Class C, 72 km/h; the optimum is marked."))
    numbers = {"table7": {f"{v:g}": r.to_dict() for v, r in zip(speeds, results)},
               "optimum_load_resistance_ohm": float(sweep.optimum[0]) if hasattr(sweep, "optimum") else None}
    text = ("The mean power is computed exactly as `R_e E[I²]`, the integral of the current PSD "
            "(NOTES: with the motor linear in flow, no time simulation is needed). The paper "
            "obtained Table 7 from an inverse-FFT time trace (Eq. 60). The computed powers are "
            "far below the paper's: see `docs/energy.md` for the discussion; the table of "
            "where the power goes shows that most of the vibration power is dissipated in the "
            "check valves and the accumulator valves, because the accumulator branches are a "
            "much lower impedance than the motor.")
    return Section("energy", "Energy harvesting (Section 4, Table 7, Figure 10)", text, (t7, flows),
                   tuple(figs), numbers)


STEPS = (
    ("assumptions", "Assumed parameters", assumptions_section),
    ("frf", "Frequency response", frf_section),
    ("energy", "Energy harvesting", energy_section),
)
