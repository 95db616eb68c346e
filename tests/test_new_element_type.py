"""A new element type, defined here and registered only by adding its class to ``ELEMENT_TYPES``.

:class:`Orifice` is a sharp-edged orifice linearised about its operating pressure drop,
``q = C_d A √(2 Δp/ρ)`` → ``R = √(2 ρ Δp̄)/(C_d A)``: its own fields (one of them an
operating point), its fluid, its ``transfer``, ``singular_points``, ``time_domain_law``
and ``statistical_equivalent``. Nothing else in hiirs is told about it. Placed in a
circuit through the configuration (``type = "orifice"``), it runs through the frequency
response, the modes, the simulation and the statistical linearisation, and in each gives
what a ``resistance`` of its ``R`` gives (to 1e-12).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

from hiirs.config import build_model, build_system, load_preset
from hiirs.config.schema import COMPONENT_TYPES
from hiirs.elements import ELEMENT_TYPES, LAWS, Fluid, element_type, statistical_equivalent, time_domain_law
from hiirs.elements.base import linear_equivalent, resistance_transfer
from hiirs.elements.declaration import ElementType, Field, no_singular_points, validate_fields
from hiirs.errors import ConfigError
from hiirs.laws import LawOptions, law_admittance
from hiirs.laws.valves import conductance_law
from hiirs.modal import modal_analysis
from hiirs.network.plan import admittance_parameters
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.simulate import RoadInput, simulate
from hiirs.statlin.fixedpoint import statistical_linearisation
from hiirs.system.response import frequency_response

pytestmark = pytest.mark.filterwarnings("error")


@dataclass(frozen=True)
class Orifice:
    """A sharp-edged orifice linearised about its operating pressure drop (series element).

    Parameters
    ----------
    discharge_coefficient : float
        C_d in (0, 1].
    area : float
        Flow area A, m².
    operating_pressure_drop : float
        Δp̄ > 0, Pa: the operating point of the linear model.
    fluid : Fluid
        The oil (its density).
    """

    TYPE: ClassVar[ElementType] = ElementType(
        "orifice", "series",
        (Field("discharge_coefficient", "dimensionless", "fraction", "C_d", False),
         Field("area", "m**2", "positive", "flow area A", False),
         Field("operating_pressure_drop", "Pa", "positive", "Δp̄ the linear model is taken about", True)),
        "valves", True, True)

    discharge_coefficient: float
    area: float
    operating_pressure_drop: float
    fluid: Fluid

    def __post_init__(self) -> None:
        validate_fields(self)

    singular_points = no_singular_points
    statistical_equivalent = linear_equivalent

    @property
    def resistance(self) -> float:
        """``dΔp/dq`` at ``Δp̄``: ``√(2 ρ Δp̄)/(C_d A)``, Pa·s/m³."""
        return float(np.sqrt(2.0 * self.fluid.density * self.operating_pressure_drop)
                     / (self.discharge_coefficient * self.area))

    def transfer(self, s: np.ndarray) -> np.ndarray:
        """``[[1, −R], [0, 1]]``, shape ``s.shape + (2, 2)``."""
        return resistance_transfer(s, self.resistance)

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """The linearised orifice, ``q = Δp/R`` (linear or not)."""
        return conductance_law(1.0 / self.resistance, self.TYPE.energy_category)


#: the orifice as a configuration sets it (the paper's damping valves, the physical circuit's hp line)
ORIFICE = ("type=orifice", "discharge_coefficient=0.62", "area=12 mm^2", "operating_pressure_drop=0.4 MPa")


@pytest.fixture
def orifice(monkeypatch):
    """The orifice registered: one entry in ``ELEMENT_TYPES``, for this test only."""
    monkeypatch.setitem(ELEMENT_TYPES, Orifice.TYPE.name, Orifice)
    return Orifice


def _with_orifice(preset: str, replaces: str, chains: dict[int, list[str]]):
    """``preset`` with an ``orifice`` component where ``replaces`` was, and the same with a
    resistance of the orifice's ``R`` (the one the orifice is equal in effect to)."""
    sets = [f"components.orifice.{kv}" for kv in ORIFICE]
    sets += [f"circuit.chains.{k}.segments={seg!r}".replace("'", '"') for k, seg in chains.items()]
    cfg = load_preset(preset, sets)
    r = cfg.component("orifice").resistance
    same = [f"components.{replaces}.type=resistance", f"components.{replaces}.resistance={r!r}"]
    same += [f"circuit.chains.{k}.segments={[replaces if x == 'orifice' else x for x in seg]!r}".replace("'", '"')
             for k, seg in chains.items()]
    return cfg, load_preset(preset, same)


