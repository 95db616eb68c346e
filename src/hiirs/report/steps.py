"""The analyses of the reproduction report, one function per section.

Paper values appear here only as reference data (``hiirs.paperdata``) set beside the
computed ones; every computed number comes from the model.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hiirs import defaults, outputs
from hiirs.output.provenance import unit_text
from hiirs.config import Config, build_system, build_traditional
from hiirs.numerics.grid import FrequencyGrid
from hiirs.output.plotting import figure_png
from hiirs.report.document import COMPARISON_COLUMNS, Figure, Section, Table, comparison_row
from hiirs.report.circuit_section import circuit_section
from hiirs.report.timedomain_section import timedomain_section
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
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


def _track_patterns(mech) -> dict[str, np.ndarray]:
    """Road-input weights that excite heave (tracks in phase) and roll (in anti-phase)."""
    if len(mech.road_names) != 2:
        raise ValueError("the FRF section excites the two tracks of a half car in phase and in "
                         f"anti-phase; this model has road inputs {list(mech.road_names)}")
    return {"heave_acc": np.array([1.0, 1.0]), "roll_acc": np.array([0.5, -0.5])}


def _table3_dofs(mech) -> list[int]:
    """DOF indices of the paper's Table 3 shape components (:data:`paperdata.TABLE3_SHAPE_ROLES`)."""
    from hiirs import paperdata

    left = {role: list(mech.role_indices(role)) for role in set(paperdata.TABLE3_SHAPE_ROLES)}
    return [left[role].pop(0) for role in paperdata.TABLE3_SHAPE_ROLES]


# ----------------------------------------------------------------------------- assumptions
def assumptions_section(cfg: Config, ctx: dict) -> Section:
    rows = tuple((a.key, a.value, a.reason) for a in cfg.assumptions)
    table = Table("assumptions", "Parameters the paper does not state", ("key", "value", "reason"), rows,
                  note="Change any of them with `--set key=value` or a configuration file; "
                       "`hiirs config show` prints the whole effective configuration.")
    text = (f"{len(rows)} values of the configuration are assumptions. The paper's Table 1 gives the "
            "rest; its units are read as `docs/model.md` (erratum 6) states them (dynamic viscosity "
            "in Pa·s, motor displacement per revolution, valve coefficients in Pa·s/m³).")
    return Section("assumptions", "Assumed parameters", text, (table,),
                   numbers={"assumptions": {a.key: a.value for a in cfg.assumptions}})


