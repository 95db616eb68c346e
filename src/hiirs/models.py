"""Canonical model builders, shared by the tests, the docs, the examples and the benchmarks.

Every example system of hiirs is built here, once; the paper's car comes from the
``paper`` preset and nowhere else.

``paper_system()``
    The paper's half car with its HIIRS circuit (the preset, optionally with overrides)::

        body (y_b, theta) ── left strut ──┐      ┌── right strut
                                           cylinders 1|2      3|4
              chamber 1 ─ line ─ valve ─ line ─ HA ─ line ─ motor ─ line ─ LA ─ line ─ valve ─ line ─ chamber 4
              chamber 3 ─ (the same) ─ chamber 2

``paper_traditional()``
    The same car on conventional springs and dampers (paper Table 6).

``quarter_car(...)``
    Body heave on one strut, optionally with one chamber feeding an accumulator::

        m_b
         │ k, c  (+ chamber of area A ── valve R ── gas C)
        m_w
         │ k_t, c_t
        road

    The accumulator acts as a spring ``A²/C`` in parallel with a damper ``A² R``: the
    closed form the tests compare with.

``three_strut_vehicle()``
    Not a real car: a body with heave, roll and pitch on three struts (one front centre,
    two rear), the rear cylinders cross-connected through lines and an accumulator. A
    test of generality: nothing in hiirs may assume two or four wheels.
"""

from __future__ import annotations

from collections.abc import Sequence

from hiirs.elements import Accumulator, Fluid, Leakage, Pipeline, Resistance
from hiirs.mechanics import RigidBody, Strut, Vehicle, vehicle_model
from hiirs.network import Branch, Network, Shunt, chain
from hiirs.system import Chamber, CoupledSystem

__all__ = ["paper_system", "paper_traditional", "quarter_car", "three_strut_vehicle",
           "QUARTER_CAR", "THREE_STRUT"]

#: Parameters of :func:`quarter_car` (SI): a passenger-car corner.
QUARTER_CAR = {"body_mass": 400.0, "wheel_mass": 45.0, "spring_stiffness": 25e3, "damper": 1500.0,
               "tyre_stiffness": 200e3, "tyre_damping": 100.0}


def paper_system(overrides: Sequence[str] = ()) -> CoupledSystem:
    """The paper's HIIRS half car, from the ``paper`` preset.

    Parameters
    ----------
    overrides : sequence of str
        ``dotted.key=value`` assignments applied to the preset (``()`` for none).

    Returns
    -------
    CoupledSystem
    """
    from hiirs.config import build_system, load_config

    return build_system(load_config(None, overrides))


def paper_traditional(overrides: Sequence[str] = ()) -> CoupledSystem:
    """The paper's car on its conventional springs and dampers (Table 6), from the preset.

    Parameters
    ----------
    overrides : sequence of str
        ``dotted.key=value`` assignments applied to the preset (``()`` for none).

    Returns
    -------
    CoupledSystem
        Without a network.
    """
    from hiirs.config import build_traditional, load_config

    return build_traditional(load_config(None, overrides))


def quarter_car(*, body_mass: float, wheel_mass: float, spring_stiffness: float, damper: float,
                tyre_stiffness: float, tyre_damping: float,
                accumulator: Accumulator | None, chamber_area: float) -> CoupledSystem:
    """A quarter car (body heave on one strut), optionally with a hydraulic chamber.

    Parameters
    ----------
    body_mass, wheel_mass : float
        kg.
    spring_stiffness, damper : float
        Strut spring (N/m) and passive damper (N·s/m).
    tyre_stiffness, tyre_damping : float
        N/m and N·s/m.
    accumulator : Accumulator or None
        Gas accumulator on the strut's single chamber; None for a purely mechanical car.
    chamber_area : float
        Piston area of the chamber in m² (ignored without an accumulator).

    Returns
    -------
    CoupledSystem
        DOFs ``("z_w", "z_b")``, road input and strut ``"corner"``.
    """
    body = RigidBody(body_mass, (("heave", "z_b"),), 0.0, 0.0)
    strut = Strut("corner", "z_w", 0.0, 0.0, wheel_mass, spring_stiffness, damper, tyre_stiffness,
                  tyre_damping)
    mech = vehicle_model(Vehicle(body, (strut,), ()))
    if accumulator is None:
        return CoupledSystem(mech, None, ())
    net = Network(("corner_upper",), (), (), (Shunt("gas", accumulator, "corner_upper"),))
    return CoupledSystem(mech, net, (Chamber("corner_upper", "corner", chamber_area, 1),))


#: Geometry and parameters of :func:`three_strut_vehicle` (SI).
THREE_STRUT = {"mass": 900.0, "roll_inertia": 300.0, "pitch_inertia": 1100.0,
               "struts": (("front", 1.1, 0.0), ("rear_left", -1.2, 0.75), ("rear_right", -1.2, -0.75))}


def three_strut_vehicle() -> CoupledSystem:
    """A body with heave, roll and pitch on three struts, rear cylinders cross-connected.

    Returns
    -------
    CoupledSystem
        DOFs ``w_front, w_rear_left, w_rear_right, z, roll, pitch``; road inputs and
        cylinders named after the struts; chambers ``<strut>_upper`` / ``<strut>_lower``
        (areas 20 and 16 cm²); the front chambers joined by a damping valve, an
        accumulator on the front lower chamber, each
        rear upper chamber joined to the opposite rear lower chamber by a line with an
        accumulator tee (anti-roll), piston leakage in every cylinder.
    """
    p = THREE_STRUT
    body = RigidBody(p["mass"], (("heave", "z"), ("roll", "roll"), ("pitch", "pitch")),
                     p["roll_inertia"], p["pitch_inertia"])
    struts = tuple(Strut(name, f"w_{name}", x, y, 40.0, 20e3, 0.0, 220e3, 50.0)
                   for name, x, y in p["struts"])
    mech = vehicle_model(Vehicle(body, struts, ()))
    fluid = Fluid(870.0, 0.05, 1.4e9)
    line = Pipeline(0.8, 0.016, fluid, 0.002, 2e11)
    acc = Accumulator(0.8e6, 4e-4, 1.5e6, 1.4, 3e8)
    valve = Resistance(5e8)
    nodes, branches, shunts, aliases = [], [], [], []
    for name, a, b in (("x", "rear_left_upper", "rear_right_lower"),
                       ("y", "rear_right_upper", "rear_left_lower")):
        n_, b_, s_, a_ = chain(name, a, b, [line, valve, line, acc, line])
        nodes += n_
        branches += b_
        shunts += s_
        aliases += a_
    branches.append(Branch("front_valve", valve, "front_upper", "front_lower"))
    shunts.append(Shunt("front_gas", acc, "front_lower"))
    branches += [Branch(f"leak_{s.name}", Leakage(1e12), f"{s.name}_upper", f"{s.name}_lower")
                 for s in struts]
    ports = tuple(f"{s.name}_{side}" for s in struts for side in ("upper", "lower"))
    net = Network(ports, tuple(nodes), tuple(branches), tuple(shunts), tuple(aliases))
    chambers = tuple(Chamber(f"{s.name}_{side}", s.name, area, orient)
                     for s in struts for side, area, orient in (("upper", 2.0e-3, 1), ("lower", 1.6e-3, -1)))
    return CoupledSystem(mech, net, chambers)
