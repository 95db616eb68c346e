"""The paper's half car with HIIRS, built directly (shared by the energy tests)."""

from __future__ import annotations

from hiirs.elements import Accumulator, Fluid, MotorGenerator, Pipeline, Resistance
from hiirs.mechanics import HalfCar, WheelStation, half_car_model, traditional_half_car
from hiirs.network import Branch, Network, chain
from hiirs.system import Chamber, CoupledSystem


def build(pm_h=1.0e6, pm_l=0.2e6, length=1.0, eta_v=1.0, eta_m=1.0, r_leak=1e12,
          tyre_damping=0.0, load_resistance=10.0, displacement=1e-5):
    """Return ``(hiirs_system, traditional_system)`` with the paper's Table 1 values."""
    fl = Fluid(870, 0.05, 1.4e9)
    p = Pipeline(length, 0.016, fl, 0.002, 2e11)
    v = Resistance(5e8)
    ha = Accumulator(0.8e6, 4e-4, pm_h, 1.4, 3e8)
    la = Accumulator(0.1e6, 4e-4, pm_l, 1.4, 3e8)
    m = MotorGenerator(displacement, 5e-4, 0.25, 0.25, load_resistance, 0.6, eta_v, eta_m, "drain")
    segs = [p, v, p, ha, p, m, p, la, p, v, p]
    na, ba, sa, aa = chain("a", "c1", "c4", segs)
    nb, bb, sb, ab = chain("b", "c3", "c2", segs)
    lk = (Branch("leak_left", Resistance(r_leak), "c1", "c2"),
          Branch("leak_right", Resistance(r_leak), "c3", "c4"))
    net = Network(("c1", "c2", "c3", "c4"), na + nb, ba + bb + lk, sa + sb, aa + ab)
    w = WheelStation(60, 30e3, 0, 300e3, tyre_damping, 0.9)
    car = HalfCar(1400, 625, w, w)
    ch = (Chamber("c1", "left", 2e-3, 1), Chamber("c2", "left", 1.6e-3, -1),
          Chamber("c3", "right", 2e-3, 1), Chamber("c4", "right", 1.6e-3, -1))
    return (CoupledSystem(half_car_model(car), net, ch),
            CoupledSystem(traditional_half_car(car, spring_stiffness=80e3, damper=4400), None))