def _paper(orifice_cls):
    seg = ["line", "orifice", "line", "ha", "line", "motor", "line", "la", "line", "orifice", "line"]
    return _with_orifice("paper", "check_valve", {0: seg, 1: seg})


def test_the_registry_is_all_that_makes_it_known(orifice):
    assert "orifice" in COMPONENT_TYPES and COMPONENT_TYPES["orifice"]["area"] == ("m**2", "positive")
    assert LAWS["orifice"] is Orifice.time_domain_law
    cfg, _ = _paper(orifice)
    el = cfg.component("orifice")
    assert isinstance(el, Orifice) and element_type(el) is Orifice.TYPE and el.fluid == cfg.fluid


def test_unregistered_it_is_unknown():
    assert "orifice" not in COMPONENT_TYPES and "orifice" not in LAWS
    with pytest.raises(ConfigError, match="components.orifice.type"):
        load_preset("paper", [f"components.orifice.{kv}" for kv in ORIFICE])


def test_its_laws_are_its_transfer(orifice):
    """Its time-domain law linearised and its statistical equivalent are its transfer matrix."""
    el = load_preset("paper", [f"components.orifice.{kv}" for kv in ORIFICE]).component("orifice")
    s = 2j * np.pi * np.array([0.1, 1.0, 10.0])
    y = np.moveaxis(np.array(admittance_parameters(el.transfer(s))), 0, -1).reshape(s.shape + (2, 2))
    for linear in (True, False):
        law = time_domain_law(el, LawOptions(linear=linear, pressure=2e6))
        np.testing.assert_allclose(law_admittance(law, s), y, rtol=1e-12, atol=0.0)
    eq = statistical_equivalent(el)
    assert not eq.nonlinear and eq.element is el


def test_frequency_response_and_modes_are_those_of_its_resistance(orifice):
    cfg, ref = _paper(orifice)
    system, same = build_system(cfg), build_system(ref)
    s = 2j * np.pi * np.logspace(-0.5, 1.7, 60)
    a, b = frequency_response(system, s), frequency_response(same, s)
    assert a.branch_names == b.branch_names
    for name in ("displacement", "port_pressure"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-12, atol=0.0)
    ma, mb = modal_analysis(system, real_interval=None), modal_analysis(same, real_interval=None)
    assert len(ma.modes) == len(mb.modes) > 0
    np.testing.assert_allclose([m.eigenvalue for m in ma.modes], [m.eigenvalue for m in mb.modes],
                               rtol=1e-12, atol=0.0)


def test_simulation_is_that_of_its_resistance(orifice):
    cfg, ref = _paper(orifice)
    dt, duration = 2e-3, 1.0
    runs = []
    for c in (cfg, ref):
        model = build_model(c, linear=True)
        system = model.system
        tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(c.road),
                                         system.mechanics.wheel_positions, 20.0, duration, dt, 5, band=(0.5, 50.0))
        t = dt * np.arange(int(duration / dt) + 1)
        runs.append(simulate(model, RoadInput.from_tracks(tracks), (0.0, duration), t,
                             rtol=1e-6, atol=1e-6, energy=True))
    a, b = runs
    assert (a.n_rhs, a.n_jac) == (b.n_rhs, b.n_jac)
    for name in ("acceleration", "node_pressure", "branch_flow"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-12,
                                   atol=1e-12 * float(np.abs(getattr(b, name)).max()))
    da, db = a.energy.balance().dissipated, b.energy.balance().dissipated    # the orifices' under "valves"
    assert set(da) == set(db) and db["valves"] > 0
    np.testing.assert_allclose([da[k] for k in db], list(db.values()), rtol=1e-12, atol=0.0)


def test_statistical_linearisation_is_that_of_its_resistance(orifice):
    """In the physical circuit's hp line: the fixed point keeps the orifice as it is (linear)."""
    cfg, ref = _with_orifice("physical_hiirs", "damper", {4: ["line", "orifice"]})
    spectrum, coherence = road_spectrum(cfg.road, "C"), coherence_model(cfg.road)
    a = statistical_linearisation(build_model(cfg), spectrum, coherence, 20.0, band=cfg.analysis.band)
    b = statistical_linearisation(build_model(ref), spectrum, coherence, 20.0, band=ref.analysis.band)
    assert a.iterations == b.iterations
    np.testing.assert_allclose(a.harvested_power, b.harvested_power, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose([v.mean_flow for v in a.valves], [v.mean_flow for v in b.valves], rtol=1e-12,
                               atol=0.0)
    np.testing.assert_allclose(list(a.mean_pressure.values()), list(b.mean_pressure.values()), rtol=1e-12,
                               atol=0.0)
    kept = [br.element for br in a.system.network.branches if element_type(br.element) is Orifice.TYPE]
    assert kept == [cfg.component("orifice")]
