"""The design report of any configuration: modes, FRF, road response, power, cornering.

:func:`design_steps` returns the analyses of ``hiirs report``, each a
:class:`~hiirs.report.document.Section` built for whatever vehicle and circuit the
configuration describes (half car, full car, any interconnection): nothing here names a
DOF, a strut or a circuit. Every comparison is against the configuration's traditional
car (``[traditional]``: the same vehicle on conventional springs, dampers and bars).

With ``linearisation="statistical"`` the road, power and sensitivity sections take the
HIIRS car's circuit at the fixed point of its statistical linearisation on each road
(:func:`hiirs.statlin.fixedpoint.fixed_point`, docs/statistical-linearisation.md): RMS
values of the equivalent linear circuit, the harvested power of the mean motor flow
plus the fluctuations', and the mean pressures. The modes, the frequency response and
the cornering stay those of the configured linear model (they have no road to
linearise about).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from hiirs import defaults
from hiirs.config import Config, build_system, build_traditional
from hiirs.numerics.grid import FrequencyGrid
from hiirs.errors import ConfigError, HiirsError
from hiirs.output.provenance import unit_text
from hiirs.report.circuit_section import circuit_section
from hiirs.report.document import Figure, Section, Table

__all__ = ["design_steps", "LINEARISATIONS", "ROLL_ARM", "TURN_DURATION", "SENSITIVITY_STEP"]

#: Height of the centre of gravity above the roll axis for the roll gradient (m), stated.
ROLL_ARM = 0.5
#: Duration of the steady turn of the roll gradient (s), stated.
TURN_DURATION = 5.0
#: Relative step of the local sensitivities.
SENSITIVITY_STEP = 0.1
#: How the road, power and sensitivity sections treat the circuit's nonlinear elements.
LINEARISATIONS = ("linear", "statistical")


def _systems(cfg: Config, ctx: dict):
    if "systems" not in ctx:
        ctx["systems"] = {"hiirs": build_system(cfg), "traditional": build_traditional(cfg)}
    return ctx["systems"]


def _statistical(ctx: dict) -> bool:
    return ctx["linearisation"] == "statistical"


def _fixed_point(cfg: Config, ctx: dict, cls: str, kmh: float):
    """The HIIRS car's statistical fixed point on one road, computed once per report."""
    from hiirs.road.settings import coherence_model, road_spectrum
    from hiirs.road.speed import kmh_to_ms
    from hiirs.config import build_model
    from hiirs.statlin.fixedpoint import fixed_point

    cache = ctx.setdefault("fixed_points", {})
    if (cls, kmh) not in cache:
        if "physical_model" not in ctx:
            ctx["physical_model"] = build_model(cfg)
        cache[(cls, kmh)] = fixed_point(ctx["physical_model"], road_spectrum(cfg.road, cls),
                                        coherence_model(cfg.road, None), kmh_to_ms(kmh), band=cfg.analysis.band,
                                        leg_law=ctx["leg_law"])
    return cache[(cls, kmh)]


def _road_systems(cfg: Config, ctx: dict, cls: str, kmh: float):
    """The systems the road analyses take on one road: the HIIRS car's equivalent circuit
    at its fixed point under the statistical linearisation, else the configured ones."""
    systems = dict(_systems(cfg, ctx))
    if _statistical(ctx):
        systems["hiirs"] = _fixed_point(cfg, ctx, cls, kmh).equivalent
    return systems


_STATISTICAL_NOTE = (" The HIIRS car is taken at the fixed point of its statistical linearisation on each road "
                     "(`docs/statistical-linearisation.md`): every check valve and accumulator replaced by its "
                     "Gaussian equivalent, the mean pressures solved beside it.")


def _body_quantities(mech) -> list[str]:
    return [f"{role}_acc" for role in ("heave", "roll", "pitch") if mech.has_role(role)]


