"""Conventions of the public API.

* every parameter of every public function and method is documented in the numpydoc
  ``Parameters`` (or ``Other Parameters``) section of its own docstring;
* no public function or method takes ``**kwargs``, so Python itself rejects unknown
  keywords (checked by calling the main entry points with one);
* frozen dataclasses really are frozen, and the arrays of results are read-only.

"Public" means listed in a module's ``__all__``; every module under ``hiirs`` is walked,
``hiirs.cli`` and ``hiirs.sweep`` included.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import pkgutil
import re
from collections.abc import Mapping
from functools import lru_cache

import numpy as np
import pytest

import hiirs

pytestmark = pytest.mark.filterwarnings("error")

# Packages left out of the walk (none: the command line and the sweeps are public API too).
SKIPPED_PACKAGES: tuple[str, ...] = ()


def _skipped(module_name: str) -> bool:
    return any(module_name == p or module_name.startswith(p + ".") for p in SKIPPED_PACKAGES)


@lru_cache(maxsize=None)
def _modules() -> tuple:
    # the top level last: its lazy re-exports keep the names of their defining modules
    names = [m.name for m in pkgutil.walk_packages(hiirs.__path__, "hiirs.")] + ["hiirs"]
    return tuple(importlib.import_module(n) for n in names if not _skipped(n))


def _public_objects():
    """``(qualified name, object)`` of everything in the ``__all__`` of the walked modules."""
    for mod in _modules():
        for name in getattr(mod, "__all__", ()):
            yield f"{mod.__name__}.{name}", getattr(mod, name)


@lru_cache(maxsize=None)
def _public_callables() -> tuple:
    """Public functions and public methods (incl. class/static methods), each once.

    Objects defined outside ``hiirs`` or in a skipped package (re-exported) are left out.
    """
    out, seen = [], set()
    for qual, obj in _public_objects():
        if inspect.isfunction(obj):
            targets = [(qual, obj)]
        elif inspect.isclass(obj):
            targets = []
            for k, v in vars(obj).items():
                if k.startswith("_"):
                    continue
                if isinstance(v, (classmethod, staticmethod)):
                    v = v.__func__
                if inspect.isfunction(v):
                    targets.append((f"{qual}.{k}", v))
        else:
            continue
        for q, f in targets:
            mod = getattr(f, "__module__", "") or ""
            if id(f) in seen or not mod.startswith("hiirs") or _skipped(mod):
                continue
            seen.add(id(f))
            out.append((q, f))
    return tuple(out)


# --------------------------------------------------------------------- numpydoc parsing

_UNDERLINE = re.compile(r"^\s*-{3,}\s*$")
_PARAM_LINE = re.compile(r"^(?P<names>\*{0,2}[A-Za-z_]\w*(?:\s*,\s*\*{0,2}[A-Za-z_]\w*)*)\s+:\s+\S")
PARAMETER_SECTIONS = ("Parameters", "Other Parameters")


def _sections(doc: str) -> dict[str, tuple[int, list[str]]]:
    """Section title -> (indentation of the title, body lines) of a cleaned docstring."""
    lines = doc.splitlines()
    heads = [i for i in range(len(lines) - 1)
             if lines[i].strip() and _UNDERLINE.match(lines[i + 1])
             and len(lines[i + 1].strip()) >= len(lines[i].strip())]
    out: dict[str, tuple[int, list[str]]] = {}
    for k, i in enumerate(heads):
        end = heads[k + 1] if k + 1 < len(heads) else len(lines)
        indent = len(lines[i]) - len(lines[i].lstrip())
        out.setdefault(lines[i].strip(), (indent, lines[i + 2:end]))
    return out


def documented_parameters(doc: str | None) -> set[str]:
    """Names in the ``Parameters`` / ``Other Parameters`` sections of a docstring.

    Only lines ``name : type`` or ``name, other : type`` at the section's own
    indentation count (descriptions are indented deeper); ``*args`` is read as ``args``.
    """
    sections = _sections(inspect.cleandoc(doc or ""))
    names: set[str] = set()
    for title in PARAMETER_SECTIONS:
        if title not in sections:
            continue
        indent, body = sections[title]
        for line in body:
            if not line.strip() or len(line) - len(line.lstrip()) != indent:
                continue
            m = _PARAM_LINE.match(line[indent:])
            if m:
                names.update(n.strip().lstrip("*") for n in m.group("names").split(","))
    return names


def _signature_parameters(f) -> list[inspect.Parameter]:
    return [p for p in inspect.signature(f).parameters.values()
            if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


_SAMPLE_DOC = '''Summary line: x : not a parameter.

    Parameters
    ----------
    a : int
        First; a line ``b : str`` indented deeper is description.
    c, d : float
    *args : tuple
    e
        No type: not a numpydoc ``name : type`` line.

    Returns
    -------
    r, s : numpy.ndarray
    '''


def test_parser_reads_only_parameter_lines_of_the_parameters_section():
    assert documented_parameters(_SAMPLE_DOC) == {"a", "c", "d", "args"}


def test_parser_reads_other_parameters_and_ignores_other_sections():
    doc = ("Summary.\n\nOther Parameters\n----------------\nk : int\n    Key.\n\n"
           "Raises\n------\nValueError : if bad\n")
    assert documented_parameters(doc) == {"k"}
    assert documented_parameters("Summary only.") == set()
    assert documented_parameters(None) == set()


def test_the_walk_finds_the_public_api():
    names = {q for q, _ in _public_callables()}
    for expected in ("hiirs.config.load_config", "hiirs.system.frequency_response",
                     "hiirs.modal.modal_analysis", "hiirs.energy.road_mean_power",
                     "hiirs.analysis.road_response", "hiirs.calibration.calibrate",
                     "hiirs.system.FrequencyResponse.dof", "hiirs.road.RoadSpectrum.iso8608"):
        assert expected in names
    assert not any(_skipped(f.__module__) for _, f in _public_callables())
    assert len(names) > 100


def _documented_cases():
    for q, f in _public_callables():
        yield pytest.param(q, f, id=q)


def test_the_walk_covers_the_command_line_and_the_sweeps():
    names = {q for q, _ in _public_callables()}
    assert {"hiirs.cli.main.main", "hiirs.cli.common.load_from_args"} <= names
    assert any(q.startswith("hiirs.sweep.") for q in names)


@pytest.mark.parametrize("qualname, func", list(_documented_cases()))
def test_every_parameter_is_documented(qualname, func):
    documented = documented_parameters(func.__doc__)
    missing = [p.name for p in _signature_parameters(func) if p.name not in documented]
    assert not missing, f"{qualname}: parameters not in its numpydoc Parameters section: {missing}"


# --------------------------------------------------------------------- keywords

def test_no_public_callable_takes_var_keyword():
    offenders = [q for q, f in _public_callables()
                 if any(p.kind is p.VAR_KEYWORD for p in inspect.signature(f).parameters.values())]
    assert offenders == []


def test_lazy_determinant_map_wrapper_has_the_signature_of_the_figure_function():
    from hiirs.modal import plot_determinant_map as wrapper
    from hiirs.modal.figure import plot_determinant_map as real

    def shape(f):
        return [(p.name, p.kind, p.default) for p in inspect.signature(f).parameters.values()]

    assert shape(wrapper) == shape(real)


@lru_cache(maxsize=None)
def _model():
    from hiirs.config import build_system, load_config
    from hiirs.road.settings import coherence_model, road_spectrum

    cfg = load_config()
    return cfg, build_system(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road)


def _entry_point_calls():
    """Valid positional arguments for the sampled entry points, plus an unknown keyword."""
    from hiirs.analysis.random_response import road_response
    from hiirs.calibration import calibrate, parameter
    from hiirs.calibration.targets import builtin_target
    from hiirs.config import load_config
    from hiirs.energy import road_mean_power
    from hiirs.modal.solver import modal_analysis
    from hiirs.system import frequency_response

    cfg, system, spectrum, coherence = _model()
    s = 2j * np.pi * np.array([1.0, 2.0])
    f = np.geomspace(0.5, 50.0, 50)
    return [
        ("load_config", lambda: load_config(None, (), unit_system="SI")),
        ("frequency_response", lambda: frequency_response(system, s, kind="acceleration")),
        ("modal_analysis", lambda: modal_analysis(system, real_interval=None, tolerance=1e-8)),
        ("road_mean_power", lambda: road_mean_power(system, spectrum, coherence, 20.0, nfreq=100)),
        ("road_response", lambda: road_response(system, spectrum, coherence, 20.0, f,
                                                band=(0.5, 50.0), rms_band=(1.0, 2.0))),
        ("calibrate", lambda: calibrate(builtin_target("table3"), (parameter("line_length"),), cfg,
                                        max_evals=2)),
    ]


_ENTRY_POINT_KEYWORDS = {"load_config": "unit_system", "frequency_response": "kind",
                         "modal_analysis": "tolerance", "road_mean_power": "nfreq",
                         "road_response": "rms_band", "calibrate": "max_evals"}


@pytest.mark.parametrize("name", list(_ENTRY_POINT_KEYWORDS))
def test_entry_points_reject_unknown_keywords(name):
    call = dict(_entry_point_calls())[name]
    keyword = _ENTRY_POINT_KEYWORDS[name]
    with pytest.raises(TypeError, match=rf"unexpected keyword argument '{keyword}'"):
        call()


# --------------------------------------------------------------------- immutability

@lru_cache(maxsize=None)
def _instances() -> dict[str, object]:
    """One constructed instance per dataclass reachable from a small pipeline run."""
    from hiirs.analysis.random_response import road_response, road_transfer
    from hiirs.config import build_traditional
    from hiirs.energy import energy_balance, mean_power, motor_response, power_spectra, road_mean_power
    from hiirs.modal.solver import SystemMatrices, modal_analysis, singular_points
    from hiirs.modal.certificate import rectangle_winding, scalar_phase
    from hiirs.modal.region import DEFAULT_MODAL_REGION
    from hiirs.numerics.grid import FrequencyGrid
    from hiirs.road import input_psd_matrix, synthesize_two_track
    from hiirs.system import frequency_response

    cfg, system, spectrum, coherence = _model()
    f = np.geomspace(0.5, 50.0, 120)
    s = 2j * np.pi * f
    response = frequency_response(system, s)
    spectra = power_spectra(system, f, input_psd_matrix(spectrum, coherence, 20.0, f), response)
    roots = [
        cfg, system, build_traditional(cfg), system.mechanics.state_space(), response,
        system.solve_network(s), modal_analysis(system, real_interval=None),
        road_mean_power(system, spectrum, coherence, 20.0, FrequencyGrid.log(0.5, 50.0, 200)), spectra,
        mean_power(spectra), energy_balance(spectra), motor_response(system, response),
        road_transfer(system, f), road_response(system, spectrum, coherence, 20.0, f, band=(0.5, 50.0)),
        synthesize_two_track(spectrum, coherence, 64.0, 0.25, seed=1, n_band=(0.05, 1.9)),
        DEFAULT_MODAL_REGION, singular_points(system, -150.0), spectrum, coherence,
        rectangle_winding(scalar_phase(SystemMatrices(system).count_function), DEFAULT_MODAL_REGION),
    ]
    found: dict[str, object] = {}
    stack, seen = list(roots), set()
    while stack:
        obj = stack.pop()
        if id(obj) in seen:
            continue
        seen.add(id(obj))
        if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
            if type(obj).__module__.startswith("hiirs"):
                found.setdefault(type(obj).__name__, obj)
            stack.extend(getattr(obj, fl.name) for fl in dataclasses.fields(obj))
        elif isinstance(obj, (tuple, list)):
            stack.extend(obj)
        elif isinstance(obj, Mapping):
            stack.extend(obj.values())
    return found


CONSTRUCTED = (
    # elements and circuit
    "Pipeline", "Accumulator", "MotorGenerator", "Resistance", "Leakage", "Fluid", "Network", "Branch", "Shunt",
    # mechanics and system
    "MechanicalModel", "Cylinder", "StateSpace", "CoupledSystem", "Chamber",
    # configuration
    "Config", "HalfCar", "WheelStation", "CylinderSpec", "RoadSettings", "AnalysisSettings",
    "TraditionalSuspension", "Assumption",
    # results
    "FrequencyResponse", "Reduction", "EliminationPlan", "ModalAnalysis", "Mode", "Certificate", "WindingResult",
    "SingularPoint", "Rectangle", "PowerResult", "PowerSpectra", "EnergyBalance", "MotorResponse",
    "RoadTransfer", "RoadResponse", "RoadSpectrum", "IsotropicCoherence", "RoadProfile",
)


@pytest.mark.parametrize("name", CONSTRUCTED)
def test_constructed_frozen_dataclasses_reject_assignment(name):
    obj = _instances()[name]
    assert type(obj).__dataclass_params__.frozen
    for fl in dataclasses.fields(obj):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(obj, fl.name, getattr(obj, fl.name))
        with pytest.raises(dataclasses.FrozenInstanceError):
            delattr(obj, fl.name)
    with pytest.raises(dataclasses.FrozenInstanceError):
        obj.not_a_field = 1


def _public_frozen_dataclasses() -> list[type]:
    out = []
    for _, obj in _public_objects():
        if (inspect.isclass(obj) and dataclasses.is_dataclass(obj) and obj.__module__.startswith("hiirs")
                and not _skipped(obj.__module__) and obj.__dataclass_params__.frozen and obj not in out):
            out.append(obj)
    return out


@pytest.mark.parametrize("cls", _public_frozen_dataclasses(), ids=lambda c: f"{c.__module__}.{c.__qualname__}")
def test_every_public_frozen_dataclass_rejects_assignment(cls):
    """Also those not built above: no class overrides the generated ``__setattr__``."""
    obj = object.__new__(cls)
    names = [fl.name for fl in dataclasses.fields(cls)] + ["not_a_field"]
    for n in names:
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(obj, n, 0)


def _array_fields(obj, derived=()) -> dict[str, np.ndarray]:
    """Array-valued fields, and the named derived arrays (formed on first use and kept)."""
    names = [fl.name for fl in dataclasses.fields(obj)] + list(derived)
    return {n: getattr(obj, n) for n in names if isinstance(getattr(obj, n), np.ndarray)}


@pytest.mark.parametrize("name, expected", [
    ("FrequencyResponse", {"s", "displacement", "node_pressure", "branch_inlet_flow",
                           "branch_outlet_flow", "shunt_flow"}),
    ("MechanicalModel", {"mass", "damping", "stiffness", "road_stiffness", "road_damping"}),
])
def test_result_arrays_are_read_only(name, expected):
    arrays = _array_fields(_instances()[name], expected)
    assert expected <= set(arrays)
    for field_name, arr in arrays.items():
        assert arr.flags.writeable is False, f"{name}.{field_name} is writeable"
        with pytest.raises(ValueError):
            arr.flat[0] = arr.flat[0]
