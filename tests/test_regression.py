"""Every number of the reproduction report equals the stored 0.1 results (tests/data/README.md)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest


STORED = Path(__file__).parent / "data" / "results_v0.1.json"
RTOL = 1e-10
#: Leaves whose value is rounding noise by definition: eigen-residuals (~1e-16, a
#: "residual" below 1e-12 need only stay below 1e-12) and the
#: components of mode shapes that are zero by symmetry (below 1e-12 of the shape's unit
#: entry, so any absolute difference there is noise too).
NOISE_KEYS = ("residual",)
ATOL_SHAPE = 1e-12
#: Names changed since 0.1 (one name per quantity, those of hiirs.outputs): applied to every
#: key and every string value of the STORED results before comparing, so that a rename is
#: visible here while every number is still compared (tests/data/README.md).
RENAMED = {
    # FRF section: peak keys built from the catalogue, not from DOF names
    "HIIRS_y_b_peak_hz": "HIIRS_heave_acc_peak_hz",
    "HIIRS_theta_peak_hz": "HIIRS_roll_acc_peak_hz",
    "traditional_y_b_peak_hz": "traditional_heave_acc_peak_hz",
    "traditional_theta_peak_hz": "traditional_roll_acc_peak_hz",
    # Tables 5 and 6 (quantity column)
    "bounce_peak_hz": "heave_acc_peak_hz",
    "roll_peak_hz": "roll_acc_peak_hz",
    "bounce_rms": "heave_acc_rms",
    "roll_rms": "roll_acc_rms",
    "bounce_rms_C/B": "heave_acc_rms_C/B",
    "roll_rms_C/B": "roll_acc_rms_C/B",
    "bounce_rms_reduction_pct": "heave_acc_rms_reduction_pct",
    "roll_rms_reduction_pct": "roll_acc_rms_reduction_pct",
    # Table 7 (quantity column)
    "harvested power": "harvested_power",
    # sensitivity metrics (keys and the metric column)
    "bounce_rms_reduction": "heave_acc_rms_reduction",
    "roll_rms_reduction": "roll_acc_rms_reduction",
    "power_c108_w": "harvested_power",
    "max_power_c108_w": "max_harvested_power",
    # one spelling of units in every output (hiirs.output.unit_text)
    "Pa*s/m**3": "Pa*s/m^3",
}
#: Real eigenvalues that the real axis's completeness count found since 0.1, where the
#: 0.1 grid saw none (a close pair, 6.3e-5 1/s apart): taken out of the new list before
#: comparing, so that every stored root is still compared in order, and each must be found
#: exactly once (tests/data/README.md).
ADDED_REAL_ROOTS = {("modes", "numbers", "hiirs", "real_eigenvalues"): (-63.74902516277542, -63.7489625422155)}


def _without_added_roots(sections):
    """The new results with the roots of :data:`ADDED_REAL_ROOTS` taken out of their lists."""
    out = json.loads(json.dumps(sections))
    for path, roots in ADDED_REAL_ROOTS.items():
        parent = out
        for key in path[:-1]:
            parent = parent[key]
        kept = list(parent[path[-1]])
        for root in roots:
            hits = [r for r in kept if _same(("s",), root, r["s"])]
            assert len(hits) == 1, f"{'/'.join(path)}: the added root {root!r} found {len(hits)} times"
            kept.remove(hits[0])
        parent[path[-1]] = kept
    return out


def _renamed(obj):
    """``obj`` with :data:`RENAMED` applied to every key and string value."""
    if isinstance(obj, dict):
        out = {RENAMED.get(k, k): _renamed(v) for k, v in obj.items()}
        assert len(out) == len(obj), f"renaming merges keys of {sorted(obj)}"
        return out
    if isinstance(obj, list):
        return [_renamed(v) for v in obj]
    if isinstance(obj, str):
        return RENAMED.get(obj, obj)
    return obj


def _leaves(obj, path=()):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _leaves(v, path + (str(k),))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _leaves(v, path + (str(i),))
    else:
        yield path, obj


def _same(path, old, new) -> bool:
    if isinstance(old, bool) or not isinstance(old, (int, float)):
        return old == new
    if isinstance(new, bool) or not isinstance(new, (int, float)):
        return False
    if path[-1] in NOISE_KEYS and abs(old) < 1e-12:
        return math.isfinite(new) and abs(new) < 1e-12
    if math.isnan(old):
        return math.isnan(new)
    atol = ATOL_SHAPE if "shape" in path else 0.0
    return abs(new - old) <= RTOL * max(abs(old), abs(new)) + atol


@pytest.fixture(scope="module")
def results(reproduced_report):
    """The results of ``hiirs reproduce --out DIR --quiet`` (the session's shared run)."""
    return json.loads((reproduced_report / "results.json").read_text("utf-8"))


def test_every_stored_number_unchanged(results):
    old = dict(_leaves(_renamed(json.loads(STORED.read_text("utf-8"))["sections"])))
    new = dict(_leaves(_without_added_roots(results["sections"])))
    missing = sorted("/".join(p) for p in old if p not in new)
    assert not missing, f"{len(missing)} stored values no longer produced, e.g. {missing[:5]}"
    changed = ["/".join(p) + f": {old[p]!r} -> {new[p]!r}" for p in old if not _same(p, old[p], new[p])]
    assert not changed, f"{len(changed)} values changed, e.g. {changed[:5]}"


def test_renaming_is_explicit():
    """Renaming touches keys and whole string values only, never numbers or other text."""
    stored = {"bounce_rms": 1.5, "rows": [{"quantity": "bounce_rms", "note": "bounce_rms here"}]}
    assert _renamed(stored) == {"heave_acc_rms": 1.5,
                                "rows": [{"quantity": "heave_acc_rms", "note": "bounce_rms here"}]}
    with pytest.raises(AssertionError):  # two keys of one mapping may not become one
        _renamed({"bounce_rms": 1.0, "heave_acc_rms": 2.0})


def test_added_roots_are_taken_out_once():
    key = next(iter(ADDED_REAL_ROOTS))
    roots = ADDED_REAL_ROOTS[key]
    sections = {key[0]: {key[1]: {key[2]: {key[3]: [{"s": -1.0}, {"s": roots[0]}, {"s": roots[1]}]}}}}
    assert _without_added_roots(sections)[key[0]][key[1]][key[2]][key[3]] == [{"s": -1.0}]
    sections[key[0]][key[1]][key[2]][key[3]].pop()
    with pytest.raises(AssertionError, match="found 0 times"):
        _without_added_roots(sections)


def test_comparison_is_strict():
    """The comparison itself catches a change at 1e-9 relative and a lost key."""
    assert _same(("x",), 1.0, 1.0 + 5e-11)
    assert not _same(("x",), 1.0, 1.0 + 1e-9)
    assert not _same(("x",), 1.0, "1.0")
    assert not _same(("residual",), 1e-16, 1e-3)
    assert not _same(("residual",), 0.16, 0.16 + 1e-9)
    assert _same(("shape", "theta", "re"), 3e-16, -4e-16)
    assert not _same(("shape", "theta", "re"), 0.2, 0.2 + 1e-9)