# ----------------------------------------------------------------------------- FRF
def frf_section(cfg: Config, ctx: dict) -> Section:
    hiirs, trad = _systems(cfg, ctx)
    grid = FrequencyGrid.from_band(defaults.get("report.frf_band"), defaults.get("report.frf_points"))
    f = grid.f
    rh, rt = frequency_response(hiirs, grid), frequency_response(trad, grid)
    ctx["frf"] = (f, rh, rt)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 6), sharex=True)
    numbers = {}
    patterns = _track_patterns(hiirs.mechanics)
    for ax, name in zip(axes, ("heave_acc", "roll_acc")):
        for label, system, r, style in (("HIIRS", hiirs, rh, "-"), ("traditional", trad, rt, "--")):
            # in-phase (heave) and anti-phase (roll) road inputs of unit amplitude
            g = outputs.transfer(r, system.mechanics, name) @ patterns[name]
            ax.loglog(f, np.abs(g), style, label=label)
            k = int(np.argmax(np.abs(g[f < 5])))
            numbers[f"{label}_{outputs.statistic_name(name, 'peak_hz')}"] = float(f[k])
        ax.set_ylabel(f"|{name}| [{outputs.unit_of(name)} per m]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    axes[0].set_title("Body acceleration per unit road input: in phase (bounce), anti-phase (roll)")
    axes[1].set_xlabel("frequency [Hz]")
    fig.tight_layout()
    figs = (Figure("frf", "Frequency response", figure_png(fig),
                   "Bounce acceleration for equal left/right road inputs, roll acceleration for "
                   "opposite inputs of ±0.5 m (1 m left–right difference), per metre."),)
    text = ("Transfer functions `H = B(s)⁻¹ F(s)` (Eq. 43) of the coupled system and of the "
            "traditional car (Table 6 springs and dampers), evaluated on "
            f"{grid.n} log-spaced frequencies. `hiirs frf` writes every DOF, node pressure and flow as CSV.")
    return Section("frf", "Frequency response (Section 3.2.1)", text, (), figs, numbers)


# ----------------------------------------------------------------------------- energy
def energy_section(cfg: Config, ctx: dict) -> Section:
    from hiirs import paperdata
    from hiirs.energy import (plot_power_vs_comfort, plot_power_vs_load, power_trace, road_mean_powers,
                              tradeoff_study)

    hiirs, _ = _systems(cfg, ctx)
    spec = road_spectrum(cfg.road, "C")
    coh = coherence_model(cfg.road)
    band = cfg.analysis.band
    speeds = paperdata.TABLE7_SPEEDS_KMH
    grid = FrequencyGrid.from_band(band, defaults.get("report.power_points"))
    results = road_mean_powers(hiirs, spec, coh, [kmh_to_ms(v) for v in speeds], grid)
    rows = []
    for v, r, p_tab, p_con in zip(speeds, results, paperdata.TABLE7_POWER_W, paperdata.CONCLUSION_POWER_W):
        flag = "" if p_tab == p_con else f"the conclusion says {p_con} W"
        rows.append(comparison_row(f"Class {paperdata.TABLE7_ROAD_CLASS}, {v:g} km/h", "harvested_power",
                                   outputs.unit_of("harvested_power"), p_tab, r.total_harvested, flag))
    t7 = Table("table7", "Table 7: energy harvesting power", COMPARISON_COLUMNS, tuple(rows),
               note="Mean electrical power in the load resistances of both motors, "
                    "`R_e E[I²]` integrated exactly over the band from the current PSD.")
    cats = sorted(results[0].categories)
    flows = Table("power_balance", "Where the vibration power goes, Class C (W)",
                  ("element", "unit", *[f"{v:g} km/h" for v in speeds]),
                  tuple((c, "W", *[float(r.categories[c]) for r in results]) for c in cats)
                  + (("total from the road", "W", *[r.total_input for r in results]),
                     ("harvesting efficiency", "1", *[r.efficiency for r in results])))
    fig, ax = plt.subplots(figsize=(7.5, 3.2))
    for k, v in enumerate(speeds):
        tr = power_trace(hiirs, spec, coh, kmh_to_ms(v), duration=20.0, dt=defaults.get("simulation.output_step"),
                         seed=2021 + k, band=band)
        ax.plot(tr.t, tr.power.sum(axis=1), lw=0.6, label=f"{v:g} km/h (mean {tr.power.sum(axis=1).mean():.2f} W)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("harvested power [W]")
    ax.set_xlim(0, 20)
    ax.legend(fontsize=8)
    ax.set_title("Harvested power, Class C road (one seeded realisation)")
    fig.tight_layout()
    figs = [Figure("figure10", "Figure 10: harvested power in time", figure_png(fig),
                   "Inverse-FFT realisations with random phases (seeds 2021, 2022, 2023) of `R_e I²` summed over "
                   "the motors; its time average converges to the exact mean of Table 7.")]
    u72 = kmh_to_ms(72.0)
    sweep_grid = FrequencyGrid.from_band(band, defaults.get("report.tradeoff_points"))
    sweep = tradeoff_study(hiirs, "load_resistance", np.geomspace(0.5, 200, 25), spec, coh,
                           u72, sweep_grid)
    figs.append(Figure("power_vs_load", "Harvested power against load resistance",
                       _png_from_writer(plot_power_vs_load, sweep),
                       "Class C, 72 km/h; the optimum is marked."))
    sweeps = [sweep,
              tradeoff_study(hiirs, "displacement", np.geomspace(3e-6, 30e-6, 9), spec, coh, u72,
                             sweep_grid),
              tradeoff_study(hiirs, "accumulator_pressure_scale", np.geomspace(1.0, 3.0, 9), spec, coh,
                             u72, sweep_grid)]
    figs.append(Figure("power_vs_comfort", "Harvested power against ride comfort",
                       _png_from_writer(plot_power_vs_comfort, sweeps),
                       "Class C, 72 km/h: RMS heave (bounce) and roll acceleration against harvested power as "
                       "the load resistance (0.5-200 Ω), the motor displacement (3-30 cm³/rev) and the "
                       "accumulator mean pressures (×1 to ×3) vary; the end values are annotated."))
    numbers = {"table7": {f"{v:g}": r.to_dict() for v, r in zip(speeds, results)},
               "optimum_load_resistance_ohm": float(sweep.optimum[0]),
               "optimum_power_w": float(sweep.optimum[1])}
    text = ("The mean power is computed exactly as `R_e E[I²]`, the integral of the current PSD "
            "(with the motor linear in flow no time simulation is needed, `docs/energy.md`). The paper "
            "obtained Table 7 from an inverse-FFT time trace (Eq. 60). The computed powers are "
            "far below the paper's: see `docs/energy.md` for the discussion; the table of "
            "where the power goes shows that most of the vibration power is dissipated in the "
            "check valves and the accumulator valves, because the accumulator branches are a "
            "much lower impedance than the motor.")
    return Section("energy", "Energy harvesting (Section 4, Table 7, Figure 10)", text, (t7, flows),
                   tuple(figs), numbers)


# ----------------------------------------------------------------------------- modes
def _shape_text(v) -> str:
    v = complex(v)
    v = complex(round(v.real, 2) + 0.0, round(v.imag, 2) + 0.0)  # no "-0.00"
    if abs(v.imag) < 5e-3:
        return f"{v.real:.2f}"
    if abs(v.real) < 5e-3:
        return f"{v.imag:.2f}i"
    return f"{v.real:.2f}{v.imag:+.2f}i"


def modes_section(cfg: Config, ctx: dict) -> Section:
    from hiirs import paperdata
    from hiirs.modal.solver import modal_analysis
    from hiirs.modal.figure import plot_determinant_map

    hiirs, trad = _systems(cfg, ctx)
    ma = modal_analysis(hiirs)
    mt = modal_analysis(trad)
    ctx["modal"] = ma
    found = {m.label: m for m in ma.modes}
    cert = ma.certificate
    rows2, rows3, shapes = [], [], []
    for label, lam_p in paperdata.TABLE2_EIGENVALUES.items():
        m = found.get(label)
        lam = None if m is None else complex(m.eigenvalue)
        rows2.append(comparison_row(label, "Re s", "1/s", lam_p.real, None if lam is None else lam.real))
        rows2.append(comparison_row(label, "|Im s|", "rad/s", abs(lam_p.imag), None if lam is None else abs(lam.imag)))
        ref = paperdata.TABLE3_MODES[label]
        rows3.append(comparison_row(label, "natural frequency", "Hz", ref["frequency_hz"],
                                    None if m is None else float(m.frequency_hz)))
        rows3.append(comparison_row(label, "damping ratio", "1", ref["damping_ratio"],
                                    None if m is None else float(m.damping_ratio)))
        # the paper's eigenvalues have negative imaginary parts: compare the conjugate shape
        comp = [] if m is None else [np.conj(x) for x in m.shape]
        for k, dof in enumerate(_table3_dofs(hiirs.mechanics)):
            shapes.append((label, hiirs.mechanics.dof_names[dof], _shape_text(ref["shape"][k]),
                           "–" if m is None else _shape_text(comp[dof])))
    flag = "" if cert.holds else "CERTIFICATE DOES NOT HOLD"
    t2 = Table("table2", "Table 2: eigenvalues of the HIIRS car", COMPARISON_COLUMNS, tuple(rows2),
               note="The paper lists the eigenvalues with negative imaginary parts; their conjugates "
                    "are eigenvalues too, and the comparison is on |Im s|.")
    t3 = Table("table3", "Table 3: natural frequency and damping ratio (Eq. 40)", COMPARISON_COLUMNS,
               tuple(rows3))
    t3s = Table("table3_shapes", "Table 3: mode shapes (largest component 1)",
                ("mode", "dof", "paper", "computed"), tuple(shapes), units=(None, None, "1", "1"),
                note="Computed shapes are given for the eigenvalue with negative imaginary part, "
                     "the paper's sign. The extraction of the paper lost some signs (`0.210.23i`); "
                     "`hiirs.paperdata` says how each was read.")
    trows = tuple((m.label, float(complex(m.eigenvalue).real), float(complex(m.eigenvalue).imag),
                   float(m.frequency_hz), float(m.damping_ratio)) for m in mt.modes)
    tt = Table("modes_traditional", "Modes of the traditional car",
               ("mode", "Re s", "Im s", "frequency_hz", "damping_ratio"), trows,
               units=(None, "1/s", "1/s", "Hz", "1"))
    fig6 = _png_from_writer(lambda path: plot_determinant_map(hiirs, path, ma.region, analysis=ma))
    figs = (Figure("figure6", "Figure 6: log|det| over the complex plane", fig6,
                   "The roots found by the certified solver are marked."),)
    hyd = len(ma.hydraulic_modes)
    text = (f"All eigenvalues of the nonlinear problem `B(s) v = 0` in the rectangle "
            f"{ma.region.re_min:g} ≤ Re s ≤ {ma.region.re_max:g}, "
            f"{ma.region.im_min:g} ≤ Im s ≤ {ma.region.im_max:.4g} rad/s are found by a contour-integral "
            f"method and refined by Newton's method; the argument principle on the boundary expects "
            f"**{cert.expected}** eigenvalues and **{cert.found}** were found: the certificate "
            f"{'holds' if cert.holds else 'DOES NOT HOLD'}{' (contour moved: ' + cert.note + ')' if cert.moved else ''}. "
            f"{hyd} purely hydraulic mode(s) and {len(ma.real_eigenvalues)} real (overdamped) eigenvalue(s) "
            f"on the searched interval of the real axis are listed in `results.json`; the real axis holds "
            f"{len(ma.singular_points)} singular point(s) (pipeline essential singularities, accumulator and "
            "motor poles), excluded from the search. The mode labels come from the shapes. "
            "See `docs/modes.md`.")
    numbers = {"hiirs": ma.to_dict(), "traditional": mt.to_dict(), "certificate_flag": flag}
    return Section("modes", "Free vibration (Section 3.1, Tables 2–3, Figure 6)", text,
                   (t2, t3, t3s, tt), figs, numbers)


# ----------------------------------------------------------------------------- road
def road_section(cfg: Config, ctx: dict) -> Section:
    from hiirs.analysis.comparison import compare
    from hiirs.analysis.figures_road import write_road_figures

    comp = compare(cfg)
    t5, t6 = comp.table5, comp.table6
    with tempfile.TemporaryDirectory() as d:
        paths = write_road_figures(cfg, d)
        figs = tuple(Figure(k, {"figure7": "Figure 7: HIIRS acceleration PSD, Class B",
                                "figure8": "Figure 8: HIIRS acceleration PSD, Class C",
                                "figure9": "Figure 9: HIIRS vs traditional, Class B"}[k],
                            Path(p).read_bytes(),
                            "One-sided PSDs per Hz of body heave (bounce, m²/s⁴/Hz) and roll (rad²/s⁴/Hz) "
                            "acceleration at 36, 72 and 108 km/h.")
                     for k, p in sorted(paths.items()))
    numbers = {"table5": t5.to_records(), "table6": t6.to_records(),
               "traditional_undamped_hz": dict(comp.traditional_undamped_hz)}
    text = (f"Random response to ISO 8608 roads with the {cfg.road.coherence} left/right coherence "
            f"(track {cfg.road.track:g} m, waviness {cfg.road.waviness:g}), one-sided PSDs per Hz "
            f"(Eq. 55), RMS over {cfg.analysis.band_low:g}–{cfg.analysis.band_high:g} Hz. The "
            "'natural frequency' of Tables 5–6 is the peak of the acceleration PSD. In a linear "
            "model the RMS scales with the square root of the road coefficient, so every Class C / "
            "Class B ratio is exactly 2; the paper's Table 5 breaks this in some cells (flagged). "
            "See `docs/road.md` for the discussion of the absolute values.")
    return Section("road", "Random road response (Section 3.2.2, Tables 5–6, Figures 7–9)", text,
                   (t5, t6), figs, numbers)


# ----------------------------------------------------------------------------- calibration
def calibration_section(cfg: Config, ctx: dict) -> Section:
    from hiirs.calibration import parameter, parameter_overrides
    from hiirs.calibration.targets import builtin_target
    target = builtin_target("table3")
    fitted = tuple(parameter(n) for n in ("ha_mean_pressure", "la_mean_pressure", "line_length"))
    from hiirs.calibration.fit import current_value
    from hiirs.config import with_overrides

    r0 = target.residuals(cfg)
    cost0 = 0.5 * float(r0 @ r0)
    rows = [(lab, "Hz" if lab.endswith("frequency_hz") else "1", t, t * (1 + r), float(r))
            for lab, t, r in zip(target.labels, target.values, r0)]
    # local optimality: the cost at ±5 % of each fitted parameter (within its range)
    checks = []
    for p in fitted:
        v = current_value(cfg, p)
        for factor in (0.95, 1.05):
            w = min(max(v * factor, p.low), p.high)
            if w == v:
                checks.append((p.name, unit_text(p.unit), v, w, cost0, "at range limit"))
                continue
            r = target.residuals(with_overrides(cfg, parameter_overrides((p,), (w,))))
            checks.append((p.name, unit_text(p.unit), v, w, 0.5 * float(r @ r), ""))
    t_res = Table("calibration_table3", "Table 3 residuals of the configuration",
                  ("quantity", "unit", "paper", "computed", "residual"), tuple(rows),
                  units=(None, None, None, None, "1"),
                  note=f"Cost ½Σr² = {cost0:.4g}. Residuals are relative differences.")
    t_chk = Table("calibration_local_check", "Cost at ±5 % of each fitted parameter",
                  ("parameter", "unit", "value", "perturbed", "cost", "note"), tuple(checks),
                  units=(None, None, None, None, "1", None),
                  note="A fitted value is at a (local) least-squares optimum when every perturbation "
                       "raises the cost or is blocked by the parameter's range.")
    is_min = all(c[4] >= cost0 - 1e-12 for c in checks)
    text = ("The preset's accumulator mean pressures and line length are the rounded result of "
            "`hiirs calibrate --target table3 --params ha_mean_pressure,la_mean_pressure,line_length` "
            "(bounded least squares on the relative errors of the four frequencies and damping "
            f"ratios). The live check below finds the preset {'at' if is_min else 'NOT at'} a local "
            "optimum of that fit. The remaining misfit (bounce frequency about 16 % high while roll "
            "and wheel hop fit within a few per cent) is structural: no value of these three "
            "parameters brings both body modes down together, because the accumulators stiffen roll "
            "far more than bounce (flow area A1+A2 against A1−A2). "
            "Whether Table 3 and Table 7 can be met together is answered by the sensitivity section "
            "below: within every parameter's plausible range the harvested power stays far below "
            "Table 7 (see `docs/calibration.md`).")
    return Section("calibration", "Calibration of the unstated parameters", text, (t_res, t_chk),
                   numbers={"residuals": dict(zip(target.labels, map(float, r0))), "cost": cost0,
                            "local_optimum": is_min,
                            "checks": [dict(zip(("parameter", "value", "perturbed", "cost", "note"), c[:1] + c[2:]))
                                       for c in checks]})


# ----------------------------------------------------------------------------- sensitivity
def sensitivity_section(cfg: Config, ctx: dict) -> Section:
    from hiirs import paperdata
    from hiirs.calibration.sensitivity import METRICS, sensitivity, tornado_png

    res = sensitivity(cfg, n_freq=defaults.get("report.sensitivity_points"))
    rows = []
    for p, lo, hi in zip(res.parameters, res.low, res.high):
        for k in METRICS:
            rows.append((p.name, k, unit_text(p.unit), p.low, p.high, unit_text(METRICS[k][1]), res.base[k], lo[k],
                         hi[k]))
    t = Table("sensitivity", "Headline results at each end of each parameter's plausible range",
              ("parameter", "metric", "parameter_unit", "low", "high", "metric_unit", "base", "at low", "at high"),
              tuple(rows),
              note="One parameter at a time; the others at the preset's values.")
    ranges = Table("parameter_ranges", "Plausible ranges of the unstated parameters",
                   ("parameter", "keys", "unit", "low", "high", "reason"),
                   tuple((p.name, ", ".join(p.keys), unit_text(p.unit), p.low, p.high, p.reason)
                         for p in res.parameters))
    pmax = max(max(lo["harvested_power"], hi["harvested_power"]) for lo, hi in zip(res.low, res.high))
    need = paperdata.TABLE7_POWER_W[-1]
    claims = paperdata.REDUCTION_CLAIMS["section 3.2.2 and conclusion (72 km/h, Class B)"]
    text = (f"Harvested power at 108 km/h on Class C: {res.base['harvested_power']:.3g} W at the preset; the "
            f"largest value any single parameter reaches within its range is {pmax:.3g} W, against "
            f"{need} W in Table 7. The RMS reductions against the traditional car at 72 km/h on Class B "
            f"are {100 * res.base['heave_acc_rms_reduction']:.1f} % (bounce) and "
            f"{100 * res.base['roll_acc_rms_reduction']:.1f} % (roll), against the paper's "
            f"{claims[0]:.2f} % and {claims[1]:.2f} %.")
    figs = (Figure("tornado", "Sensitivity of the headline results", tornado_png(res),
                   "Change of each result when one parameter goes to the low (blue) or high (orange) "
                   "end of its plausible range."),)
    return Section("sensitivity", "Sensitivity to the unstated parameters", text, (ranges, t), figs,
                   res.to_dict() | {"max_harvested_power": pmax})


STEPS = (
    ("assumptions", "Assumed parameters", assumptions_section),
    ("circuit", "Hydraulic circuit", circuit_section),
    ("frf", "Frequency response", frf_section),
    ("modes", "Free vibration", modes_section),
    ("road", "Random road response", road_section),
    ("energy", "Energy harvesting", energy_section),
    ("calibration", "Calibration", calibration_section),
    ("sensitivity", "Sensitivity", sensitivity_section),
    ("timedomain", "Time domain", timedomain_section),
)
