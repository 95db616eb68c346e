"""The architecture's promises, checked on the source: one place per concept, small modules."""

from __future__ import annotations

import ast
import functools
import io
import re
import tokenize
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "hiirs"
MODULES = sorted(p for p in SRC.rglob("*.py"))
#: The half car's names may appear only where the half car is defined.
HALF_CAR_HOME = {SRC / "mechanics" / "halfcar.py", SRC / "models.py"}
HALF_CAR_LITERALS = re.compile(r"""(?<!side=)["'](y_b|theta|y_wl|y_wr|left|right|left_upper|left_lower|"""
                               r"""right_upper|right_lower)["']""")
#: Code (not prose): strip docstrings and comments before looking.
_DOC = re.compile(r'("""|\'\'\')(?:.|\n)*?\1')
MAX_LINES = 400
#: Code lines (no docstring, comment or blank line) of a function at most.
MAX_FUNCTION_LINES = 80
#: Functions allowed over the limit, as ``"package/module.py:function"``: none. An entry is a debt to split
#: by concept into named helpers; the stale check fails as soon as a listed function is short.
LONG_FUNCTIONS_ALLOWED: set[str] = set()


# Each module is read, stripped, parsed and tokenized once for all the checks of this file
# (each check reads every module: the caches make the file's run about a quarter as long).
@functools.cache
def _source(path: Path) -> str:
    return path.read_text("utf-8")


@functools.cache
def _code(path: Path) -> str:
    text = _DOC.sub("", _source(path))
    return "\n".join(line.split("#", 1)[0] for line in text.splitlines())


@functools.cache
def _tree(source: str) -> ast.Module:
    return ast.parse(source)


@functools.cache
def _code_lines(source: str) -> frozenset[int]:
    """The line numbers that hold code: not blank, not only a comment, not in a docstring."""
    tree = _tree(source)
    doc: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) \
                    and isinstance(first.value.value, str):
                doc.update(range(first.lineno, first.end_lineno + 1))
    skip = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT, tokenize.ENDMARKER}
    lines: set[int] = set()
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type not in skip:
            lines.update(range(tok.start[0], tok.end[0] + 1))
    return frozenset(lines - doc)


def _function_lengths(source: str) -> dict[str, int]:
    """Code lines of every function (methods as ``Class.method``, nested ones as ``outer.inner``)."""
    code = _code_lines(source)
    out: dict[str, int] = {}

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                name = prefix + child.name
                if not isinstance(child, ast.ClassDef):
                    out[name] = len(code.intersection(range(child.lineno, child.end_lineno + 1)))
                visit(child, name + ".")
            else:
                visit(child, prefix)

    visit(_tree(source), "")
    return out


def _long_functions(path: Path, root: Path = SRC) -> dict[str, int]:
    rel = path.relative_to(root).as_posix()
    return {f"{rel}:{name}": n for name, n in _function_lengths(_source(path)).items()
            if n > MAX_FUNCTION_LINES}


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(SRC)))
def test_module_is_small(path):
    n = len(_code_lines(_source(path)))
    assert n <= MAX_LINES, f"{path.relative_to(SRC)} has {n} code lines (limit {MAX_LINES}): split it by concept"


def test_no_function_is_long():
    found = {}
    for path in MODULES:
        found.update(_long_functions(path))
    over = {k: n for k, n in found.items() if k not in LONG_FUNCTIONS_ALLOWED}
    assert not over, (f"functions over {MAX_FUNCTION_LINES} code lines (split them by concept into named "
                      f"helpers): {over}")
    stale = LONG_FUNCTIONS_ALLOWED - set(found)
    assert not stale, f"allowed long functions that are short now (remove them from the list): {sorted(stale)}"


def test_the_length_checks_can_fail(tmp_path):
    body = "\n".join(f"    x{i} = {i}  # a comment" for i in range(MAX_FUNCTION_LINES))
    path = tmp_path / "m.py"
    path.write_text(f'"""Module."""\n\n\ndef short():\n    """Doc.\n\n    More.\n    """\n\n    return 1\n\n\n'
                    f'def long():\n    """Doc."""\n    # only a comment\n\n{body}\n    return 0\n', "utf-8")
    assert _long_functions(path, tmp_path) == {"m.py:long": MAX_FUNCTION_LINES + 2}
    assert len(_code_lines(path.read_text("utf-8"))) == 2 + MAX_FUNCTION_LINES + 2


@pytest.mark.parametrize("path", [p for p in MODULES if p not in HALF_CAR_HOME],
                         ids=lambda p: str(p.relative_to(SRC)))
def test_half_car_names_only_in_the_half_car_builder(path):
    found = sorted({m.group(0) for m in HALF_CAR_LITERALS.finditer(_code(path))})
    assert not found, f"{path.relative_to(SRC)} names half-car DOFs or struts {found}; use the model's roles and names"


