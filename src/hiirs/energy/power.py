"""Mean powers of the vehicle under random road input (paper section 4, Eq. 56).

Conventions (as :mod:`hiirs.spectra`): one-sided PSDs per Hz, cross-spectra
``S_ab = lim (2/T) E[conj(A) B]``. For two outputs ``a = H_a ξ`` and ``b = H_b ξ`` of the
road displacements ``ξ`` with input PSD matrix ``S`` the mean of their product is

``E[a b] = ∫ Re(conj(H_a) S H_bᵀ) df``,

and every mean power below is such an integral of a *power density* (W/Hz):

* ``road_input``: power the road puts into each tyre, ``E[ξ̇ F_t]`` with the tyre force
  ``F_t = k_t (ξ − y_w) + c_t (ξ̇ − ẏ_w)``;
* ``tyre_damping``: ``c_t E[(ξ̇ − ẏ_w)²]`` (zero for ``c_t = 0``);
* ``suspension_damping``: ``E[ẏᵀ C_s ẏ]``, ``C_s`` the damping matrix less the tyre dampers
  (the passive dampers of a traditional suspension);
* ``hydraulic_input``: power the cylinders put into each port, ``E[P Q]``;
* ``branch``: power absorbed by every series element, ``E[P_in Q_in − P_out Q_out]``
  (for a resistance ``E[ΔP Q]``, for a pipeline the two-port power, for a motor the
  absorbed hydraulic power including the ``(1 − η_v)`` drain flow);
* ``shunt``: power drawn by every shunt, ``E[P Q]`` (for an accumulator the power
  dissipated in its valve: the gas stores nothing on average);
* ``harvested``: ``R_e E[I²]``; ``internal``: ``R_in E[I²]``; ``motor_loss``: the motor's
  absorbed hydraulic power less both (volumetric and mechanical losses).

Tellegen's theorem makes the balance exact at every frequency:
``Σ road_input = Σ tyre_damping + suspension_damping + Σ hydraulic_input`` and
``Σ hydraulic_input = Σ branch + Σ shunt``.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from hiirs.elements.accumulator import Accumulator, Compliance
from hiirs.elements.motor import MotorGenerator
from hiirs.elements.pipeline import Pipeline
from hiirs.elements.resistance import Resistance
from hiirs.errors import ConfigError, ModelError
from hiirs.mechanics.model import MechanicalModel
from hiirs.system.coupled import CoupledSystem
from hiirs.system.response import FrequencyResponse, frequency_response

__all__ = [
    "DEFAULT_BAND",
    "PowerSpectra",
    "PowerResult",
    "cross_density",
    "tyre_stations",
    "power_spectra",
    "mean_power",
    "road_mean_power",
    "log_grid",
]

#: Default frequency band in Hz (the paper's range of validity, section 3.2.2).
DEFAULT_BAND = (0.5, 50.0)


def _readonly(a) -> np.ndarray:
    a = np.array(a, copy=True)
    a.setflags(write=False)
    return a


def cross_density(ha: np.ndarray, hb: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """Density of the mean product ``E[a b]``: ``Re Σ_jk conj(H_a,j) S_jk H_b,k``.

    Parameters
    ----------
    ha, hb : numpy.ndarray
        Transfer functions of shape ``(nfreq, ..., n_in)`` (broadcastable to each other).
    psd : numpy.ndarray
        One-sided input PSD matrix, ``(nfreq, n_in, n_in)``.

    Returns
    -------
    numpy.ndarray
        Real, shape of the broadcast ``ha``/``hb`` without the last axis, in
        (unit_a · unit_b)/Hz.
    """
    ha = np.asarray(ha, dtype=np.complex128)
    hb = np.asarray(hb, dtype=np.complex128)
    s = np.asarray(psd, dtype=np.complex128)
    if s.ndim != 3 or s.shape[1] != s.shape[2] or s.shape[1] != ha.shape[-1]:
        raise ModelError(f"psd of shape {s.shape} does not match transfer functions {ha.shape}")
    extra = max(ha.ndim, hb.ndim) - 2
    sb = s.reshape((s.shape[0],) + (1,) * extra + s.shape[1:])
    sh = np.einsum("...j,...jk->...k", ha.conj(), sb)
    return np.einsum("...k,...k->...", sh, hb).real


@dataclass(frozen=True)
class _Tyre:
    road: int
    dof: int
    stiffness: float
    damping: float


def tyre_stations(mech: MechanicalModel) -> tuple[tuple[int, int, float, float], ...]:
    """The tyre behind every road input: ``(road index, dof index, k_t, c_t)``.

    Each road input must act on one degree of freedom only (the wheel), through the
    tyre spring ``K_r[d, j] = k_t`` and damper ``C_r[d, j] = c_t``; the same ``k_t`` and
    ``c_t`` are part of ``K[d, d]`` and ``C[d, d]``.

    Parameters
    ----------
    mech : MechanicalModel
        Model whose road coupling matrices ``K_r``, ``C_r`` (shape ``(n, r)``) are read.

    Returns
    -------
    tuple of tuple
        One ``(road index, dof index, k_t in N/m, c_t in N·s/m)`` per road input, in the
        order of ``mech.road_names``.

    Raises
    ------
    ModelError
        If a road input acts on several degrees of freedom.
    """
    out = []
    for j in range(len(mech.road_names)):
        nz = np.flatnonzero((mech.road_stiffness[:, j] != 0) | (mech.road_damping[:, j] != 0))
        if nz.size != 1:
            raise ModelError(f"road input {mech.road_names[j]!r} acts on {nz.size} degrees of "
                             "freedom; the power balance needs one tyre per road input")
        d = int(nz[0])
        out.append((j, d, float(mech.road_stiffness[d, j]), float(mech.road_damping[d, j])))
    return tuple(out)


def _category(branch_element, inlet: str, outlet: str, ports: tuple[str, ...]) -> str:
    if isinstance(branch_element, Pipeline):
        return "pipelines"
    if isinstance(branch_element, Resistance):
        return "leakage" if (inlet in ports and outlet in ports) else "valves"
    if isinstance(branch_element, MotorGenerator):
        return "motor_hydraulic"
    return "other_branches"


def _shunt_category(element) -> str:
    if isinstance(element, Accumulator):
        return "accumulator_valves"
    if isinstance(element, Compliance):
        return "compliances"
    return "other_shunts"


@dataclass(frozen=True, eq=False)
class PowerSpectra:
    """Power densities in W/Hz at every frequency (see the module docstring).

    Attributes
    ----------
    f : numpy.ndarray
        Frequencies in Hz, ``(nfreq,)``.
    road_input, tyre_damping : numpy.ndarray
        ``(nfreq, n_road)``.
    suspension_damping : numpy.ndarray
        ``(nfreq,)``.
    hydraulic_input : numpy.ndarray
        ``(nfreq, n_port)``.
    branch : numpy.ndarray
        ``(nfreq, n_branch)`` absorbed by each series element.
    shunt : numpy.ndarray
        ``(nfreq, n_shunt)``.
    harvested, internal, motor_loss : numpy.ndarray
        ``(nfreq, n_motor)``: ``R_e I²``, ``R_in I²``, remainder of the motor's absorbed power.
    current_psd, flow_psd : numpy.ndarray
        ``(nfreq, n_motor)`` one-sided PSDs of I (A²/Hz) and Q_M ((m³/s)²/Hz).
    road_names, port_names, branch_names, shunt_names, motor_names : tuple of str
    branch_categories, shunt_categories : tuple of str
        ``"pipelines"``, ``"valves"``, ``"leakage"`` (a resistance between two ports),
        ``"motor_hydraulic"``; ``"accumulator_valves"``, ``"compliances"``.
    """

    f: np.ndarray
    road_input: np.ndarray
    tyre_damping: np.ndarray
    suspension_damping: np.ndarray
    hydraulic_input: np.ndarray
    branch: np.ndarray
    shunt: np.ndarray
    harvested: np.ndarray
    internal: np.ndarray
    motor_loss: np.ndarray
    current_psd: np.ndarray
    flow_psd: np.ndarray
    road_names: tuple[str, ...]
    port_names: tuple[str, ...]
    branch_names: tuple[str, ...]
    shunt_names: tuple[str, ...]
    motor_names: tuple[str, ...]
    branch_categories: tuple[str, ...]
    shunt_categories: tuple[str, ...]

    def dissipated(self) -> np.ndarray:
        """Total density dissipated anywhere (electrical load included), ``(nfreq,)``.

        ``Σ tyre_damping + suspension_damping + Σ branch + Σ shunt``; equals
        ``Σ road_input`` at every frequency.
        """
        return (self.tyre_damping.sum(axis=1) + self.suspension_damping
                + self.branch.sum(axis=1) + self.shunt.sum(axis=1))


def power_spectra(system: CoupledSystem, f: np.ndarray, psd: np.ndarray,
                  response: FrequencyResponse | None = None) -> PowerSpectra:
    """Power densities of every element for a road input PSD matrix.

    Parameters
    ----------
    system : CoupledSystem
        With or without a hydraulic network.
    f : array_like
        Frequencies in Hz, shape ``(nfreq,)``, > 0.
    psd : array_like
        One-sided road displacement PSD matrix per Hz, ``(nfreq, n_road, n_road)`` in m²/Hz
        (e.g. :func:`hiirs.road.input_psd_matrix`).
    response : FrequencyResponse, optional
        ``frequency_response(system, 2πi f)`` if already computed.

    Returns
    -------
    PowerSpectra
    """
    f = np.asarray(f, dtype=float)
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise ConfigError("f", f, "a 1-D array of finite frequencies > 0 in Hz")
    psd = np.asarray(psd, dtype=np.complex128)
    mech = system.mechanics
    nr = len(mech.road_names)
    if psd.shape != (f.size, nr, nr):
        raise ModelError(f"psd: shape {psd.shape}, expected {(f.size, nr, nr)}")
    s = 2j * np.pi * f
    resp = response if response is not None else frequency_response(system, s)
    if resp.s.shape != s.shape or not np.allclose(resp.s, s, rtol=1e-12, atol=0):
        raise ModelError("response was computed at other frequencies than f")
    hy = resp.displacement  # (nfreq, n, r)
    hv = s[:, None, None] * hy
    eye = np.eye(nr)[None, :, :]
    # tyres
    tyres = tyre_stations(mech)
    c_s = np.array(mech.damping, dtype=float)
    road_in = np.zeros((f.size, nr))
    tyre_d = np.zeros((f.size, nr))
    for j, d, kt, ct in tyres:
        rel = eye[:, j, :] - hy[:, d, :]  # ξ_j − y_w, (nfreq, r)
        force = (kt + ct * s[:, None]) * rel
        road_vel = s[:, None] * eye[:, j, :]
        road_in[:, j] = cross_density(road_vel, force, psd)
        tyre_d[:, j] = ct * cross_density(s[:, None] * rel, s[:, None] * rel, psd)
        c_s[d, d] -= ct
    c_s = 0.5 * (c_s + c_s.T)
    cv = np.einsum("ab,fbr->far", c_s, hv)
    susp = cross_density(hv, cv, psd).sum(axis=1)
    net = system.network
    if net is None:
        z = np.zeros((f.size, 0))
        return PowerSpectra(*(_readonly(a) for a in (f, road_in, tyre_d, susp, z, z, z, z, z, z,
                                                     z, z)),
                            mech.road_names, (), (), (), (), (), ())
    w = system.displacement_map
    q_port = s[:, None, None] * np.einsum("pn,fnr->fpr", w, hy)
    npt = len(net.ports)
    p_nodes = resp.node_pressure
    hyd_in = cross_density(p_nodes[:, :npt, :], q_port, psd)
    i_in = [net.node_index(b.inlet) for b in net.branches]
    i_out = [net.node_index(b.outlet) for b in net.branches]
    br = (cross_density(p_nodes[:, i_in, :], resp.branch_inlet_flow, psd)
          - cross_density(p_nodes[:, i_out, :], resp.branch_outlet_flow, psd))
    i_sh = [net.node_index(sh.node) for sh in net.shunts]
    sh = cross_density(p_nodes[:, i_sh, :], resp.shunt_flow, psd)
    motors = [(k, b) for k, b in enumerate(net.branches) if isinstance(b.element, MotorGenerator)]
    nm = len(motors)
    harv = np.zeros((f.size, nm))
    inter = np.zeros((f.size, nm))
    loss = np.zeros((f.size, nm))
    i_psd = np.zeros((f.size, nm))
    q_psd = np.zeros((f.size, nm))
    for m, (k, b) in enumerate(motors):
        el: MotorGenerator = b.element
        q = resp.branch_inlet_flow[:, k, :]
        q_psd[:, m] = cross_density(q, q, psd)
        gain = el.flow_to_speed * el.speed_to_current
        i_psd[:, m] = gain ** 2 * q_psd[:, m]
        harv[:, m] = el.load_resistance * i_psd[:, m]
        inter[:, m] = el.internal_resistance * i_psd[:, m]
        loss[:, m] = br[:, k] - harv[:, m] - inter[:, m]
    bcat = tuple(_category(b.element, b.inlet, b.outlet, net.ports) for b in net.branches)
    scat = tuple(_shunt_category(x.element) for x in net.shunts)
    return PowerSpectra(
        *(_readonly(a) for a in (f, road_in, tyre_d, susp, hyd_in, br, sh, harv, inter, loss,
                                 i_psd, q_psd)),
        mech.road_names, tuple(net.ports), tuple(b.name for b in net.branches),
        tuple(x.name for x in net.shunts), tuple(b.name for _, b in motors), bcat, scat)


def _check_band(band) -> tuple[float, float]:
    try:
        lo, hi = float(band[0]), float(band[1])
    except (TypeError, IndexError, ValueError):
        raise ConfigError("band", band, "a pair (f_lo, f_hi) in Hz with 0 < f_lo < f_hi") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise ConfigError("band", band, "a pair (f_lo, f_hi) in Hz with 0 < f_lo < f_hi")
    return lo, hi


def _band_integral(f: np.ndarray, y: np.ndarray, band: tuple[float, float]) -> np.ndarray:
    """Trapezoidal integral over ``band`` of ``y`` (nfreq, ...), edges interpolated."""
    lo, hi = band
    if lo < f[0] * (1 - 1e-12) or hi > f[-1] * (1 + 1e-12):
        raise ModelError(f"band {band!r} is not inside the frequency grid [{f[0]}, {f[-1]}]")
    inner = (f > lo) & (f < hi)
    y2 = y.reshape(f.size, -1)
    lo_v = np.array([np.interp(lo, f, y2[:, k]) for k in range(y2.shape[1])])
    hi_v = np.array([np.interp(hi, f, y2[:, k]) for k in range(y2.shape[1])])
    fb = np.concatenate(([lo], f[inner], [hi]))
    yb = np.concatenate((lo_v[None], y2[inner], hi_v[None]), axis=0)
    return np.trapezoid(yb, fb, axis=0).reshape(y.shape[1:])


@dataclass(frozen=True, eq=False)
class PowerResult:
    """Mean powers in W over a frequency band.

    Attributes
    ----------
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz.
    harvested : numpy.ndarray
        ``R_e E[I²]`` per motor, ``(n_motor,)``.
    internal : numpy.ndarray
        ``R_in E[I²]`` per motor.
    motor_loss : numpy.ndarray
        Hydraulic power absorbed by each motor less ``(R_e + R_in) E[I²]``.
    road_input : numpy.ndarray
        Power from the road through each tyre, ``(n_road,)``.
    tyre_damping : numpy.ndarray
        ``(n_road,)``.
    suspension_damping : float
    hydraulic_input : numpy.ndarray
        Per port, ``(n_port,)``.
    branch : dict
        Power absorbed by every series element, by branch name.
    shunt : dict
        Power drawn by every shunt, by shunt name.
    categories : dict
        Dissipation summed by kind: ``"pipelines"``, ``"valves"``, ``"leakage"``,
        ``"accumulator_valves"``, ``"compliances"``, ``"motor_losses"``,
        ``"internal_resistance"``, ``"load_resistance"``, ``"tyre_damping"``,
        ``"suspension_damping"``.
    motor_names : tuple of str
    """

    band: tuple[float, float]
    harvested: np.ndarray
    internal: np.ndarray
    motor_loss: np.ndarray
    road_input: np.ndarray
    tyre_damping: np.ndarray
    suspension_damping: float
    hydraulic_input: np.ndarray
    branch: dict
    shunt: dict
    categories: dict
    motor_names: tuple[str, ...]

    @property
    def total_harvested(self) -> float:
        """Electrical power in every load resistance, W."""
        return float(np.sum(self.harvested))

    @property
    def total_input(self) -> float:
        """Power taken from the vehicle vibration (put in by the road), W."""
        return float(np.sum(self.road_input))

    @property
    def total_dissipated(self) -> float:
        """Sum of every entry of :attr:`categories`, W (equals :attr:`total_input`)."""
        return float(sum(self.categories.values()))

    @property
    def efficiency(self) -> float:
        """Harvesting efficiency: load power over road input power (dimensionless)."""
        return self.total_harvested / self.total_input if self.total_input > 0 else 0.0

    @property
    def hydraulic_efficiency(self) -> float:
        """Load power over the power the cylinders put into the circuit."""
        tot = float(np.sum(self.hydraulic_input))
        return self.total_harvested / tot if tot > 0 else 0.0

    def to_dict(self) -> dict:
        """Plain JSON-serialisable dictionary (floats and lists)."""
        return {
            "band_hz": list(self.band),
            "motors": list(self.motor_names),
            "harvested_w": [float(x) for x in self.harvested],
            "total_harvested_w": self.total_harvested,
            "internal_resistance_w": [float(x) for x in self.internal],
            "motor_loss_w": [float(x) for x in self.motor_loss],
            "road_input_w": [float(x) for x in self.road_input],
            "total_input_w": self.total_input,
            "tyre_damping_w": [float(x) for x in self.tyre_damping],
            "suspension_damping_w": float(self.suspension_damping),
            "hydraulic_input_w": [float(x) for x in self.hydraulic_input],
            "branch_w": {k: float(v) for k, v in self.branch.items()},
            "shunt_w": {k: float(v) for k, v in self.shunt.items()},
            "categories_w": {k: float(v) for k, v in self.categories.items()},
            "total_dissipated_w": self.total_dissipated,
            "efficiency": self.efficiency,
            "hydraulic_efficiency": self.hydraulic_efficiency,
        }


def mean_power(spectra: PowerSpectra, band: tuple[float, float] = DEFAULT_BAND) -> PowerResult:
    """Integrate power densities over a band (trapezoidal rule, edges interpolated).

    Parameters
    ----------
    spectra : PowerSpectra
        Densities on a grid covering ``band``.
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz; default 0.5–50 Hz.

    Returns
    -------
    PowerResult
    """
    band = _check_band(band)
    sp = spectra

    def integ(a):
        return _band_integral(sp.f, np.asarray(a), band)

    harvested, internal, loss = integ(sp.harvested), integ(sp.internal), integ(sp.motor_loss)
    branch = integ(sp.branch)
    shunt = integ(sp.shunt)
    cats: dict[str, float] = {"tyre_damping": float(integ(sp.tyre_damping).sum()),
                              "suspension_damping": float(integ(sp.suspension_damping))}
    for name in ("pipelines", "valves", "leakage", "other_branches"):
        v = sum(float(branch[k]) for k, c in enumerate(sp.branch_categories) if c == name)
        if v or name in ("pipelines", "valves", "leakage"):
            cats[name] = v
    for name in ("accumulator_valves", "compliances", "other_shunts"):
        v = sum(float(shunt[k]) for k, c in enumerate(sp.shunt_categories) if c == name)
        if v or name == "accumulator_valves":
            cats[name] = v
    cats["motor_losses"] = float(loss.sum())
    cats["internal_resistance"] = float(internal.sum())
    cats["load_resistance"] = float(harvested.sum())
    return PowerResult(
        band=band, harvested=_readonly(harvested), internal=_readonly(internal),
        motor_loss=_readonly(loss), road_input=_readonly(integ(sp.road_input)),
        tyre_damping=_readonly(integ(sp.tyre_damping)),
        suspension_damping=float(integ(sp.suspension_damping)),
        hydraulic_input=_readonly(integ(sp.hydraulic_input)),
        branch=MappingProxyType({n: float(v) for n, v in zip(sp.branch_names, branch)}),
        shunt=MappingProxyType({n: float(v) for n, v in zip(sp.shunt_names, shunt)}),
        categories=MappingProxyType(dict(cats)), motor_names=sp.motor_names)


def log_grid(band: tuple[float, float], n_freq: int) -> np.ndarray:
    """``n_freq`` log-spaced frequencies in Hz spanning ``band`` exactly, ``(n_freq,)``.

    Parameters
    ----------
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz, ``0 < f_lo < f_hi``.
    n_freq : int
        Number of points (an integer >= 2).

    Returns
    -------
    numpy.ndarray, shape (n_freq,)
        Geometric grid whose first and last entries are exactly ``f_lo`` and ``f_hi``.

    Raises
    ------
    ConfigError
        For an invalid band or ``n_freq``.
    """
    lo, hi = _check_band(band)
    if int(n_freq) != n_freq or n_freq < 2:
        raise ConfigError("n_freq", n_freq, "an integer >= 2")
    f = np.geomspace(lo, hi, int(n_freq))
    f[0], f[-1] = lo, hi
    return f


def road_mean_power(system: CoupledSystem, spectrum, coherence, speed: float, *,
                    band: tuple[float, float] = DEFAULT_BAND, n_freq: int = 4000) -> PowerResult:
    """Mean powers for a road spectrum, a left/right coherence model and a speed.

    Parameters
    ----------
    system : CoupledSystem
    spectrum : hiirs.road.RoadSpectrum
    coherence : hiirs.road coherence model (``.coherence(n)``)
    speed : float
        Vehicle speed in m/s.
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz; default 0.5–50 Hz.
    n_freq : int
        Number of log-spaced frequencies (trapezoidal rule on them).

    Returns
    -------
    PowerResult
    """
    from hiirs.road import input_psd_matrix

    f = log_grid(band, n_freq)
    return mean_power(power_spectra(system, f, input_psd_matrix(spectrum, coherence, speed, f)),
                      band)
