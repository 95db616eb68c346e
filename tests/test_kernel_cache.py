"""Numba's cache of the kernels is dropped as a whole when any kernel source changes."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from hiirs.numerics import kernel_cache as kc

ROOT = Path(kc.__file__).resolve().parents[1]


def _tree(tmp_path: Path) -> Path:
    """A copy of the kernel sources with a cached index and data file beside each."""
    root = tmp_path / "hiirs"
    for rel in kc.KERNEL_SOURCES:
        dst = root / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / rel, dst)
        cache = dst.parent / "__pycache__"
        cache.mkdir(exist_ok=True)
        for suffix in (".py311.nbi", ".py311.1.nbc"):
            (cache / f"{dst.stem}.f-10{suffix}").write_bytes(b"x")
        (cache / f"{dst.stem}.cpython-311.pyc").write_bytes(b"bytecode")
    for rel in kc.KERNEL_CONSTANTS:
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / rel, root / rel)
    return root


def _cached(root: Path) -> set:
    return {p.name for p in root.rglob("*") if p.suffix in (".nbi", ".nbc")}


def test_a_changed_source_drops_every_cached_kernel(tmp_path):
    root = _tree(tmp_path)
    stamp = root / "numerics" / "__pycache__" / "numba-kernels.sha256"
    assert kc.refresh(root, stamp) and not _cached(root)          # no stamp yet: nothing is trusted
    assert stamp.read_text().strip() == kc.sources_digest(root)
    for rel in kc.KERNEL_SOURCES:                                  # bytecode is not numba's: kept
        assert (root / rel).parent.joinpath("__pycache__", f"{Path(rel).stem}.cpython-311.pyc").exists()
    _tree(tmp_path)                                                # caches written again, sources unchanged
    assert not kc.refresh(root, stamp) and len(_cached(root)) == 2 * len(kc.KERNEL_SOURCES)
    callee = root / "numerics" / "ode" / "compiled_newton.py"
    callee.write_text(callee.read_text() + "\n# changed\n")
    assert kc.refresh(root, stamp) and not _cached(root)           # the callers' caches go too
    assert stamp.read_text().strip() == kc.sources_digest(root)
    _tree(tmp_path)
    callee.write_text(callee.read_text().replace("\n# changed\n", ""))
    assert kc.refresh(root, stamp)
    _tree(tmp_path)
    assert not kc.refresh(root, stamp) and _cached(root)
    constants = root / kc.KERNEL_CONSTANTS[0]                      # a constant the kernels bake in
    constants.write_text(constants.read_text() + "\n# changed\n")
    assert kc.refresh(root, stamp) and not _cached(root)


def test_an_unwritable_cache_is_left_alone(tmp_path, monkeypatch):
    root = _tree(tmp_path)
    stamp = root / "numerics" / "__pycache__" / "numba-kernels.sha256"

    def refuse(self, missing_ok=False):
        raise PermissionError(str(self))
    monkeypatch.setattr(Path, "unlink", refuse)
    assert not kc.refresh(root, stamp) and not stamp.exists()


def test_every_module_with_cached_kernels_is_listed_and_guarded():
    cached = {p.relative_to(ROOT).as_posix() for p in ROOT.rglob("*.py")
              if re.search(r"cache\s*=\s*True", p.read_text()) and p.name != "kernel_cache.py"}
    assert cached == set(kc.KERNEL_SOURCES)
    for rel in kc.KERNEL_SOURCES:
        text = (ROOT / rel).read_text()
        assert re.search(r"^\s*guard\(\)", text, re.M), rel
        # before the first cached kernel is defined (a cfunc compiles, and loads the cache, when defined)
        assert re.search(r"^\s*guard\(\)", text, re.M).start() < text.index("cache=True"), rel
    # a module of constants the kernels bake in: imported by a kernel source, compiles nothing itself
    for rel in kc.KERNEL_CONSTANTS:
        module = "hiirs." + rel[:-3].replace("/", ".")
        assert "cache=True" not in (ROOT / rel).read_text() and "numba" not in (ROOT / rel).read_text(), rel
        assert any(f"from {module} import" in (ROOT / k).read_text() for k in kc.KERNEL_SOURCES), rel


def test_the_engine_is_known_cached_by_its_index(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    root = tmp_path / "hiirs"
    assert not kc.engine_cached(root)
    cache = root / "numerics" / "ode" / "__pycache__"
    cache.mkdir(parents=True)
    (cache / "compiled_loop._attempt-85.py311.nbi").write_bytes(b"x")
    assert not kc.engine_cached(root)
    (cache / "compiled_loop.advance-184.py311.nbi").write_bytes(b"x")
    assert kc.engine_cached(root)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "elsewhere"))
    assert kc.engine_cached(tmp_path / "none")                    # not known: no notice


def test_the_engine_is_ready_only_when_cached_from_the_present_sources(tmp_path, monkeypatch):
    """``engine_ready`` (what ``make test`` and the suite ask before compiling once): a cache made
    of other sources is dropped first, as the first kernel's load would drop it."""
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    root, stamp = _tree(tmp_path), tmp_path / "stamp"
    loop = root / "numerics" / "ode" / "__pycache__" / "compiled_loop.advance-184.py311.nbi"
    loop.write_bytes(b"x")
    stamp.write_text("another digest\n")
    assert kc.engine_cached(root) and not kc.engine_ready(root, stamp)
    assert not loop.exists() and stamp.read_text().strip() == kc.sources_digest(root)
    loop.write_bytes(b"x")
    assert kc.engine_ready(root, stamp) and loop.exists()
