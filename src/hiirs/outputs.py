"""The catalogue of output quantities: one name, one unit and one formula per quantity.

Every analysis, sweep metric, CLI option, JSON key, CSV column and report table names a
quantity as it is named here; nothing else defines an output name.

Quantities (transfer functions per metre of road input, then PSDs and statistics)
-------------------------------------------------------------------------------
``heave_acc``
    Body heave (the paper's "bounce") acceleration at the centre of gravity, m/s².
``roll_acc``, ``pitch_acc``
    Body roll / pitch angular acceleration, rad/s².
``point_acc[<label>]``
    Vertical acceleration of a body point given by its position ``(x, y)``
    (:func:`point_transfer`), m/s².
``travel[<strut>]``
    Suspension travel: the strut's compression, its cylinder's kinematics row applied to
    the DOF responses, m.
``tyre_load[<strut>]``
    Dynamic tyre load ``k_t (ξ − y_w) + c_t (ξ̇ − ẏ_w)`` at the strut's wheel, N.
``pressure[<node>]``, ``flow[<branch>]``
    A node pressure (Pa) and the flow at a branch's inlet (m³/s).

Statistics of a quantity ``q`` over a band, on a random road
----------------------------------------------------------
``q_rms`` (unit of ``q``), ``q_rms_wk`` / ``q_rms_we`` (ISO 2631-1 weighted),
``q_peak_hz`` (frequency of the PSD maximum, Hz), ``stroke_usage[<strut>]``
(``3 σ_travel / (stroke / 2)``, 1).

Powers (W) and ratios
---------------------
``harvested_power``, ``road_power``, ``efficiency`` (harvested / road, 1).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from hiirs.errors import ModelError

__all__ = ["Quantity", "QUANTITIES", "STATISTICS", "POWERS", "quantity", "unit_of", "split_name",
           "output_name", "statistic_name", "transfer", "point_transfer", "WEIGHTINGS"]


@dataclass(frozen=True)
class Quantity:
    """One entry of the catalogue.

    Attributes
    ----------
    name : str
        Base name (``"travel"``); an indexed quantity is written ``travel[<index>]``.
    unit : str
        SI unit, one spelling (``"m/s^2"``).
    index : str or None
        What the index names (``"strut"``, ``"node"``, ``"branch"``, ``"point"``), None
        for a quantity of the whole vehicle.
    description : str
        One line.
    """

    name: str
    unit: str
    index: str | None
    description: str


#: Response quantities (transfer functions, PSDs), by base name.
QUANTITIES = {q.name: q for q in (
    Quantity("heave_acc", "m/s^2", None, "body heave (bounce) acceleration at the centre of gravity"),
    Quantity("roll_acc", "rad/s^2", None, "body roll acceleration"),
    Quantity("pitch_acc", "rad/s^2", None, "body pitch acceleration"),
    Quantity("point_acc", "m/s^2", "point", "vertical acceleration of a body point"),
    Quantity("travel", "m", "strut", "suspension travel (compression positive)"),
    Quantity("tyre_load", "N", "strut", "dynamic tyre load"),
    Quantity("pressure", "Pa", "node", "node pressure"),
    Quantity("flow", "m^3/s", "branch", "flow at a branch inlet"),
)}

#: ISO 2631-1 weightings by statistic suffix.
WEIGHTINGS = {"wk": "Wk", "we": "We"}

#: Statistics of a quantity: suffix -> (unit rule, description). ``None`` keeps the
#: quantity's unit.
STATISTICS = {
    "rms": (None, "root mean square over the band"),
    "rms_wk": (None, "ISO 2631-1 Wk-weighted RMS over the band"),
    "rms_we": (None, "ISO 2631-1 We-weighted RMS over the band"),
    "peak_hz": ("Hz", "frequency of the PSD maximum in the peak band"),
}

#: Scalar outputs that are not statistics of one quantity.
POWERS = {
    "harvested_power": ("W", "mean electrical power in the load resistances"),
    "road_power": ("W", "mean power the road puts into the vehicle"),
    "efficiency": ("1", "harvested power / road power"),
    "stroke_usage": ("1", "3-sigma travel over half the stroke (per strut)"),
}

_NAME = re.compile(r"^(?P<base>[a-z_]+?)(?:\[(?P<index>[^\[\]]+)\])?(?:_(?P<stat>rms_wk|rms_we|rms|peak_hz))?$")


def split_name(name: str) -> tuple[str, str | None, str | None]:
    """Split an output name into base, index and statistic.

    Parameters
    ----------
    name : str
        ``"travel[left]_rms"``, ``"heave_acc_rms_wk"``, ``"harvested_power"`` …

    Returns
    -------
    (str, str or None, str or None)
        ``("travel", "left", "rms")``.

    Raises
    ------
    ModelError
        For a name that is not in the catalogue.
    """
    if not isinstance(name, str):
        raise ModelError(f"output name: got {name!r}, expected a string")
    m = _NAME.match(name)
    if m is None:
        raise ModelError(f"unknown output {name!r}; known quantities: {sorted(QUANTITIES)}, "
                         f"statistics: {sorted(STATISTICS)}, powers: {sorted(POWERS)}")
    base, index, stat = m.group("base"), m.group("index"), m.group("stat")
    if base in POWERS and stat is None:
        if (base == "stroke_usage") != (index is not None):
            raise ModelError(f"output {name!r}: stroke_usage takes a strut index, the powers none")
        return base, index, None
    if base not in QUANTITIES:
        raise ModelError(f"unknown output {name!r}; known quantities: {sorted(QUANTITIES)}, "
                         f"powers: {sorted(POWERS)}")
    q = QUANTITIES[base]
    if (q.index is None) != (index is None):
        raise ModelError(f"output {name!r}: {base} takes " + (f"a {q.index} index" if q.index else "no index"))
    return base, index, stat


def output_name(base: str, index: str | None = None) -> str:
    """The catalogue name of a quantity (``output_name("travel", "left") == "travel[left]"``).

    Parameters
    ----------
    base : str
        A key of :data:`QUANTITIES` or :data:`POWERS`.
    index : str, optional
        Strut, node, branch or point label for an indexed quantity.

    Returns
    -------
    str
    """
    name = base if index is None else f"{base}[{index}]"
    split_name(name)
    return name


def statistic_name(quantity_name: str, stat: str) -> str:
    """The name of a statistic of a quantity (``statistic_name("heave_acc", "rms_wk")``).

    Parameters
    ----------
    quantity_name : str
        A quantity name (``"travel[left]"``).
    stat : str
        A key of :data:`STATISTICS`.

    Returns
    -------
    str
    """
    if stat not in STATISTICS:
        raise ModelError(f"statistic: got {stat!r}, expected one of {sorted(STATISTICS)}")
    name = f"{quantity_name}_{stat}"
    split_name(name)
    return name


def quantity(name: str) -> Quantity:
    """The catalogue entry of a quantity name (statistic suffixes allowed).

    Parameters
    ----------
    name : str

    Returns
    -------
    Quantity
    """
    base, _, _ = split_name(name)
    if base not in QUANTITIES:
        raise ModelError(f"{name!r} is a power or ratio, not a response quantity")
    return QUANTITIES[base]


def unit_of(name: str) -> str:
    """The SI unit of any output name, as written in every header.

    Parameters
    ----------
    name : str

    Returns
    -------
    str
    """
    base, _, stat = split_name(name)
    if base in POWERS:
        return POWERS[base][0]
    if stat is not None and STATISTICS[stat][0] is not None:
        return STATISTICS[stat][0]
    return QUANTITIES[base].unit


def _s_power(response, k: int) -> np.ndarray:
    s = response.s
    return (s.reshape(s.shape + (1,) * (response.displacement.ndim - 2))) ** k


def point_transfer(response, mechanics, x: float, y: float) -> np.ndarray:
    """Transfer function of the vertical acceleration of the body point above ``(x, y)``.

    Parameters
    ----------
    response : FrequencyResponse
    mechanics : MechanicalModel
        The model the response belongs to.
    x, y : float
        Position from the centre of gravity in m (x forward, y left).

    Returns
    -------
    numpy.ndarray
        ``(nfreq,) + D + (n_road,)``, m/s² per m of road input.
    """
    row = mechanics.body_point_row(x, y)
    return np.einsum("n,...nr->...r", row, response.displacement) * _s_power(response, 2)


def transfer(response, mechanics, name: str) -> np.ndarray:
    """Transfer function of a catalogue quantity, per metre of each road input.

    Parameters
    ----------
    response : FrequencyResponse
        From :func:`hiirs.system.frequency_response` (one design or a batch).
    mechanics : MechanicalModel
        The model the response belongs to (roles, cylinders, tyres).
    name : str
        A quantity name without statistic (``"heave_acc"``, ``"travel[left]"``);
        ``point_acc`` needs a position: use :func:`point_transfer`.

    Returns
    -------
    numpy.ndarray
        ``(nfreq,) + D + (n_road,)``, complex, in the quantity's unit per m.

    Raises
    ------
    ModelError
        For an unknown name, a role the model lacks or an unknown index.
    """
    base, index, stat = split_name(name)
    if stat is not None or base not in QUANTITIES:
        raise ModelError(f"transfer: {name!r} is not a response quantity")
    disp = response.displacement
    if base in ("heave_acc", "roll_acc", "pitch_acc"):
        k = mechanics.role_index(base.removesuffix("_acc"))
        return disp[..., k, :] * _s_power(response, 2)
    if base == "travel":
        row = mechanics.cylinder(index).kinematics
        return np.einsum("...n,f...nr->f...r", row, disp) if row.ndim > 1 else \
            np.einsum("n,...nr->...r", row, disp)
    if base == "tyre_load":
        w, kt, ct = mechanics.tyre(index)
        j = mechanics.road_names.index(index)
        s = _s_power(response, 1)[..., 0]
        rel = np.eye(len(mechanics.road_names))[j] - disp[..., w, :]
        return ((kt + s * ct)[..., None]) * rel
    if base == "pressure":
        return response.pressure(index)
    if base == "flow":
        return response.flow(index)
    raise ModelError(f"transfer: {name!r} needs a position; use point_transfer")