def test_no_name_prefix_recognition_and_one_speed_conversion():
    from hiirs.elements import ELEMENT_TYPES

    classes = "|".join(sorted(cls.__name__ for cls in ELEMENT_TYPES.values()))
    offenders = []
    for path in MODULES:
        code = _code(path)
        if re.search(r"""startswith\(\s*["']leak_""", code) or re.search(r"""\[\s*5\s*:\s*\]""", code):
            offenders.append(f"{path.relative_to(SRC)}: leakage recognised by its name")
        if re.search(r"/\s*3\.6\b", code) and path != SRC / "road" / "speed.py":
            offenders.append(f"{path.relative_to(SRC)}: inline km/h conversion (use hiirs.road.speed.kmh_to_ms)")
        if re.search(rf"isinstance\([^)]*\b({classes})\b", code) \
                and path.parent != SRC / "elements":
            offenders.append(f"{path.relative_to(SRC)}: switches on an element class (ask its TYPE)")
    assert not offenders, "\n".join(offenders)


#: ``type(x).__name__ ==`` / ``!=`` / ``in``: a switch on a class's name (ask the object instead)
CLASS_NAME_TEST = re.compile(r"""type\((?:[^()]|\([^()]*\))*\)\.__name__\s*(==|!=|not\s+in\b|in\b)""")


def test_no_switch_on_a_class_name():
    """What an object can do is asked of it (e.g. a road input's ``compiled_forcing``), never
    read from its class's name; the pattern finds a planted switch."""
    offenders = [str(p.relative_to(SRC)) for p in MODULES if CLASS_NAME_TEST.search(_code(p))]
    assert not offenders, offenders
    assert CLASS_NAME_TEST.search("""if coef is None or type(road).__name__ != "RoadInput":""")
    assert not CLASS_NAME_TEST.search("""why.append(f"the road input {type(road).__name__} has no compiled form")""")


#: ``element_type(x).name ==`` / ``!=`` / ``in``, or the same on a class's ``TYPE``: a switch on a type name
TYPE_NAME_TEST = re.compile(r"""(element_type\((?:[^()]|\([^()]*\))*\)|\.TYPE)\.name\s*(==|!=|not\s+in\b|in\b)""")


def _type_name_literals(source: str, names) -> list[tuple[int, str]]:
    """(line, value) of every string constant equal to one of ``names``; docstrings and other bare
    string statements (prose) are not code."""
    tree = _tree(source)
    prose = {id(node.value) for node in ast.walk(tree)
             if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)}
    return sorted((node.lineno, node.value) for node in ast.walk(tree)
                  if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in names
                  and id(node) not in prose)


@pytest.mark.parametrize("path", [p for p in MODULES if SRC / "elements" not in p.parents],
                         ids=lambda p: str(p.relative_to(SRC)))
def test_element_types_are_not_named_outside_their_classes(path):
    """Outside ``elements/`` no code names an element type or compares a type's name: an analysis asks
    the element's declaration (``TYPE`` capabilities, ``time_domain_law``, ``statistical_equivalent``),
    and the configuration maps a file's ``type = "..."`` through ``ELEMENT_TYPES``."""
    from hiirs.elements import ELEMENT_TYPES

    source = _source(path)
    found = _type_name_literals(source, set(ELEMENT_TYPES))
    assert not found, f"{path.relative_to(SRC)} names element types {found}: ask the element's declaration"
    tests = [m.group(0) for m in TYPE_NAME_TEST.finditer(_code(path))]
    assert not tests, f"{path.relative_to(SRC)} switches on a type name {tests}: ask the element's declaration"


def test_the_checks_can_fail(tmp_path):
    bad = tmp_path / "m.py"
    bad.write_text('"""doc "y_b" is fine here."""\nx = "theta"  # and "left" here\nv = d / 3.6\n'
                   'i = np.searchsorted(a, v, side="right")\n', "utf-8")
    code = _code(bad)
    assert {m.group(0) for m in HALF_CAR_LITERALS.finditer(code)} == {'"theta"'}
    assert re.search(r"/\s*3\.6\b", code)


def test_the_element_type_checks_can_fail(tmp_path):
    """A planted type switch is found; prose, comments and labels that merely contain a name are not."""
    bad = tmp_path / "m.py"
    bad.write_text('"""The "accumulator" in a docstring is prose."""\n'
                   'def f(b, net):\n'
                   '    """So is "motor" here."""\n'
                   '    label = f"accumulator {b.name}"  # a "check_valve" in a comment\n'
                   '    if element_type(b.element).name == "check_valve":\n'
                   '        return label\n'
                   '    return [x for x in net.shunts if type(x).TYPE.name != kind]\n', "utf-8")
    assert _type_name_literals(bad.read_text("utf-8"), {"accumulator", "motor", "check_valve"}) == \
        [(5, "check_valve")]
    found = [m.group(2) for m in TYPE_NAME_TEST.finditer(_code(bad))]
    assert found == ["==", "!="]


