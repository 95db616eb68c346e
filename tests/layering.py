"""The package's import graph, deferred imports included, read from the source (no import runs)."""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

#: the layers of docs/architecture.md, bottom up: a part may import its own layer or a lower one
LAYERS: tuple[tuple[str, ...], ...] = (
    ("hiirs", "errors", "paperdata", "defaults"),
    ("numerics", "spectra"),
    ("laws",),
    ("elements",),
    ("network", "mechanics", "road", "comfort", "output", "outputs", "tables"),
    ("system",),
    ("config", "energy", "modal", "models"),
    ("simulation",),
    ("analysis", "statlin", "export"),
    ("sweep", "calibration", "optimise", "report", "explore", "cli"),
)
LAYER_OF = {part: i for i, parts in enumerate(LAYERS) for part in parts}


@dataclass(frozen=True)
class Import:
    """One import of a hiirs module by another."""

    source: str        # importing module, dotted
    target: str        # imported module, dotted
    line: int
    deferred: bool     # inside a function or class body

    @property
    def edge(self) -> tuple[str, str]:
        return part_of(self.source), part_of(self.target)


def part_of(module: str) -> str:
    """The package part (``hiirs.x.y`` → ``x``; the root package is ``hiirs``)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "hiirs"


def module_name(src: Path, path: Path) -> str:
    rel = path.relative_to(src.parent).with_suffix("")
    parts = list(rel.parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _resolve(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or \
        (isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def modules_of(src: Path) -> set[str]:
    """Every module and package below ``src``, dotted."""
    return {module_name(src, p) for p in src.rglob("*.py")}


def imports_of(src: Path, path: Path, modules: set[str] | None = None) -> list[Import]:
    """Every import of a hiirs module in one file, each marked deferred or not."""
    modules = modules_of(src) if modules is None else modules
    module = module_name(src, path)
    tree = ast.parse(path.read_text("utf-8"))
    found: list[Import] = []

    def visit(node: ast.AST, deferred: bool) -> None:
        for child in ast.iter_child_nodes(node):
            inner = deferred or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda))
            if isinstance(child, ast.If) and _type_checking(child.test):
                continue                      # never runs: not an edge of the graph
            if isinstance(child, ast.Import):
                targets = [a.name for a in child.names]
            elif isinstance(child, ast.ImportFrom):
                base = _resolve(child, module, path.name == "__init__.py")
                # ``from hiirs.x import y``: the submodule y where there is one
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in child.names]
            else:
                visit(child, inner)
                continue
            found.extend(Import(module, t, child.lineno, deferred) for t in targets
                         if t == "hiirs" or t.startswith("hiirs."))
    visit(tree, False)
    return found


def all_imports(src: Path) -> list[Import]:
    """Every import of a hiirs module below ``src`` (``TYPE_CHECKING`` blocks left out)."""
    modules = modules_of(src)
    return [imp for path in sorted(src.rglob("*.py")) for imp in imports_of(src, path, modules)]


def violations(imports: list[Import], layer_of: dict[str, int] | None = None) -> list[str]:
    """Imports that go to a higher layer, or parts that no layer names."""
    layer_of = LAYER_OF if layer_of is None else layer_of
    out = []
    for imp in imports:
        a, b = imp.edge
        if a not in layer_of or b not in layer_of:
            out.append(f"{imp.source}:{imp.line}: part {a if a not in LAYER_OF else b!r} is in no layer")
        elif layer_of[b] > layer_of[a]:
            kind = "deferred import" if imp.deferred else "import"
            out.append(f"{imp.source}:{imp.line}: {kind} of {imp.target} from a higher layer "
                       f"({b}: layer {layer_of[b]} above {a}: layer {layer_of[a]})")
    return out


def cycles(imports: list[Import], modules: bool = False) -> list[list[str]]:
    """Cycles in the graph of parts, or of modules (deferred imports included).

    A package's ``__init__`` importing its own modules is not an edge of the module
    graph (it re-exports them; the modules never need it).
    """
    graph: dict[str, set[str]] = {}
    for imp in imports:
        a, b = (imp.source, imp.target) if modules else imp.edge
        if modules and a.startswith(b + "."):
            b = a                              # a module importing its own package's names
        if a != b:
            graph.setdefault(a, set()).add(b)
    found, state = [], {}

    def walk(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                found.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                walk(nxt, stack + [nxt])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            walk(node, [node])
    return found