def modes_section(cfg: Config, ctx: dict) -> Section:
    from hiirs.modal.solver import modal_analysis

    rows, numbers = [], {}
    for name, system in _systems(cfg, ctx).items():
        res = modal_analysis(system, real_interval=None)
        numbers[name] = {"holds": res.holds, "modes": [
            {"label": m.label, "frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio} for m in res.modes]}
        rows += [(name, m.label, m.frequency_hz, m.damping_ratio) for m in res.modes]
        rows.append((name, f"certificate: {'holds' if res.holds else 'DOES NOT HOLD'} "
                           f"({res.certificate.found} of {res.certificate.expected})", None, None))
    table = Table("modes", "Certified modes", ("car", "mode", "frequency_hz", "damping_ratio"), tuple(rows),
                  units=(None, None, "Hz", "1"))
    return Section("modes", "Vibration modes", "Certified modes in the default region "
                   "(argument-principle count of the augmented matrix, `docs/modes.md`); labels "
                   "from the shapes and the DOF roles.", (table,), (), numbers)


def frf_section(cfg: Config, ctx: dict) -> Section:
    from hiirs.outputs import transfer
    from hiirs.output.plotting import figure_png, new_figure
    from hiirs.system import frequency_response

    grid = FrequencyGrid.log(cfg.analysis.band_low, min(cfg.analysis.band_high, defaults.get("report.design_frf_f_max")),
                             defaults.get("report.design_frf_points"))
    f = grid.f
    fig = new_figure((8, 4.5))
    ax = fig.add_subplot(1, 1, 1)
    numbers = {}
    for name, system in _systems(cfg, ctx).items():
        h = frequency_response(system, grid)
        uniform = np.ones(len(system.mechanics.road_names))
        for q in _body_quantities(system.mechanics):
            mag = np.abs(transfer(h, system.mechanics, q) @ uniform)
            ax.loglog(f, np.maximum(mag, 1e-300), label=f"{name}: {q}, all wheels in phase")
            numbers[f"{name}_{q}_peak_hz"] = float(f[int(np.argmax(mag))])
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|H| per m of road input [m/s², rad/s² per m]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    buf = figure_png(fig)
    return Section("frf", "Frequency response", "Body accelerations per metre of a road rise "
                   "under every wheel at once (no delay), HIIRS against the traditional car.", (),
                   (Figure("frf", "Body acceleration transfer functions", buf,
                           "Magnitudes; quantities named as in hiirs.outputs."),), numbers)


def road_section(cfg: Config, ctx: dict) -> Section:
    from hiirs.analysis.road_response import road_response_from_psd
    from hiirs.analysis.road_transfer import road_transfer
    from hiirs.comfort.vtv import vibration_total_value
    from hiirs.road.settings import coherence_model, road_spectrum
    from hiirs.road.speed import kmh_to_ms
    from hiirs.road.tracks import wheel_positions_psd

    band = cfg.analysis.band
    f = FrequencyGrid.from_band(band, defaults.get("report.design_power_points")).f
    coh = coherence_model(cfg.road, None)
    rows, numbers = [], {}
    axes = {"heave_acc": ("z", "rms_wk"), "roll_acc": ("rx", "rms_we"), "pitch_acc": ("ry", "rms_we")}
    transfers: dict = {}
    for name in _systems(cfg, ctx):
        for cls in ctx["classes"]:
            spec = road_spectrum(cfg.road, cls)
            for kmh in ctx["speeds"]:
                system = _road_systems(cfg, ctx, cls, kmh)[name]
                if id(system) not in transfers:
                    transfers[id(system)] = road_transfer(system, f)
                tr = transfers[id(system)]
                u = kmh_to_ms(kmh)
                res = road_response_from_psd(tr, wheel_positions_psd(system.mechanics, spec, coh, u, f),
                                             speed=u, band=band)
                weighted = {}
                for q in _body_quantities(system.mechanics):
                    rows.append((name, cls, kmh, f"{q}_rms", res.rms[q]))
                    weighted[axes[q][0]] = _weighted(f, res.psd[q], q, band)
                vtv = vibration_total_value(weighted)
                rows.append((name, cls, kmh, "vibration_total_value", vtv))
                for key, value in res.rms.items():
                    if key.startswith(("travel[", "tyre_load[")):
                        rows.append((name, cls, kmh, f"{key}_rms", value))
                numbers[f"{name}/{cls}/{kmh:g}"] = {**res.to_dict()["values"], "vibration_total_value": vtv}
    text = ("ISO 8608 roads, the configuration's lateral "
            "coherence between tracks and the exact wheelbase delay between front and rear "
            f"wheels; RMS over {band[0]:g}–{band[1]:g} Hz. The vibration total value combines "
            "the ISO 2631-1 weighted body accelerations at the centre of gravity with the "
            "standard's multiplying factors (seat, comfort).")
    if _statistical(ctx):
        numbers["linearisation"], numbers["leg_law"] = "statistical", ctx["leg_law"]
        text += _STATISTICAL_NOTE
    table = Table("road", "Random road response", ("car", "class", "speed_kmh", "quantity", "unit", "value"),
                  tuple(r[:4] + (_road_unit(r[3]),) + r[4:] for r in rows),
                  units=(None, None, "km/h", None, None, None))
    return Section("road", "Random road response", text, (table,), (), numbers)


def _weighted(f, psd, quantity: str, band) -> float:
    from hiirs.comfort.iso2631 import weighted_rms

    return float(weighted_rms(f, psd, "Wk" if quantity == "heave_acc" else "We", band))


def power_section(cfg: Config, ctx: dict) -> Section:
    from hiirs.energy import road_mean_power
    from hiirs.road.settings import coherence_model, road_spectrum
    from hiirs.road.speed import kmh_to_ms

    coh = coherence_model(cfg.road, None)
    rows, numbers, means = [], {}, []
    for cls in ctx["classes"]:
        for kmh in ctx["speeds"]:
            system = _road_systems(cfg, ctx, cls, kmh)["hiirs"]
            p = road_mean_power(system, road_spectrum(cfg.road, cls), coh, kmh_to_ms(kmh),
                                band=cfg.analysis.band)
            harvested = np.atleast_1d(p.harvested)
            numbers[f"{cls}/{kmh:g}"] = p.to_dict()
            if _statistical(ctx):
                fp = _fixed_point(cfg, ctx, cls, kmh)
                _, mean_flow = fp.motor_means()
                harvested = harvested + np.array([mean_flow[m] for m in p.motor_names])
                numbers[f"{cls}/{kmh:g}"] = {
                    "fluctuation": p.to_dict(), "harvested_power_mean_flow_w": dict(mean_flow),
                    "total_harvested_w": float(np.sum(harvested)), "iterations": fp.iterations,
                    "mean_pressure_pa": dict(fp.mean_pressure)}
                means += [(cls, kmh, node, value) for node, value in fp.mean_pressure.items()]
            rows.append((cls, kmh, "road_power", float(np.sum(p.road_input))))
            rows += [(cls, kmh, f"harvested_power[{m}]", float(v)) for m, v in zip(p.motor_names, harvested)]
            if _statistical(ctx):
                rows += [(cls, kmh, f"harvested_power_mean_flow[{m}]", mean_flow[m]) for m in p.motor_names]
            rows += [(cls, kmh, f"dissipated[{k}]", float(v)) for k, v in p.categories.items()]
    table = Table("power", "Harvested power and the energy balance (W)", ("class", "speed_kmh", "quantity", "W"),
                  tuple(rows), units=(None, "km/h", None, "W"))
    text = ("Exact mean powers from the current and flow PSDs; the dissipation by element category closes the "
            "balance with the road input (`docs/energy.md`).")
    if not _statistical(ctx):
        return Section("power", "Harvested power and energy balance", text, (table,), (), numbers)
    numbers["linearisation"], numbers["leg_law"] = "statistical", ctx["leg_law"]
    text += (_STATISTICAL_NOTE + " The harvested power is the mean motor flow's (listed as "
             "`harvested_power_mean_flow`) plus the fluctuations'. The road power and the dissipation are those "
             "of the equivalent linear circuit: its check valves' dissipation includes the power the rectifier "
             "turns into the mean flow, so the mean flow's electrical power is part of it, not added to the "
             "balance.")
    pressures = Table("mean_pressure", "Mean pressures at the fixed point (Pa)", ("class", "speed_kmh", "node", "Pa"),
                      tuple(means), units=(None, "km/h", None, "Pa"))
    return Section("power", "Harvested power and energy balance", text, (table, pressures), (), numbers)


def _road_unit(quantity: str) -> str:
    """The unit of a row of the road table (the ISO 2631-1 vibration total value is in m/s^2)."""
    from hiirs.outputs import unit_of

    if quantity == "vibration_total_value":
        return "m/s^2"
    try:
        return unit_text(unit_of(quantity))
    except HiirsError:   # a quantity outside the catalogue: no unit rather than no section
        return None


def cornering_section(cfg: Config, ctx: dict) -> Section:
    from hiirs.analysis.cornering import roll_gradient

    rows, numbers = [], {}
    for name, system in _systems(cfg, ctx).items():
        if not system.mechanics.has_role("roll"):
            continue
        turn = roll_gradient(system, ROLL_ARM, TURN_DURATION)
        endless = roll_gradient(system, ROLL_ARM, None)
        rows.append((name, turn, endless))
        numbers[name] = {"roll_gradient_deg_per_g": turn, "static_roll_gradient_deg_per_g": endless}
    table = Table("cornering", "Roll gradient (deg/g)", ("car", f"turn_of_{TURN_DURATION:g}_s", "static"),
                  tuple(rows), units=(None, "deg/g", "deg/g"))
    return Section("cornering", "Steady cornering", f"Body roll per g of lateral acceleration with "
                   f"the centre of gravity {ROLL_ARM:g} m above the roll axis (stated), over a "
                   f"{TURN_DURATION:g} s turn and in the static limit (fluid passed every valve and "
                   "seal).", (table,), (), numbers)


def sensitivity_section(cfg: Config, ctx: dict) -> Section:
    from hiirs.config import with_overrides
    from hiirs.elements import element_type
    from hiirs.energy import road_mean_power
    from hiirs.road.settings import coherence_model, road_spectrum
    from hiirs.road.speed import kmh_to_ms

    cls, kmh = ctx["classes"][-1], ctx["speeds"][-1]
    spec, coh, u = road_spectrum(cfg.road, cls), coherence_model(cfg.road, None), kmh_to_ms(kmh)
    grid = FrequencyGrid.from_band(cfg.analysis.band, defaults.get("report.design_metric_points"))

    def metric(c: Config) -> float:
        if _statistical(ctx):
            from hiirs.config import build_model
            from hiirs.statlin.fixedpoint import fixed_point

            fp = fixed_point(build_model(c), spec, coh, u, band=c.analysis.band, leg_law=ctx["leg_law"])
            p = road_mean_power(fp.equivalent, spec, coh, u, grid)
            return float(np.sum(p.harvested)) + float(sum(fp.motor_means()[1].values()))
        p = road_mean_power(build_system(c), spec, coh, u, grid)
        return float(np.sum(p.harvested)) if np.size(p.harvested) else float(np.sum(p.road_input))

    base = metric(cfg)
    rows = []
    for name, el in cfg.components:
        for fld in element_type(el).fields:
            v = getattr(el, fld.name)
            if fld.unit is None or not isinstance(v, float) or not math.isfinite(v) or v == 0:
                continue
            try:
                new = metric(with_overrides(cfg, [f"components.{name}.{fld.name}={v * (1 + SENSITIVITY_STEP)!r}"]))
            except Exception as exc:  # a step outside a bound: say so, keep going
                rows.append((f"components.{name}.{fld.name}", None, f"not computed: {exc}"))
                continue
            rows.append((f"components.{name}.{fld.name}", (new - base) / base / SENSITIVITY_STEP, ""))
    table = Table("sensitivity", f"Elasticity of the harvested (or road) power, Class {cls} at {kmh:g} km/h",
                  ("parameter", "elasticity", "note"), tuple(rows), units=(None, "1", None))
    text = (f"Relative change of the mean harvested power (the road input power without a motor) per relative "
            f"change of each component parameter, by a {100 * SENSITIVITY_STEP:g} % step.")
    numbers = {"base": base, "elasticities": {r[0]: r[1] for r in rows}}
    if _statistical(ctx):
        text += (" Each variant is taken at its own statistical fixed point (`docs/statistical-linearisation.md`); "
                 "a variant the method cannot take (accumulator mean pressures no longer equal, no fixed point) "
                 "is listed as not computed, with the reason.")
        numbers["linearisation"], numbers["leg_law"] = "statistical", ctx["leg_law"]
    return Section("sensitivity", "Sensitivities", text, (table,), (), numbers)


def design_steps(classes: Sequence[str], speeds_kmh: Sequence[float], linearisation: str = "linear", *,
                 leg_law: str = "relay") -> tuple:
    """The analyses of the design report, for the road classes and speeds asked for.

    Parameters
    ----------
    classes : sequence of str
        ISO 8608 classes (``"B"``, ``"C"``).
    speeds_kmh : sequence of float
        Speeds in km/h.
    linearisation : str
        One of :data:`LINEARISATIONS`: ``"linear"`` (the configured model, default) or
        ``"statistical"`` (the road, power and sensitivity sections at the HIIRS car's
        statistical fixed point on each road).
    leg_law : str
        The rectifier legs' law of the statistical fixed points (default ``"relay"``;
        :data:`hiirs.statlin.leg_laws.CIRCUIT_LEG_LAWS`).

    Returns
    -------
    tuple of (str, str, callable)
        ``(key, title, step)`` as :func:`hiirs.report.reproduce` takes them; each step
        takes ``(cfg, context)``.

    Raises
    ------
    ConfigError
        For an unknown ``linearisation``.
    """
    if linearisation not in LINEARISATIONS:
        raise ConfigError("--linearisation", linearisation, f"one of {list(LINEARISATIONS)}")
    cls, spd = tuple(classes), tuple(float(v) for v in speeds_kmh)

    def with_roads(step):
        def run(cfg, ctx):
            ctx.setdefault("classes", cls)
            ctx.setdefault("speeds", spd)
            ctx.setdefault("linearisation", linearisation)
            ctx.setdefault("leg_law", leg_law)
            return step(cfg, ctx)
        return run

    return tuple((key, title, with_roads(fn)) for key, title, fn in (
        ("circuit", "Hydraulic circuit", circuit_section),
        ("modes", "Vibration modes", modes_section),
        ("frf", "Frequency response", frf_section),
        ("road", "Random road response", road_section),
        ("power", "Harvested power and energy balance", power_section),
        ("cornering", "Steady cornering", cornering_section),
        ("sensitivity", "Sensitivities", sensitivity_section),
    ))
