"""The vehicle of a configuration: the paper's half-car tables, or any body on struts.

Two forms of ``[vehicle]`` are read:

* the half car of the paper (``sprung_mass``, ``roll_inertia`` and one table per wheel
  station, ``[vehicle.left]`` / ``[vehicle.right]`` with ``half_track``);
* a general vehicle: ``sprung_mass``, the inertias its DOFs need (``roll_inertia``,
  ``pitch_inertia``), one ``[vehicle.struts.<name>]`` table per strut with its position
  ``x`` (forward) and ``y`` (left) from the centre of gravity, and optional
  ``[vehicle.anti_roll_bars.<name>]`` tables (``struts = [a, b]``, ``stiffness``). The
  body declares heave, roll if a strut stands off the centre line, pitch if one stands
  off the lateral axis. Wheel DOFs are ``z_<strut>``, body DOFs ``heave``, ``roll``,
  ``pitch``; road inputs and cylinders are named after the struts.

``[traditional]`` gives the conventional spring and damper that replace every strut's
(and, for a general vehicle, ``[traditional.anti_roll_bars]``: bar name -> stiffness):
the baseline every HIIRS or HIS result is compared with.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

from hiirs.config.model import TraditionalSuspension
from hiirs.config.schema import FIELDS, WHEEL_NAMES
from hiirs.config.tables import check_keys, fields, quantity, subtable
from hiirs.errors import ConfigError, HiirsError
from hiirs.mechanics import (AntiRollBar, HalfCar, RigidBody, Strut, Vehicle, WheelStation,
                             half_car_model, traditional_half_car, vehicle_model)
from hiirs.mechanics.model import MechanicalModel

__all__ = ["read_vehicle", "read_traditional", "vehicle_mechanics", "traditional_mechanics",
           "strut_names", "STRUT_FIELDS", "BODY_FIELDS"]

#: Fields of a ``[vehicle.struts.<name>]`` table.
STRUT_FIELDS = {
    "x": ("m", "any"),
    "y": ("m", "any"),
    "unsprung_mass": ("kg", "positive"),
    "spring_stiffness": ("N/m", "nonnegative"),
    "damper": ("N*s/m", "nonnegative"),
    "tyre_stiffness": ("N/m", "positive"),
    "tyre_damping": ("N*s/m", "nonnegative"),
}
#: Body fields of a general vehicle (inertias only where the body needs them).
BODY_FIELDS = {
    "sprung_mass": ("kg", "positive"),
    "roll_inertia": ("kg*m**2", "positive"),
    "pitch_inertia": ("kg*m**2", "positive"),
}


def _general(veh: Mapping) -> Vehicle:
    check_keys(veh, "vehicle", list(BODY_FIELDS) + ["struts", "anti_roll_bars"])
    struts_t = subtable(veh, "vehicle", "struts")
    if not struts_t:
        raise ConfigError("vehicle.struts", {}, "at least one [vehicle.struts.<name>] table")
    values = {}
    for name, table in struts_t.items():
        if not isinstance(table, Mapping):
            raise ConfigError(f"vehicle.struts.{name}", table, "a table")
        values[name] = fields(table, f"vehicle.struts.{name}", STRUT_FIELDS)
    roles = [("heave", "heave")]
    if any(v["y"] != 0 for v in values.values()):
        roles.append(("roll", "roll"))
    if any(v["x"] != 0 for v in values.values()):
        roles.append(("pitch", "pitch"))
    body = {"sprung_mass": quantity(veh, "vehicle", "sprung_mass", *BODY_FIELDS["sprung_mass"])}
    for role, key in (("roll", "roll_inertia"), ("pitch", "pitch_inertia")):
        if (role, role) in roles:
            body[key] = quantity(veh, "vehicle", key, *BODY_FIELDS[key])
        elif key in veh:
            raise ConfigError(f"vehicle.{key}", veh[key], f"nothing: no strut makes the body {role}")
    struts = tuple(Strut(name, f"z_{name}", v["x"], v["y"], v["unsprung_mass"], v["spring_stiffness"],
                         v["damper"], v["tyre_stiffness"], v["tyre_damping"]) for name, v in values.items())
    bars = []
    bars_t = veh.get("anti_roll_bars", {})
    if not isinstance(bars_t, Mapping):
        raise ConfigError("vehicle.anti_roll_bars", bars_t, "a table of [vehicle.anti_roll_bars.<name>]")
    for name, table in bars_t.items():
        key = f"vehicle.anti_roll_bars.{name}"
        if not isinstance(table, Mapping):
            raise ConfigError(key, table, "a table with struts = [a, b] and stiffness")
        check_keys(table, key, ["struts", "stiffness"])
        pair = table.get("struts")
        if not (isinstance(pair, list) and len(pair) == 2 and all(p in values for p in pair)):
            raise ConfigError(f"{key}.struts", pair, f"two struts of the vehicle, of {sorted(values)}")
        bars.append(AntiRollBar(name, pair[0], pair[1],
                                quantity(table, key, "stiffness", "N/m", "nonnegative")))
    try:
        return Vehicle(RigidBody(body["sprung_mass"], tuple(roles), body.get("roll_inertia", 0.0),
                                 body.get("pitch_inertia", 0.0)), struts, tuple(bars))
    except HiirsError as exc:
        raise ConfigError("vehicle", "struts", str(exc)) from None


def read_vehicle(tree: Mapping) -> HalfCar | Vehicle:
    """The vehicle of a configuration tree (either form, see the module docstring).

    Parameters
    ----------
    tree : mapping
        The configuration tree.

    Returns
    -------
    HalfCar or Vehicle
    """
    veh = subtable(tree, "", "vehicle")
    if "struts" in veh:
        return _general(veh)
    body = fields(veh, "vehicle", FIELDS["vehicle"], extra=WHEEL_NAMES)
    wheels = {side: WheelStation(damper=0.0, **fields(subtable(veh, "vehicle", side), f"vehicle.{side}",
                                                     FIELDS["wheel"]))
              for side in WHEEL_NAMES}
    return HalfCar(body["sprung_mass"], body["roll_inertia"], **wheels)


def strut_names(vehicle: HalfCar | Vehicle) -> tuple[str, ...]:
    """The struts of a configuration's vehicle (its road inputs and possible cylinders).

    Parameters
    ----------
    vehicle : HalfCar or Vehicle

    Returns
    -------
    tuple of str
    """
    return WHEEL_NAMES if isinstance(vehicle, HalfCar) else tuple(s.name for s in vehicle.struts)


def read_traditional(tree: Mapping, vehicle: HalfCar | Vehicle) -> TraditionalSuspension:
    """The conventional suspension of the comparison car.

    Parameters
    ----------
    tree : mapping
        The configuration tree.
    vehicle : HalfCar or Vehicle
        Its anti-roll bars name the ``[traditional.anti_roll_bars]`` entries allowed.

    Returns
    -------
    TraditionalSuspension
    """
    table = subtable(tree, "", "traditional")
    bars = tuple(b.name for b in getattr(vehicle, "anti_roll_bars", ()))
    values = fields(table, "traditional", FIELDS["traditional"], extra=("anti_roll_bars",) if bars else ())
    written = table.get("anti_roll_bars", {})
    if not isinstance(written, Mapping):
        raise ConfigError("traditional.anti_roll_bars", written, "a table: bar name = stiffness")
    check_keys(written, "traditional.anti_roll_bars", bars)
    stiff = tuple((b, float(quantity(written, "traditional.anti_roll_bars", b, "N/m", "nonnegative")))
                  for b in bars if b in written)
    return TraditionalSuspension(values["spring_stiffness"], values["damper"], stiff)


def vehicle_mechanics(vehicle: HalfCar | Vehicle) -> MechanicalModel:
    """The mechanical model of a configuration's vehicle.

    Parameters
    ----------
    vehicle : HalfCar or Vehicle

    Returns
    -------
    MechanicalModel
    """
    return half_car_model(vehicle) if isinstance(vehicle, HalfCar) else vehicle_model(vehicle)


def traditional_mechanics(vehicle: HalfCar | Vehicle, trad: TraditionalSuspension) -> MechanicalModel:
    """The same vehicle on the conventional springs, dampers and anti-roll bars.

    Parameters
    ----------
    vehicle : HalfCar or Vehicle
    trad : TraditionalSuspension

    Returns
    -------
    MechanicalModel
    """
    if isinstance(vehicle, HalfCar):
        return traditional_half_car(vehicle, spring_stiffness=trad.spring_stiffness, damper=trad.damper)
    struts = tuple(replace(s, spring_stiffness=trad.spring_stiffness, damper=trad.damper)
                   for s in vehicle.struts)
    given = dict(trad.anti_roll_bars)
    bars = tuple(replace(b, stiffness=given.get(b.name, b.stiffness)) for b in vehicle.anti_roll_bars)
    return vehicle_model(replace(vehicle, struts=struts, anti_roll_bars=bars))
