"""Batched systems and metrics: many designs evaluated as one array computation.

The design axis is an array axis. Swept element parameters become arrays of shape
``(n_design,)`` inside the (frozen) element objects; the Laplace variable is
``s = 2πi f`` broadcast to ``(n_freq, n_design)``; the network reduction
(:func:`hiirs.network.solve_network`), the port impedance, the coupled dynamic
stiffness ``B(s)`` (paper Eq. 10) and the response ``H = B⁻¹ F`` (Eq. 43) are evaluated
for every frequency and design at once, with no Python loop over either. Elements
that are not swept are evaluated on one column of ``s`` and broadcast.

Mechanical parameters (``vehicle.*``, chamber areas, half tracks) change ``M``, ``C``,
``K``, ``K_r``, ``C_r``, the cylinder kinematics and the displacement map ``W``: these
small matrices are assembled per design (a loop over designs that only builds
``(n_design, 4, 4)`` stacks) and then broadcast with ``s`` like everything else.

The formulas are those of :func:`hiirs.system.frequency_response`,
:func:`hiirs.analysis.random_response.road_response` and
:func:`hiirs.energy.road_mean_power`; a design evaluated here equals the same design
evaluated by those functions to rounding (tested to 1e-10 relative).

Modal metrics (``bounce_frequency_hz`` …) come from
:func:`hiirs.modal.analysis.modal_analysis`, one design at a time (a loop; the
eigenvalue search is iterative and per design).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from hiirs.comfort.iso2631 import weighting_magnitude
from hiirs.config import Config, build_system, with_overrides
from hiirs.config.schema import CHAMBERS
from hiirs.elements import Fluid, MotorGenerator, Pipeline, Resistance
from hiirs.energy.power import log_grid
from hiirs.errors import ConfigError, HiirsError
from hiirs.mechanics import half_car_model
from hiirs.network import Branch, Network, Shunt, solve_network
from hiirs.road.coherence import input_psd_matrix
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.spectra import band_rms, peak_frequency
from hiirs.sweep.spec import MODAL_METRICS, ROAD_METRICS, RoadCase

__all__ = ["BatchSystem", "build_batch", "road_metrics", "modal_metrics", "evaluate_designs",
           "DEFAULT_BLOCK_POINTS", "PEAK_BAND"]

#: Frequency × design points evaluated together (bounds the working memory:
#: about 30 kB per point for the paper circuit).
DEFAULT_BLOCK_POINTS = 16384
PEAK_BAND = (0.5, 4.0)
_BOUNCE, _ROLL = "y_b", "theta"


class _Column:
    """An element that is the same for every design: evaluated on one column of s."""

    __slots__ = ("element",)

    def __init__(self, element) -> None:
        self.element = element

    @staticmethod
    def _col(s: np.ndarray) -> np.ndarray:
        return s[..., :1] if s.ndim >= 2 else s

    def transfer(self, s):
        return self.element.transfer(self._col(np.asarray(s)))

    def admittance(self, s):
        return self.element.admittance(self._col(np.asarray(s)))


class _PerDesign:
    """An element whose array parameters do not broadcast with s in its own code:
    one scalar element per design, each evaluated on its column of s (a loop over
    designs for this element only), stacked along the design axis.

    Used for any element that fails the broadcast probe of :func:`_broadcasts` (every
    element of :mod:`hiirs.elements` broadcasts; this keeps other element types usable)."""

    __slots__ = ("elements",)

    def __init__(self, elements) -> None:
        self.elements = tuple(elements)

    def _eval(self, method: str, s):
        s = np.asarray(s)
        cols = [getattr(el, method)(s[..., d]) for d, el in enumerate(self.elements)]
        return np.stack(cols, axis=s.ndim - 1)

    def transfer(self, s):
        return self._eval("transfer", s)

    def admittance(self, s):
        return self._eval("admittance", s)


def _scalar_elements(el, nd: int) -> list:
    out = []
    for d in range(nd):
        ch = {}
        for fld in el.__dataclass_fields__:
            v = getattr(el, fld)
            if isinstance(v, np.ndarray) and v.ndim == 1 and v.size == nd:
                ch[fld] = float(v[d])
            elif isinstance(v, Fluid):
                fc = {g: float(getattr(v, g)[d]) for g in v.__dataclass_fields__
                      if isinstance(getattr(v, g), np.ndarray) and getattr(v, g).size == nd}
                if fc:
                    ch[fld] = replace(v, **fc)
        out.append(replace(el, **ch))
    return out


def _broadcasts(el, nd: int) -> bool:
    """Whether an element with array fields evaluates correctly on s of shape (2, nd)."""
    method = "transfer" if hasattr(el, "transfer") else "admittance"
    s = np.broadcast_to(np.array([2j * np.pi * 0.7, 2j * np.pi * 23.0])[:, None], (2, nd))
    try:
        got = np.asarray(getattr(el, method)(s))
    except (ValueError, TypeError, IndexError):
        return False
    if got.shape[:2] != (2, nd):
        return False
    scal = _scalar_elements(el, nd)
    for d in {0, nd - 1}:
        ref = np.asarray(getattr(scal[d], method)(s[:, d]))
        if not np.allclose(got[:, d], ref, rtol=1e-12, atol=0):
            return False
    return True


@dataclass(frozen=True, eq=False)
class BatchSystem:
    """A HIIRS half car for ``n_design`` designs at once.

    Leading axes of the mechanical arrays are ``(n_design,)`` or ``(1,)`` (shared).

    Attributes
    ----------
    n_design : int
    dof_names, road_names : tuple of str
    mass, damping, stiffness : ndarray, ``(nd|1, n, n)``
    road_stiffness, road_damping : ndarray, ``(nd|1, n, r)``
    kinematics : dict of str to ndarray ``(nd|1, n)``
        Compression row of each cylinder.
    displacement_map : ndarray, ``(nd|1, n_port, n)``
    network : Network
        Elements with array parameters; unswept ones wrapped to be evaluated once.
    strokes : dict of str to ndarray ``(nd|1,)``
    motors : tuple of (int, MotorGenerator)
        Branch index and (batched) element of every motor.
    """

    n_design: int
    dof_names: tuple[str, ...]
    road_names: tuple[str, ...]
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    road_stiffness: np.ndarray
    road_damping: np.ndarray
    kinematics: dict
    displacement_map: np.ndarray
    network: Network
    strokes: dict
    motors: tuple


def _rekey(exc: ConfigError, key: str) -> ConfigError:
    return ConfigError(key, exc.value, exc.expected)


def _by_key(keys, values) -> dict[str, np.ndarray]:
    values = np.asarray(values, dtype=float)
    if values.ndim != 2 or values.shape[1] != len(keys):
        raise ConfigError("designs", values.shape, f"an array of shape (n_design, {len(keys)})")
    return {k: values[:, j].copy() for j, k in enumerate(keys)}


def build_batch(config: Config, keys, values) -> BatchSystem:
    """The batched system of ``config`` with ``keys`` set to the columns of ``values``.

    Parameters
    ----------
    config : Config
        Base configuration.
    keys : sequence of str
        Swept keys (see :func:`hiirs.sweep.spec.sweepable_fields`).
    values : array_like, shape (n_design, len(keys))
        SI values.
    """
    vals = _by_key(keys, values)
    nd = np.asarray(values).shape[0]
    comp_fields: dict[str, dict[str, np.ndarray]] = {}
    fluid_fields: dict[str, np.ndarray] = {}
    cyl_fields: dict[str, dict[str, np.ndarray]] = {}
    veh_fields: dict[str, np.ndarray] = {}
    wheel_fields: dict[str, dict[str, np.ndarray]] = {"left": {}, "right": {}}
    for key, v in vals.items():
        parts = key.split(".")
        if parts[0] == "components" and len(parts) == 3:
            comp_fields.setdefault(parts[1], {})[parts[2]] = v
        elif parts[0] == "fluid" and len(parts) == 2:
            fluid_fields[parts[1]] = v
        elif parts[0] == "cylinders" and len(parts) == 3:
            cyl_fields.setdefault(parts[1], {})[parts[2]] = v
        elif parts[0] == "vehicle" and len(parts) == 2:
            veh_fields[parts[1]] = v
        elif parts[0] == "vehicle" and len(parts) == 3 and parts[1] in wheel_fields:
            wheel_fields[parts[1]][parts[2]] = v
        else:
            raise ConfigError(key, None, "a sweepable key (components.*, cylinders.*, vehicle.*, fluid.*)")

    # ---- hydraulic elements: swept ones get array fields, others are wrapped once
    fluid = config.fluid
    if fluid_fields:
        try:
            fluid = replace(config.fluid, **fluid_fields)
        except ConfigError as exc:
            raise _rekey(exc, f"fluid.{exc.key.split('.')[-1]}") from None
        except TypeError:
            raise ConfigError("fluid", sorted(fluid_fields), "fields of the fluid") from None
    comp_names = {id(el): name for name, el in config.components}
    mapping: dict[int, object] = {}

    def convert(el):
        if id(el) in mapping:
            return mapping[id(el)]
        name = comp_names.get(id(el))
        changes = dict(comp_fields.get(name, {})) if name is not None else {}
        if isinstance(el, Pipeline) and fluid_fields:
            changes["fluid"] = fluid
        if changes:
            try:
                new = replace(el, **changes)
            except ConfigError as exc:
                raise _rekey(exc, f"components.{name}.{exc.key.split('.')[-1]}") from None
            except TypeError:
                raise ConfigError(f"components.{name}", sorted(changes), "fields of that component") from None
            if not _broadcasts(new, nd):
                new = _PerDesign(_scalar_elements(new, nd))
        else:
            new = _Column(el)
        mapping[id(el)] = new
        return new

    for name in comp_fields:
        if name not in comp_names.values():
            raise ConfigError(f"components.{name}", None, "a component of the configuration")
    net = config.network
    branches = []
    motors = []
    for k, b in enumerate(net.branches):
        side = b.name[5:] if b.name.startswith("leak_") else None
        if side is not None and "leakage_resistance" in cyl_fields.get(side, {}):
            try:
                el = Resistance(cyl_fields[side]["leakage_resistance"])
            except ConfigError as exc:
                raise _rekey(exc, f"cylinders.{side}.leakage_resistance") from None
        else:
            el = convert(b.element)
        raw = el.element if isinstance(el, _Column) else el
        if isinstance(raw, MotorGenerator):
            motors.append((k, raw))
        branches.append(Branch(b.name, el, b.inlet, b.outlet))
    shunts = [Shunt(sh.name, convert(sh.element), sh.node) for sh in net.shunts]
    network = Network(net.ports, net.nodes, tuple(branches), tuple(shunts), net.aliases)

    # ---- mechanics
    car = config.vehicle
    mech_swept = bool(veh_fields or wheel_fields["left"] or wheel_fields["right"])
    if mech_swept:
        models = []
        for d in range(nd):
            sides = {}
            for side in ("left", "right"):
                ch = {f: float(v[d]) for f, v in wheel_fields[side].items()}
                sides[side] = replace(getattr(car, side), **ch) if ch else getattr(car, side)
            body = {f: float(v[d]) for f, v in veh_fields.items()}
            try:
                models.append(half_car_model(replace(car, left=sides["left"], right=sides["right"], **body)))
            except ConfigError as exc:
                owner, fld = exc.key.split(".")[0], exc.key.split(".")[-1]
                where = "vehicle" if owner == "vehicle" else "vehicle.<side>"
                raise ConfigError(f"{where}.{fld}", exc.value, exc.expected) from None
    else:
        models = [half_car_model(car)]
    m0 = models[0]
    stack = {f: np.stack([getattr(m, f) for m in models]) for f in
             ("mass", "damping", "stiffness", "road_stiffness", "road_damping")}
    kin = {c.name: np.stack([m.cylinder(c.name).kinematics for m in models]) for c in m0.cylinders}
    npt = len(network.ports)
    areas_swept = any(f in ("upper_area", "lower_area") for fs in cyl_fields.values() for f in fs)
    lead = nd if (mech_swept or areas_swept) else 1
    w = np.zeros((lead, npt, m0.n_dof))
    for ch in config.chambers:
        cyl_name, area_field, _ = CHAMBERS[ch.node]
        area = cyl_fields.get(ch.cylinder, {}).get(area_field)
        a = np.full(lead, ch.area) if area is None else area
        if np.any(~np.isfinite(a)) or np.any(a <= 0):
            raise ConfigError(f"cylinders.{ch.cylinder}.{area_field}", a, "positive areas in m^2")
        w[:, network.ports.index(ch.node), :] = ch.orientation * a[:, None] * kin[ch.cylinder]
    strokes = {}
    for side, spec in config.cylinders:
        st = cyl_fields.get(side, {}).get("stroke")
        strokes[side] = np.array([spec.stroke]) if st is None else st
    return BatchSystem(nd, m0.dof_names, m0.road_names, stack["mass"], stack["damping"],
                       stack["stiffness"], stack["road_stiffness"], stack["road_damping"], kin, w,
                       network, strokes, tuple(motors))


def _take(arr: np.ndarray, sl: slice) -> np.ndarray:
    return arr if arr.shape[0] == 1 else arr[sl]


def _sub_batch(bs: BatchSystem, sl: slice) -> BatchSystem:
    """The designs ``sl`` of a batch (element arrays sliced too)."""
    n = len(range(*sl.indices(bs.n_design)))
    cache: dict[int, object] = {}

    def cut(el):
        if isinstance(el, _Column):
            return el
        if isinstance(el, _PerDesign):
            if id(el) not in cache:
                cache[id(el)] = _PerDesign(el.elements[sl])
            return cache[id(el)]
        if id(el) in cache:
            return cache[id(el)]
        changes = {}
        for fld in el.__dataclass_fields__:
            v = getattr(el, fld)
            if isinstance(v, np.ndarray) and v.ndim == 1 and v.size == bs.n_design:
                changes[fld] = v[sl]
            elif isinstance(v, Fluid):
                fc = {g: getattr(v, g)[sl] for g in v.__dataclass_fields__
                      if isinstance(getattr(v, g), np.ndarray) and getattr(v, g).size == bs.n_design}
                if fc:
                    changes[fld] = replace(v, **fc)
        new = replace(el, **changes) if changes else el
        cache[id(el)] = new
        return new

    net = bs.network
    branches = tuple(Branch(b.name, cut(b.element), b.inlet, b.outlet) for b in net.branches)
    shunts = tuple(Shunt(s.name, cut(s.element), s.node) for s in net.shunts)
    network = Network(net.ports, net.nodes, branches, shunts, net.aliases)
    motors = tuple((k, el.element if isinstance(el, _Column) else el)
                   for k, el in ((k, branches[k].element) for k, _ in bs.motors))
    return BatchSystem(n, bs.dof_names, bs.road_names, _take(bs.mass, sl), _take(bs.damping, sl),
                       _take(bs.stiffness, sl), _take(bs.road_stiffness, sl),
                       _take(bs.road_damping, sl), {k: _take(v, sl) for k, v in bs.kinematics.items()},
                       _take(bs.displacement_map, sl), network,
                       {k: _take(v, sl) for k, v in bs.strokes.items()}, motors)


def _band_integral(f: np.ndarray, y: np.ndarray, band: tuple[float, float]) -> np.ndarray:
    """Trapezoidal integral of ``y`` (nfreq, nd) over ``band`` (edges interpolated)."""
    lo, hi = band
    inner = (f > lo) & (f < hi)
    j = np.clip(np.searchsorted(f, [lo, hi], side="right") - 1, 0, f.size - 2)
    t = (np.array([lo, hi]) - f[j]) / (f[j + 1] - f[j])
    edges = y[j] * (1.0 - t)[:, None] + y[j + 1] * t[:, None]
    fb = np.concatenate(([lo], f[inner], [hi]))
    yb = np.concatenate((edges[:1], y[inner], edges[1:]), axis=0)
    return np.trapezoid(yb, fb, axis=0)


def _quad(ha: np.ndarray, hb: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """``Re Σ_jk conj(H_a,j) S_jk H_b,k`` for ``(nfreq, nd, r)`` arrays."""
    return np.einsum("fdj,fjk,fdk->fd", ha.conj(), psd, hb).real


def _road_cases(config: Config, roads, coherence, f):
    coh = coherence_model(config.road, coherence)
    out = []
    for r in roads:
        spec = road_spectrum(config.road, r.road_class)
        out.append(input_psd_matrix(spec, coh, r.speed_kmh / 3.6, f))
    return out


def road_metrics(bs: BatchSystem, f: np.ndarray, psds, metrics, band, *,
                 peak_band=PEAK_BAND) -> list[dict[str, np.ndarray]]:
    """Road metrics of every design of ``bs`` for each road input PSD matrix.

    Parameters
    ----------
    bs : BatchSystem
    f : ndarray, shape (nfreq,)
        Frequencies in Hz (e.g. :func:`log_grid`).
    psds : sequence of ndarray, each (nfreq, 2, 2)
        Road input PSD matrices (:func:`hiirs.road.input_psd_matrix`).
    metrics : sequence of str
        Names from :data:`hiirs.sweep.spec.ROAD_METRICS`.
    band : tuple of float
        RMS / power band in Hz.

    Returns
    -------
    list of dict
        Per road, metric name to ``(n_design,)`` array.
    """
    metrics = tuple(metrics)
    for m in metrics:
        if m not in ROAD_METRICS:
            raise ConfigError("metrics", m, f"one of {list(ROAD_METRICS)}")
    nd = bs.n_design
    nf = f.size
    s1 = 2j * np.pi * f
    s = np.broadcast_to(s1[:, None], (nf, nd))
    ss = s[..., None, None]
    sol = solve_network(bs.network, s)
    w = bs.displacement_map
    wb = np.broadcast_to(w, s.shape + w.shape[-2:])
    zw = np.linalg.solve(sol.port_admittance, wb)
    wt = np.swapaxes(w, -1, -2)
    b = (ss * ss * bs.mass + ss * bs.damping + bs.stiffness) + ss * (wt @ zw)
    forcing = np.broadcast_to(bs.road_stiffness + ss * bs.road_damping,
                              s.shape + bs.road_stiffness.shape[-2:])
    h = np.linalg.solve(b, forcing)  # (nf, nd, n, r)
    s2 = (s ** 2)[..., None]
    ib, ir = bs.dof_names.index(_BOUNCE), bs.dof_names.index(_ROLL)
    want = set(metrics)
    out_h: dict[str, np.ndarray] = {}
    if want & {"rms_bounce", "rms_bounce_wk", "bounce_peak_hz"}:
        out_h["bounce"] = h[:, :, ib, :] * s2
    if want & {"rms_roll", "rms_roll_we", "roll_peak_hz"}:
        out_h["roll"] = h[:, :, ir, :] * s2
    for side in ("left", "right"):
        if want & {f"travel_{side}", f"stroke_usage_{side}"}:
            out_h[f"travel_{side}"] = np.einsum("dn,fdnr->fdr", np.broadcast_to(
                bs.kinematics[side], (nd, bs.kinematics[side].shape[-1])), h)
    nr = len(bs.road_names)
    eye = np.eye(nr)
    tyres = []
    for j in range(nr):
        kcol, ccol = bs.road_stiffness[..., j], bs.road_damping[..., j]  # (nd|1, n)
        rows = np.flatnonzero(np.any((kcol != 0) | (ccol != 0), axis=0))
        if rows.size != 1:
            raise HiirsError(f"road input {bs.road_names[j]!r} acts on {rows.size} degrees of freedom")
        i = int(rows[0])
        kt = np.broadcast_to(kcol[:, i], (nd,))
        ct = np.broadcast_to(ccol[:, i], (nd,))
        tyres.append((j, i, kt, ct))
    need_tyre = want & {"tyre_load_left", "tyre_load_right", "road_power", "efficiency"}
    if need_tyre:
        for j, i, kt, ct in tyres:
            rel = eye[j][None, None, :] - h[:, :, i, :]
            out_h[f"tyre_{bs.road_names[j]}"] = (kt + s * ct)[..., None] * rel
    flows = None
    if want & {"power", "efficiency"}:
        if not bs.motors:
            raise ConfigError("metrics.names", "power", "a configuration with a motor-generator")
        p_port = ss * (zw @ h)
        p_nodes = sol.node_pressures(p_port)
        net = bs.network
        flows = []
        for k, el in bs.motors:
            br = net.branches[k]
            t = el.transfer(s)  # (nf, nd, 2, 2); Q_in = (P_out - T11 P_in) / T12
            p_i = p_nodes[:, :, net.node_index(br.inlet), :]
            p_o = p_nodes[:, :, net.node_index(br.outlet), :]
            flows.append((el, (p_o - t[..., 0, 0, None] * p_i) / t[..., 0, 1, None]))

    results = []
    for psd in psds:
        res: dict[str, np.ndarray] = {}
        dens = {name: np.maximum(_quad(hh, hh, psd), 0.0) for name, hh in out_h.items()}
        if "bounce" in dens:
            p = dens["bounce"]
            if "rms_bounce" in want:
                res["rms_bounce"] = band_rms(f, p, band)
            if "rms_bounce_wk" in want:
                res["rms_bounce_wk"] = band_rms(f, p * (weighting_magnitude(f, "Wk") ** 2)[:, None], band)
            if "bounce_peak_hz" in want:
                res["bounce_peak_hz"] = peak_frequency(f, p, peak_band)
        if "roll" in dens:
            p = dens["roll"]
            if "rms_roll" in want:
                res["rms_roll"] = band_rms(f, p, band)
            if "rms_roll_we" in want:
                res["rms_roll_we"] = band_rms(f, p * (weighting_magnitude(f, "We") ** 2)[:, None], band)
            if "roll_peak_hz" in want:
                res["roll_peak_hz"] = peak_frequency(f, p, peak_band)
        for side in ("left", "right"):
            if f"travel_{side}" in dens:
                rms = band_rms(f, dens[f"travel_{side}"], band)
                if f"travel_{side}" in want:
                    res[f"travel_{side}"] = rms
                if f"stroke_usage_{side}" in want:
                    res[f"stroke_usage_{side}"] = 3.0 * rms / (0.5 * np.broadcast_to(bs.strokes[side], (nd,)))
            if f"tyre_load_{side}" in want:
                res[f"tyre_load_{side}"] = band_rms(f, dens[f"tyre_{side}"], band)
        if want & {"road_power", "efficiency"}:
            total = np.zeros(nd)
            for j, i, kt, ct in tyres:
                road_vel = np.broadcast_to(s[..., None] * eye[j][None, None, :], (nf, nd, nr))
                total = total + _band_integral(f, _quad(road_vel, out_h[f"tyre_{bs.road_names[j]}"], psd), band)
            res["road_power"] = total
        if flows is not None:
            harvested = np.zeros(nd)
            for el, q in flows:
                q_psd = _quad(q, q, psd)
                gain = np.asarray(el.flow_to_speed * el.speed_to_current)
                i_psd = gain ** 2 * q_psd
                harvested = harvested + _band_integral(f, el.load_resistance * i_psd, band)
            res["power"] = harvested
            if "efficiency" in want:
                rp = res["road_power"]
                res["efficiency"] = np.where(rp > 0, harvested / np.where(rp > 0, rp, 1.0), 0.0)
        results.append({m: np.broadcast_to(np.asarray(res[m], dtype=float), (nd,)).copy()
                        for m in metrics})
    return results


def design_system(config: Config, keys, row) -> object:
    """The scalar :class:`~hiirs.system.CoupledSystem` of one design (via overrides)."""
    cfg = with_overrides(config, [f"{k}={float(v)!r}" for k, v in zip(keys, row)])
    return build_system(cfg)


def modal_metrics(config: Config, keys, values, metrics) -> dict[str, np.ndarray]:
    """Modal metrics of each design (a loop over designs), ``(n_design,)`` each.

    A mode that is not found (e.g. overdamped) gives NaN.
    """
    from hiirs.modal.analysis import modal_analysis

    values = np.asarray(values, dtype=float)
    out = {m: np.full(values.shape[0], np.nan) for m in metrics}
    for d, row in enumerate(values):
        res = modal_analysis(design_system(config, keys, row), real_interval=None)
        by_label = {}
        for mode in res.modes:
            by_label.setdefault(mode.label, mode)
        for m in metrics:
            label, _, what = m.partition("_")
            mode = by_label.get(label)
            if mode is not None:
                out[m][d] = mode.frequency_hz if what == "frequency_hz" else mode.damping_ratio
    return out


def evaluate_designs(config: Config, keys, values, metrics, roads: tuple[RoadCase, ...], *,
                     n_freq: int, band: tuple[float, float], coherence: str | None = None,
                     block_points: int = DEFAULT_BLOCK_POINTS) -> dict[str, np.ndarray]:
    """Every metric column of every design.

    Road metrics are computed in blocks of about ``block_points`` frequency × design
    points (memory stays bounded whatever the number of designs), each block a single
    array computation.

    Returns
    -------
    dict
        Column name to ``(n_design,)`` array; road metrics are named as in
        :meth:`hiirs.sweep.spec.SweepSpec.metric_columns`.
    """
    values = np.asarray(values, dtype=float)
    nd = values.shape[0]
    rm = [m for m in metrics if m in ROAD_METRICS]
    mm = [m for m in metrics if m in MODAL_METRICS]
    cols: dict[str, np.ndarray] = {}
    if rm:
        f = log_grid(band, n_freq)
        psds = _road_cases(config, roads, coherence, f)
        names = [[m if len(roads) == 1 else f"{m}@{r.label}" for m in rm] for r in roads]
        for row in names:
            for c in row:
                cols[c] = np.empty(nd)
        per = max(1, int(block_points) // f.size)
        bs = build_batch(config, keys, values)
        for start in range(0, nd, per):
            sl = slice(start, min(nd, start + per))
            sub = _sub_batch(bs, sl) if (sl.start, sl.stop) != (0, nd) else bs
            for r_res, row in zip(road_metrics(sub, f, psds, rm, band), names):
                for m, c in zip(rm, row):
                    cols[c][sl] = r_res[m]
    if mm:
        cols.update(modal_metrics(config, keys, values, mm))
    order = [c for m in metrics if m in ROAD_METRICS for c in
             ([m] if len(roads) == 1 else [f"{m}@{r.label}" for r in roads])] + mm
    return {c: cols[c] for c in order}

