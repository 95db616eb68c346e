"""The ``modelDescription.xml`` of an FMI 2.0 Model Exchange FMU of the physical model.

Value references follow ``fmu_model.c``: the states, their derivatives, the inputs, the
outputs; each variable's index in ``ModelVariables`` is its value reference plus one.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from hiirs.errors import ModelError
from hiirs.export.fmu_tables import FmuTables

__all__ = ["UNITS", "model_description"]

#: the FMI units the FMU uses, with their SI base-unit exponents
UNITS = {
    "m": {"m": 1}, "m/s": {"m": 1, "s": -1}, "m/s2": {"m": 1, "s": -2},
    "rad": {"rad": 1}, "rad/s": {"rad": 1, "s": -1}, "rad/s2": {"rad": 1, "s": -2},
    "Pa": {"kg": 1, "m": -1, "s": -2}, "Pa/s": {"kg": 1, "m": -1, "s": -3},
    "m3": {"m": 3}, "m3/s": {"m": 3, "s": -1}, "m3/s2": {"m": 3, "s": -2},
    "N": {"kg": 1, "m": 1, "s": -2}, "W": {"kg": 1, "m": 2, "s": -3}, "1/s": {"s": -1},
}
#: hiirs's unit text to the FMI unit ("" for a dimensionless quantity: no unit)
_FMI = {"m": "m", "m/s": "m/s", "m/s^2": "m/s2", "rad": "rad", "rad/s": "rad/s", "rad/s^2": "rad/s2",
        "Pa": "Pa", "m^3": "m3", "m^3/s": "m3/s", "N": "N", "W": "W", "1": ""}
#: the unit of a state's derivative
_RATE = {"m": "m/s", "m/s": "m/s2", "rad": "rad/s", "rad/s": "rad/s2", "Pa": "Pa/s", "m3": "m3/s",
         "m3/s": "m3/s2", "": "1/s"}


def _unit(text: str) -> str:
    if text not in _FMI:
        raise ModelError(f"FMU export: unit {text!r} has no FMI unit definition")
    return _FMI[text]


def _variable(parent, vr: int, name: str, description: str, causality: str, real: dict) -> None:
    """One ``ScalarVariable`` with its ``Real`` element (empty attributes left out)."""
    attrs = {"name": name, "valueReference": str(vr), "description": description, "causality": causality,
             "variability": "continuous"}
    if causality == "local" and "start" in real:
        attrs["initial"] = "exact"
    sv = ET.SubElement(parent, "ScalarVariable", {k: v for k, v in attrs.items() if v})
    ET.SubElement(sv, "Real", {k: v for k, v in real.items() if v})


def _variables(root, t: FmuTables) -> set[str]:
    """Every variable in value-reference order; the units they use."""
    mv = ET.SubElement(root, "ModelVariables")
    nx, used = len(t.states), set()
    for i, ch in enumerate(t.states):
        u = _unit(ch.unit)
        _variable(mv, i, ch.name, ch.description, "local",
                  {"unit": u, "start": repr(float(t.start[i])), "nominal": repr(float(t.nominal[i]))})
        used.add(u)
    for i, ch in enumerate(t.states):
        u = _RATE[_unit(ch.unit)]
        _variable(mv, nx + i, f"der({ch.name})", f"rate of {ch.description}", "local",
                  {"unit": u, "derivative": str(i + 1)})
        used.add(u)
    for j, ch in enumerate(t.inputs):
        u = _unit(ch.unit)
        _variable(mv, 2 * nx + j, ch.name, ch.description, "input", {"unit": u, "start": "0.0"})
        used.add(u)
    base = 2 * nx + len(t.inputs)
    for k, ch in enumerate(t.outputs):
        u = _unit(ch.unit)
        _variable(mv, base + k, ch.name, ch.description, "output", {"unit": u})
        used.add(u)
    return used - {""}


def _structure(root, t: FmuTables) -> None:
    nx, base = len(t.states), 2 * len(t.states) + len(t.inputs)
    ms = ET.SubElement(root, "ModelStructure")
    outputs = [base + k + 1 for k in range(len(t.outputs))]
    derivatives = [nx + i + 1 for i in range(nx)]
    for tag, indices in (("Outputs", outputs), ("Derivatives", derivatives),
                         ("InitialUnknowns", derivatives + outputs)):
        el = ET.SubElement(ms, tag)
        for idx in indices:
            ET.SubElement(el, "Unknown", {"index": str(idx)})


def model_description(t: FmuTables, *, guid: str, identifier: str, model_name: str, description: str,
                      version: str, date: str, provenance: dict) -> str:
    """The text of ``modelDescription.xml``.

    Parameters
    ----------
    t : FmuTables
    guid, identifier, model_name, description : str
        The FMU's GUID, model identifier (the binary's name), name and description.
    version : str
        hiirs's version (``generationTool``).
    date : str
        ``generationDateAndTime`` (ISO 8601, UTC).
    provenance : dict
        Written as the attributes of ``VendorAnnotations/Tool[@name='hiirs']/Provenance``.

    Returns
    -------
    str
    """
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": model_name, "guid": guid, "description": description,
        "generationTool": f"hiirs {version}", "generationDateAndTime": date, "variableNamingConvention": "flat",
        "numberOfEventIndicators": "0"})
    me = ET.SubElement(root, "ModelExchange", {
        "modelIdentifier": identifier, "needsExecutionTool": "false", "completedIntegratorStepNotNeeded": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canNotUseMemoryManagementFunctions": "false",
        "canGetAndSetFMUstate": "false", "canSerializeFMUstate": "false", "providesDirectionalDerivative": "false"})
    files = ET.SubElement(me, "SourceFiles")
    ET.SubElement(files, "File", {"name": "fmu_model.c"})
    units = ET.SubElement(root, "UnitDefinitions")
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0.0", "stopTime": "1.0", "tolerance": "1e-06"})
    tool = ET.SubElement(ET.SubElement(root, "VendorAnnotations"), "Tool", {"name": "hiirs"})
    ET.SubElement(tool, "Provenance", {k: str(v) for k, v in provenance.items()})
    used = _variables(root, t)
    for name in UNITS:
        if name in used:
            ET.SubElement(ET.SubElement(units, "Unit", {"name": name}), "BaseUnit",
                          {k: str(v) for k, v in UNITS[name].items()})
    _structure(root, t)
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