def test_the_docs_table_of_element_types_is_the_declarations():
    """docs/configuration.md lists every element type with exactly its declared fields."""
    from hiirs.elements import ELEMENT_TYPES

    doc = (SRC.parents[1] / "docs" / "configuration.md").read_text("utf-8")
    rows = {m.group(1): m.group(2) for m in re.finditer(r"^\| `([a-z_]+)` \| (.+) \|$", doc, re.MULTILINE)}
    for name, cls in ELEMENT_TYPES.items():
        assert name in rows, f"element type {name!r} missing from the table in docs/configuration.md"
        listed = re.findall(r"^`([a-z_]+)`|, `([a-z_]+)`", rows[name])
        fields = [a or b for a, b in listed]
        assert fields == list(cls.TYPE.field_names), (name, fields)


def test_no_citation_of_files_the_repository_does_not_have():
    """The report and the docs cite docs/model.md for the errata, never a NOTES file."""
    root = SRC.parents[1]
    texts = [p.read_text("utf-8") for p in MODULES] + [p.read_text("utf-8") for p in (root / "docs").glob("*.md")]
    assert not any("NOTES" in t for t in texts)


#: ``2π`` written out: a conversion between Hz and rad/s belongs to the frequency grid
#: (``hiirs.numerics.grid``: ``hz_to_rad``, ``hz_to_s``, ``rad_to_hz``).
TWO_PI = re.compile(r"\b2(?:\.0)?j?\s*\*\s*(?:np|math)\.pi\b")
#: Where 2π is not a conversion of a frequency grid, with the reason.
TWO_PI_ALLOWED = {
    SRC / "numerics" / "grid.py": "the conversions themselves",
    SRC / "road" / "coherence.py": "the phase exp(-j 2π f τ) of a wheelbase delay τ",
    SRC / "road" / "wheels.py": "the same delay's phase, applied to a synthesised record",
    SRC / "elements" / "motor.py": "radians per revolution of the motor's displacement",
    SRC / "laws" / "motor.py": "radians per revolution of the motor's displacement",
    SRC / "simulation" / "inputs.py": "a sine's angular frequency and a road wave's wavenumber 2π/L",
    SRC / "laws" / "gaussian.py": "the Gaussian density's sqrt(2π)",
    SRC / "comfort" / "iso2631.py": "the corner frequencies of the ISO 2631-1 weighting filters (the standard's formula)",
    SRC / "road" / "synthesis.py": "random phases uniform on [0, 2π)",
    SRC / "modal" / "contour.py": "the 1/(2πj) of Cauchy's integral formula",
    SRC / "modal" / "certificate.py": "angle wrapping, winding numbers and a circle's parametrisation",
    SRC / "numerics" / "newton.py": "the roots of unity of a Cauchy circle",
    SRC / "numerics" / "phase.py": "angle wrapping into (-π, π]",
    SRC / "sweep" / "modal_count.py": "a winding number (total phase change / 2π)",
    SRC / "export" / "symbols.py": "the wave of a line's symbol in the circuit schematic",
}
GRID_BUILDERS = re.compile(r"^\s*def\s+(frequency_grid|log_grid)\s*\(", re.MULTILINE)


def test_two_pi_only_in_the_frequency_grid_and_justified_physics():
    offenders = [f"{p.relative_to(SRC)}: {m.group(0)!r}" for p in MODULES if p not in TWO_PI_ALLOWED
                 for m in TWO_PI.finditer(_code(p))]
    assert not offenders, "inline 2π (use hiirs.numerics.grid.hz_to_rad / hz_to_s / rad_to_hz):\n" + "\n".join(offenders)
    assert all(TWO_PI.search(_code(p)) for p in TWO_PI_ALLOWED), "an allowed site no longer needs its entry"


def test_only_the_frequency_grid_builds_frequency_grids():
    offenders = [f"{p.relative_to(SRC)}: def {m.group(1)}" for p in MODULES if p != SRC / "numerics" / "grid.py"
                 for m in GRID_BUILDERS.finditer(_code(p))]
    assert not offenders, "a grid is a hiirs.numerics.grid.FrequencyGrid:\n" + "\n".join(offenders)


def test_the_two_pi_and_grid_checks_can_fail(tmp_path):
    bad = tmp_path / "m.py"
    bad.write_text('"""2 * np.pi in a docstring is fine."""\ns = 2j * np.pi * f  # 2*np.pi here too\n'
                   'w = 2.0 *np.pi * f\nv = 2*math.pi\n\ndef log_grid(band, n):\n    pass\n', "utf-8")
    code = _code(bad)
    assert len(TWO_PI.findall(code)) == 3
    assert GRID_BUILDERS.findall(code) == ["log_grid"]
