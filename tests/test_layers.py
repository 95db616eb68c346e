"""The layers of docs/architecture.md hold on the source, deferred imports included."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

import layering

SRC = Path(__file__).resolve().parents[1] / "src" / "hiirs"
ROOT = SRC.parents[1]
#: the last layout before the layers were made true: its parts, placed as the architecture placed them
OLD_COMMIT = "45c2c7e"
OLD_PARTS = {"timedomain": layering.LAYER_OF["simulation"], "io": layering.LAYER_OF["output"],
             "plotting": layering.LAYER_OF["output"]}


def test_every_part_is_in_a_layer_and_no_import_goes_up():
    problems = layering.violations(layering.all_imports(SRC))
    assert not problems, "\n".join(problems)


def test_no_cycle_between_parts_or_modules():
    imports = layering.all_imports(SRC)
    assert layering.cycles(imports) == []
    assert layering.cycles(imports, modules=True) == []


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    src = tmp_path / "hiirs"
    for rel, text in {"__init__.py": "", **files}.items():
        path = src / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, "utf-8")
    return src


def test_a_planted_deferred_upward_import_is_found(tmp_path):
    src = _tree(tmp_path, {
        "elements/__init__.py": "",
        "elements/pipeline.py": "class Pipeline:\n    def law(self):\n"
                                "        from hiirs.simulation.simulate import simulate\n        return simulate\n",
        "simulation/__init__.py": "",
        "simulation/simulate.py": "from hiirs.elements.pipeline import Pipeline\n\ndef simulate():\n    pass\n",
    })
    imports = layering.all_imports(src)
    problems = layering.violations(imports)
    assert problems == ["hiirs.elements.pipeline:3: deferred import of hiirs.simulation.simulate from a higher "
                        "layer (simulation: layer 7 above elements: layer 3)"]
    assert layering.cycles(imports) == [["elements", "simulation", "elements"]]


def test_a_type_checking_import_is_no_edge_and_a_module_cycle_is_found(tmp_path):
    src = _tree(tmp_path, {
        "sweep/__init__.py": "",
        "sweep/a.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from hiirs.cli import main\n"
                      "def f():\n    from hiirs.sweep.b import g\n",
        "sweep/b.py": "from hiirs.sweep.a import f\n",
        "cli/__init__.py": "",
    })
    imports = layering.all_imports(src)
    assert layering.violations(imports) == []
    assert layering.cycles(imports, modules=True) == [["hiirs.sweep.a", "hiirs.sweep.b", "hiirs.sweep.a"]]


def test_an_unplaced_part_is_reported(tmp_path):
    src = _tree(tmp_path, {"extra.py": "from hiirs import errors\n", "errors.py": ""})
    assert layering.violations(layering.all_imports(src)) == [
        "hiirs.extra:1: part 'extra' is in no layer"]


def test_the_checker_fails_on_the_layout_it_replaced(tmp_path):
    """The source before the layers were made true: elements imported their laws from the
    time domain inside methods, the time domain imported the analyses."""
    git = shutil.which("git")
    if git is None or subprocess.run([git, "-C", str(ROOT), "cat-file", "-e", f"{OLD_COMMIT}^{{commit}}"],
                                     capture_output=True).returncode != 0:
        pytest.skip(f"the commit {OLD_COMMIT} is not in this clone's history")
    archive = subprocess.run([git, "-C", str(ROOT), "archive", OLD_COMMIT, "src/hiirs"],
                             capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(tmp_path)], input=archive, check=True)
    old = tmp_path / "src" / "hiirs"
    imports = layering.all_imports(old)
    problems = layering.violations(imports, {**layering.LAYER_OF, **OLD_PARTS})
    upward = [p for p in problems if "deferred import" in p and p.startswith("hiirs.elements.")]
    assert len(upward) >= 6, problems          # every element's law, imported from above
    assert any(p.startswith("hiirs.timedomain.validity") and "hiirs.analysis" in p for p in problems)
    assert any({"elements", "timedomain"} <= set(c) for c in layering.cycles(imports))
