"""A batch of designs is one :class:`~hiirs.system.CoupledSystem` with a design axis.

Swept keys become arrays of shape ``(n_design,)``:

* ``components.<name>.<field>``: the field of the element, as its type declares it
  (:data:`hiirs.elements.ELEMENT_TYPES`); the elements validate and freeze the array;
* ``fluid.<field>``: the fluid of every element whose type uses it;
* ``cylinders.<cyl>.leakage_resistance``: the cylinder's leakage branch (the
  :class:`~hiirs.elements.Leakage` joining its two chambers);
* ``cylinders.<cyl>.<area field>``: the area of the chamber it belongs to
  (:attr:`~hiirs.system.Chamber.area` as an array);
* ``cylinders.<cyl>.stroke``: kept with the batch for ``stroke_usage``;
* ``vehicle.<field>``, ``vehicle.<strut>.<field>``: the half car of each design,
  stacked into one :class:`~hiirs.mechanics.MechanicalModel` with a design axis.

The mechanics always carry the design axis (matrices ``(n_design, n, n)``), so the
ordinary :func:`hiirs.system.frequency_response` evaluates every design at once on
``s`` of shape ``(nfreq, n_design)``; the engine evaluates an unswept element on one
column and broadcasts it.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from hiirs.config import Config
from hiirs.config.schema import FIELDS
from hiirs.elements import Leakage, element_type
from hiirs.errors import ConfigError
from hiirs.config.vehicle import strut_names, vehicle_mechanics
from hiirs.mechanics import Vehicle, half_car_model, vehicle_model
from hiirs.mechanics.halfcar import HALF_CAR_STRUTS
from hiirs.mechanics.model import Cylinder, MechanicalModel
from hiirs.network import Branch, Network, Shunt
from hiirs.system import CoupledSystem

__all__ = ["DesignBatch", "build_batch", "leakage_branch", "chamber_area_field"]


def _readonly(a) -> np.ndarray:
    arr = np.array(a, dtype=np.float64, copy=True)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class DesignBatch:
    """``n_design`` designs of one configuration as one system with a design axis.

    Attributes
    ----------
    system : CoupledSystem
        ``system.design_shape == (n_design,)``.
    keys : tuple of str
        The swept keys.
    values : numpy.ndarray
        ``(n_design, len(keys))`` SI values, read-only.
    strokes : tuple of (str, numpy.ndarray)
        Full stroke of every cylinder, ``(n_design,)`` each (read-only), in m.
    """

    system: CoupledSystem
    keys: tuple[str, ...]
    values: np.ndarray
    strokes: tuple[tuple[str, np.ndarray], ...]

    @property
    def n_design(self) -> int:
        """Number of designs."""
        return int(self.values.shape[0])

    def stroke(self, cylinder: str) -> np.ndarray:
        """Full stroke of a cylinder per design, ``(n_design,)`` in m.

        Parameters
        ----------
        cylinder : str

        Returns
        -------
        numpy.ndarray
        """
        for name, st in self.strokes:
            if name == cylinder:
                return st
        raise ConfigError(f"cylinders.{cylinder}", cylinder, f"one of {[n for n, _ in self.strokes]}")


def leakage_branch(config: Config, cylinder: str) -> int:
    """Index of a cylinder's piston-leakage branch in ``config.network.branches``.

    Parameters
    ----------
    config : Config
    cylinder : str
        Cylinder name.

    Returns
    -------
    int
        The branch named :func:`hiirs.config.leakage_branch_name` of the cylinder, whose
        element's type is of the ``leakage`` energy category and joins the cylinder's two
        chamber ports.

    Raises
    ------
    ConfigError
        If there is no such branch.
    """
    from hiirs.config import leakage_branch_name

    ports = {ch.node for ch in config.chambers if ch.cylinder == cylinder}
    name = leakage_branch_name(cylinder)
    found = [k for k, b in enumerate(config.network.branches)
             if b.name == name and element_type(b.element).energy_category == Leakage.TYPE.energy_category
             and {b.inlet, b.outlet} == ports]
    if len(found) != 1:
        raise ConfigError(f"cylinders.{cylinder}.leakage_resistance", cylinder,
                          "a cylinder with one leakage branch between its chambers")
    return found[0]


def chamber_area_field(chamber) -> str:
    """The cylinder field that gives a chamber's area (``upper_area`` / ``lower_area``).

    Parameters
    ----------
    chamber : Chamber

    Returns
    -------
    str
    """
    try:
        from hiirs.config.schema import CHAMBER_ENDS
        ends = {orient: area for _, area, orient in CHAMBER_ENDS}
    except ImportError:  # the older schema names the ports directly
        from hiirs.config.schema import CHAMBERS
        return CHAMBERS[chamber.node][1]
    return ends[chamber.orientation]


def _split_keys(config: Config, keys, values: np.ndarray) -> dict[str, dict[str, dict[str, np.ndarray]]]:
    """Swept keys by owner: components, fluid, cylinders, vehicle (body and struts)."""
    comps = {name for name, _ in config.components}
    cyls = {name for name, _ in config.cylinders}
    struts = set(strut_names(config.vehicle)) if isinstance(config.vehicle, Vehicle) else set()
    groups: dict[str, dict[str, dict[str, np.ndarray]]] = {"components": {}, "fluid": {}, "cylinders": {},
                                                         "vehicle": {}}
    for j, key in enumerate(keys):
        parts = key.split(".")
        col = values[:, j].copy()
        if parts[0] == "components" and len(parts) == 3 and parts[1] in comps:
            groups["components"].setdefault(parts[1], {})[parts[2]] = col
        elif parts[0] == "fluid" and len(parts) == 2 and parts[1] in FIELDS["fluid"]:
            groups["fluid"].setdefault("", {})[parts[1]] = col
        elif parts[0] == "cylinders" and len(parts) == 3 and parts[1] in cyls:
            groups["cylinders"].setdefault(parts[1], {})[parts[2]] = col
        elif parts[0] == "vehicle" and len(parts) == 2:
            groups["vehicle"].setdefault("", {})[parts[1]] = col
        elif parts[0] == "vehicle" and len(parts) == 3 and parts[1] in HALF_CAR_STRUTS:
            groups["vehicle"].setdefault(parts[1], {})[parts[2]] = col
        elif parts[0] == "vehicle" and len(parts) == 4 and parts[1] == "struts" and parts[2] in struts:
            groups["vehicle"].setdefault(parts[2], {})[parts[3]] = col
        else:
            raise ConfigError(key, None, "a sweepable key (components.*, cylinders.*, vehicle.*, fluid.*)")
    return groups


def _replace(obj, changes: dict, key: str):
    try:
        return replace(obj, **changes)
    except ConfigError as exc:
        raise ConfigError(f"{key}.{exc.key.split('.')[-1]}", exc.value, exc.expected) from None
    except TypeError:
        raise ConfigError(key, sorted(changes), "fields it has") from None


def _network(config: Config, groups) -> Network:
    fluid_changes = groups["fluid"].get("", {})
    fluid = _replace(config.fluid, fluid_changes, "fluid") if fluid_changes else None
    names = {id(el): name for name, el in config.components}
    done: dict[int, object] = {}

    def convert(el):
        if id(el) in done:
            return done[id(el)]
        etype = element_type(el)
        name = names.get(id(el))
        changes = {}
        if name is not None:
            for fld, col in groups["components"].get(name, {}).items():
                if fld not in etype.field_names or etype.field(fld).unit is None:
                    raise ConfigError(f"components.{name}.{fld}", fld,
                                      f"a numeric field of {etype.name}, one of "
                                      f"{[f.name for f in etype.fields if f.unit is not None]}")
                changes[fld] = col
        if fluid is not None and etype.uses_fluid:
            changes["fluid"] = fluid
        new = _replace(el, changes, f"components.{name}") if changes else el
        done[id(el)] = new
        return new

    net = config.network
    leaks = {}
    for cyl, fields in groups["cylinders"].items():
        if "leakage_resistance" in fields:
            leaks[leakage_branch(config, cyl)] = (cyl, fields["leakage_resistance"])
    branches = []
    for k, b in enumerate(net.branches):
        if k in leaks:
            cyl, col = leaks[k]
            try:
                el = replace(b.element, resistance=col)
            except ConfigError as exc:
                raise ConfigError(f"cylinders.{cyl}.leakage_resistance", exc.value, exc.expected) from None
            branches.append(Branch(b.name, el, b.inlet, b.outlet))
            continue
        branches.append(Branch(b.name, convert(b.element), b.inlet, b.outlet))
    shunts = [Shunt(sh.name, convert(sh.element), sh.node) for sh in net.shunts]
    return Network(net.ports, net.nodes, tuple(branches), tuple(shunts), net.aliases)


def _general_design(car: Vehicle, veh: dict, d: int) -> MechanicalModel:
    """Design ``d`` of a general vehicle: body fields (``""``) and strut fields by strut name."""
    body = {_BODY_KEYS.get(f, f): float(v[d]) for f, v in veh.get("", {}).items()}
    struts = tuple(_replace(s, {f: float(v[d]) for f, v in veh[s.name].items()}, f"vehicle.struts.{s.name}")
                   if s.name in veh else s for s in car.struts)
    return vehicle_model(replace(car, body=_replace(car.body, body, "vehicle") if body else car.body,
                                 struts=struts))


#: configuration key of a body field -> the RigidBody field
_BODY_KEYS = {"sprung_mass": "mass"}


def _mechanics(config: Config, groups, nd: int) -> MechanicalModel:
    car = config.vehicle
    veh = groups["vehicle"]
    if veh and isinstance(car, Vehicle):
        models = [_general_design(car, veh, d) for d in range(nd)]
    elif veh:
        models = []
        for d in range(nd):
            struts = {}
            for strut in HALF_CAR_STRUTS:
                ch = {f: float(v[d]) for f, v in veh.get(strut, {}).items()}
                struts[strut] = _replace(getattr(car, strut), ch, f"vehicle.{strut}") if ch else getattr(car, strut)
            body = {f: float(v[d]) for f, v in veh.get("", {}).items()}
            models.append(half_car_model(_replace(car, {**struts, **body}, "vehicle")))
    else:
        models = [vehicle_mechanics(car)]
    m0 = models[0]

    def stack(get):
        return np.broadcast_to(np.stack([get(m) for m in models]), (nd,) + np.shape(get(m0)))

    cyls = tuple(Cylinder(c.name, stack(lambda m, n=c.name: m.cylinder(n).kinematics)) for c in m0.cylinders)
    return MechanicalModel(m0.dof_names, stack(lambda m: m.mass), stack(lambda m: m.damping),
                           stack(lambda m: m.stiffness), stack(lambda m: m.road_stiffness),
                           stack(lambda m: m.road_damping), m0.road_names, cyls, m0.dof_roles,
                           m0.wheel_positions)


def build_batch(config: Config, keys, values) -> DesignBatch:
    """The batch of ``config`` with ``keys`` set to the columns of ``values``.

    Parameters
    ----------
    config : Config
        Base configuration.
    keys : sequence of str
        Swept keys (see :func:`hiirs.sweep.keys.sweepable_fields`).
    values : array_like, shape (n_design, len(keys))
        SI values.

    Returns
    -------
    DesignBatch
        Its system has the design axis ``(n_design,)``.

    Raises
    ------
    ConfigError
        Naming the key, for an unknown key or a value the element (or vehicle) rejects.
    """
    keys = tuple(keys)
    values = np.asarray(values, dtype=float)
    if values.ndim != 2 or values.shape[1] != len(keys) or values.shape[0] < 1:
        raise ConfigError("designs", values.shape, f"an array of shape (n_design >= 1, {len(keys)})")
    nd = values.shape[0]
    groups = _split_keys(config, keys, values)
    network = _network(config, groups)
    mech = _mechanics(config, groups, nd)
    chambers = []
    for ch in config.chambers:
        area = groups["cylinders"].get(ch.cylinder, {}).get(chamber_area_field(ch))
        if area is not None:
            if np.any(~np.isfinite(area)) or np.any(area <= 0):
                raise ConfigError(f"cylinders.{ch.cylinder}.{chamber_area_field(ch)}", area,
                                  "positive areas in m^2")
            ch = replace(ch, area=area)
        chambers.append(ch)
    strokes = []
    for cyl, spec in config.cylinders:
        st = groups["cylinders"].get(cyl, {}).get("stroke")
        strokes.append((cyl, _readonly(np.full(nd, spec.stroke) if st is None else st)))
    unknown = {f for fs in groups["cylinders"].values() for f in fs} - set(FIELDS["cylinder"])
    if unknown:
        raise ConfigError("cylinders", sorted(unknown), f"fields among {sorted(FIELDS['cylinder'])}")
    system = CoupledSystem(mech, network, tuple(chambers))
    return DesignBatch(system, keys, _readonly(values), tuple(strokes))
