"""The physical HIIRS with one lever against harshness added (shared by the lever tests)."""

from __future__ import annotations

from hiirs.config.loader import parse_config
from hiirs.config.tree import read_preset

AC_NODES = ("ra_1", "ra_4", "rb_3", "rb_2")

#: each lever's component table, as a configuration writes it
COMPONENTS = {
    "bypass": {"type": "bypass_orifice", "discharge_coefficient": 0.7, "area": "0.5 mm^2",
               "transition_pressure": "20 kPa", "operating_pressure_drop": "0 Pa"},
    "relief": {"type": "relief_valve", "discharge_coefficient": 0.7, "orifice_area": "20 mm^2",
               "cracking_pressure": "0.5 MPa", "full_open_pressure": "0.7 MPa",
               "reverse_conductance": "1e-12 m^3/(s*Pa)", "regularisation": "10 kPa",
               "operating_pressure_drop": "0 Pa"},
    "hose": {"type": "hose_compliance", "length": "0.5 m", "inner_diameter": "16 mm", "wall_thickness": "2 mm",
             "wall_modulus": "200 GPa", "expansion_coefficient": "1.5e-9 1/Pa"},
}


def tree(lever: str, component: dict | None = None, between: tuple[str, str] | None = None) -> dict:
    """The preset's tree with ``lever`` at every AC node (to ``lp`` for the two valves), or
    one of it ``between`` two nodes."""
    t = read_preset("physical_hiirs")
    t["components"][lever] = dict(COMPONENTS[lever] if component is None else component)
    elements = t["circuit"]["elements"]
    if between is not None:
        elements.append({"name": f"{lever}_0", "component": lever, "from": between[0], "to": between[1]})
    elif lever == "hose":
        elements += [{"name": f"hose_{n}", "component": "hose", "at": n} for n in AC_NODES]
    else:
        elements += [{"name": f"{lever}_{n}", "component": lever, "from": n, "to": "lp"} for n in AC_NODES]
    return t


def config(lever: str, **kw):
    """:func:`tree` parsed."""
    return parse_config(tree(lever, **kw), source=f"physical_hiirs + {lever}")
