"""The coupled system's linear model as a rational LTI system ``x' = A x + B u``, ``y = C x + D u``.

Built from the time-domain assembly with the linear laws (:func:`hiirs.system.assemble.assemble`
of a linear :class:`~hiirs.system.physical.PhysicalModel`): every line is the rational
π-section model of :mod:`hiirs.laws.line` (the model's ``line`` settings), every chamber
carries its oil compliance ``A · stroke/2 / β`` (``model.capacitances``), as in the
time-domain simulation. The frequency response :func:`hiirs.system.frequency_response` of
``build_system(cfg)`` has no chamber compliance: compare the export with
``model.frequency_response(s, chamber_compliance=True)``, the system with one
:class:`~hiirs.elements.Compliance` of that volume at every port.

* **States**: deviations from the operating point of the assembly's state (DOF
  displacements and velocities, node pressures, the laws' states). A quantity the dynamics
  conserve whatever the road does (the oil volume of a closed circuit: a zero eigenvalue
  the road cannot excite) is removed by eliminating one state per conserved quantity
  (listed in ``metadata["eliminated_states"]``; still seen in the outputs): the model is then
  stable.
* **Inputs**: the road elevation at each wheel, m; where a tyre has damping, also that
  road's rate ``road_rate[<wheel>]``, m/s (a tyre load then has a direct term in it).
* **Outputs**: the body accelerations of the roles the vehicle has (``heave_acc``,
  ``roll_acc``, ``pitch_acc``), ``travel[<strut>]``, ``tyre_load[<wheel>]``,
  ``pressure[<node>]`` (deviations) and ``motor_speed[<motor>]``.
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

from hiirs.errors import ModelError
from hiirs.export.model import Channel, LinearModel
from hiirs.laws.line import LineModel
from hiirs.laws.motor import MotorLaw
from hiirs.config import Config, build_model
from hiirs.system.assemble import Assembly
from hiirs.system.physical import PhysicalModel

__all__ = ["Channel", "LinearModel", "linear_statespace", "statespace_from_config"]

#: a left null vector of the scaled ``A`` below this fraction of its largest singular value is a conserved quantity
NULL_TOLERANCE = 1e-10
_ROT = ("roll", "pitch")


def _state_channels(asm: Assembly) -> list[Channel]:
    mech = asm.system.mechanics
    rot = {mech.dof_names[i] for r in _ROT for i in mech.role_indices(r)}
    out = [Channel(f"y[{d}]", "rad" if d in rot else "m", "DOF displacement") for d in mech.dof_names]
    out += [Channel(f"v[{d}]", "rad/s" if d in rot else "m/s", "DOF velocity") for d in mech.dof_names]
    out += [Channel(f"pressure[{n}]", "Pa", "node pressure") for n in asm.system.network.all_nodes]
    for sl in asm.slots:
        out += _law_states(sl, asm.options.line)
    return out


def _law_states(slot, line: LineModel) -> list[Channel]:
    """Names and units of one law's states, from what the law stores."""
    law, n = slot.law, slot.law.n_states
    kind = getattr(law, "storage_category", "")
    if kind == "lines":
        seg = line.segments
        per = (n - (seg - 1)) // seg
        out = []
        for j in range(seg):
            out.append(Channel(f"{slot.name}.q{j + 1}", "m^3/s", "line section flow"))
            out += [Channel(f"{slot.name}.q{j + 1}.i{k + 1}", "m^3/s", "line friction-term flow")
                    for k in range(per - 1)]
        return out + [Channel(f"{slot.name}.p{j + 1}", "Pa", "line internal pressure") for j in range(seg - 1)]
    if kind == "gas" and n == 1:
        return [Channel(f"{slot.name}.gas_volume", "m^3", "accumulator gas volume")]
    if isinstance(law, MotorLaw) and n == 1:
        return [Channel(f"{slot.name}.speed", "rad/s", "motor shaft speed")]
    return [Channel(f"{slot.name}.x{k + 1}", "1", "law state") for k in range(n)]


def _input_channels(mech) -> tuple[list[Channel], list[int]]:
    """The road elevations, then the rates of the roads whose tyre has damping (their columns of ``u = [ξ, ξ̇]``)."""
    r = len(mech.road_names)
    chans = [Channel(f"road[{w}]", "m", "road elevation under the wheel") for w in mech.road_names]
    cols = list(range(r))
    for j, w in enumerate(mech.road_names):
        if np.any(np.asarray(mech.road_damping)[:, j] != 0):
            chans.append(Channel(f"road_rate[{w}]", "m/s", "rate of the road elevation (tyre damping)"))
            cols.append(r + j)
    return chans, cols


def _output_rows(asm: Assembly, a: np.ndarray, b: np.ndarray) -> tuple[list[Channel], np.ndarray, np.ndarray]:
    """Every output as a row of ``C`` and ``D`` on the assembly's state and ``u = [ξ, ξ̇]``."""
    mech, net = asm.system.mechanics, asm.system.network
    n, nz, r = mech.n_dof, a.shape[0], len(mech.road_names)
    chans, c_rows, d_rows = [], [], []

    def add(ch: Channel, c_row, d_row=None) -> None:
        chans.append(ch)
        c_rows.append(c_row)
        d_rows.append(np.zeros(2 * r) if d_row is None else d_row)

    for role in ("heave", "roll", "pitch"):
        if mech.has_role(role):
            k = mech.role_index(role)
            add(Channel(f"{role}_acc", "rad/s^2" if role in _ROT else "m/s^2", f"body {role} acceleration"),
                a[n + k], b[n + k])
    for cyl in mech.cylinders:
        add(Channel(f"travel[{cyl.name}]", "m", "suspension travel (compression positive)"),
            np.concatenate([cyl.kinematics, np.zeros(nz - n)]))
    for j, w in enumerate(mech.road_names):
        dof, kt, ct = mech.tyre(w)
        row, drow = np.zeros(nz), np.zeros(2 * r)
        row[dof], row[n + dof] = -kt, -ct
        drow[j], drow[r + j] = kt, ct
        add(Channel(f"tyre_load[{w}]", "N", "dynamic tyre load"), row, drow)
    ps = asm.pressure_slice
    for k, node in enumerate(net.all_nodes):
        add(Channel(f"pressure[{node}]", "Pa", "node pressure (deviation)"), np.eye(nz)[ps.start + k])
    for sl in asm.slots:
        if isinstance(sl.law, MotorLaw):
            row = np.zeros(nz)
            if sl.law.n_states:
                row[sl.states.start] = 1.0
            else:
                row[ps.start + sl.nodes] = sl.law.speed_per_pressure * np.array([1.0, -1.0])
            add(Channel(f"motor_speed[{sl.name}]", "rad/s", "motor shaft speed"), row)
    return chans, np.array(c_rows), np.array(d_rows)


def _conserved(a: np.ndarray, b: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """``(k, n)`` conserved quantities ``l`` (``lᵀ A = 0``) as rows, in the scaled state; ModelError
    if the road drives one (a pure integrator of the input)."""
    a_s = a * scale[None, :] / scale[:, None]
    b_s = b / scale[:, None]
    u, sv, _ = np.linalg.svd(a_s)
    null = u[:, sv < NULL_TOLERANCE * sv[0]].T
    if null.size and np.abs(null @ b_s).max() > 1e-8 * np.abs(b_s).max():
        raise ModelError("the linear model has a neutral mode the road drives (an integrator); "
                         "it cannot be exported as a stable model")
    return null


def _eliminate(a, b, c, scale, names, first: int = 0):
    """Remove one state per conserved quantity (from ``first`` on where it can); returns the matrices
    on the kept states, the kept indices and the names of the removed ones."""
    ell = _conserved(a, b, scale)
    n = a.shape[0]
    if not ell.size:
        return a, b, c, np.arange(n), []
    k = ell.shape[0]
    # eliminate hydraulic states (pressures, volumes) where they span the conserved quantities
    _, r, piv = linalg.qr(ell[:, first:], pivoting=True)
    if abs(r[k - 1, k - 1]) > 1e-6 * abs(r[0, 0]):
        gone = np.sort(piv[:k] + first)
    else:
        _, _, piv = linalg.qr(ell, pivoting=True)
        gone = np.sort(piv[:k])
    keep = np.setdiff1d(np.arange(n), gone)
    # scaled: ℓ_P ẑ_P + ℓ_R ẑ_R = 0  ->  z_P = S_P (−ℓ_P⁻¹ ℓ_R) S_R⁻¹ z_R
    m = -np.linalg.solve(ell[:, gone], ell[:, keep])
    m = scale[gone][:, None] * m / scale[keep][None, :]
    a_r = a[np.ix_(keep, keep)] + a[np.ix_(keep, gone)] @ m
    c_r = c[:, keep] + c[:, gone] @ m
    return a_r, b[keep], c_r, keep, [names[i] for i in gone]


def linear_statespace(model: PhysicalModel) -> LinearModel:
    """The linear model of a physical model's linear laws (see the module docstring).

    Parameters
    ----------
    model : PhysicalModel
        One design with a network; its linear laws are taken (``model.linearised()``), with
        its chambers' compliance and its line settings.

    Returns
    -------
    LinearModel
    """
    model = model.linearised()
    system, line, chamber_capacitance = model.system, model.line, model.capacitances
    asm = model.assembly()
    a = asm.a.toarray()
    states = _state_channels(asm)
    inputs, cols = _input_channels(system.mechanics)
    outputs, c, d = _output_rows(asm, a, asm.b)
    b, d = asm.b[:, cols], d[:, cols]
    a, b, c, keep, gone = _eliminate(a, b, c, np.asarray(asm.scale, dtype=np.float64), [s.name for s in states],
                                     2 * system.mechanics.n_dof)
    ev = np.linalg.eigvals(a)
    meta = {"form": "x' = A x + B u, y = C x + D u; states are deviations from the operating point",
            "laws": "linear (each element linearised at its operating point)",
            "line_model": {"segments": line.segments, "exact_poles": line.exact_poles,
                           "tail_poles": line.tail_poles, "fit_band_hz": list(line.fit_band)},
            "chamber_compliance": {p: float(v) for p, v in chamber_capacitance.items()},
            "road_rates": "inputs" if len(inputs) > len(system.mechanics.road_names) else "none (no tyre damping)",
            "eliminated_states": gone, "max_real_eigenvalue": float(ev.real.max()),
            "stable": bool(ev.real.max() < 0), "order": int(a.shape[0])}
    return LinearModel(a, b, c, d, tuple(inputs), tuple(outputs), tuple(states[i] for i in keep), meta)


def statespace_from_config(cfg: Config, line: LineModel | None = None) -> LinearModel:
    """The linear model of a configuration's HIIRS car, chamber compliances from its strokes and fluid.

    Parameters
    ----------
    cfg : Config
    line : LineModel, optional
        Settings of the rational line model.

    Returns
    -------
    LinearModel
    """
    return linear_statespace(build_model(cfg, linear=True, line=line))
