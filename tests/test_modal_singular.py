"""The singular points of a system on the negative real axis, merged over its elements."""

from __future__ import annotations

import pytest

from hiirs.config import build_system, load_config
from hiirs.modal.singular import singular_points


def _merged_pairwise(system, s_min):
    """The merge as first written: every point against every kept point of its kind (O(n²))."""
    net = system.network
    raw = []
    for name, element in [(b.name, b.element) for b in net.branches] + [(sh.name, sh.element) for sh in net.shunts]:
        raw += [(float(p.s), p.kind, name) for p in element.singular_points(s_min)]
    raw.sort(key=lambda t: (-t[0], t[1]))
    out = []
    for s, kind, name in raw:
        for item in out:
            if item[1] == kind and abs(item[0] - s) <= 1e-12 * max(abs(s), 1.0):
                if name not in item[2]:
                    item[2].append(name)
                break
        else:
            out.append([s, kind, [name]])
    return [(s, kind, ", ".join(names)) for s, kind, names in out]


@pytest.mark.parametrize("preset", ["paper", "roll_plane_his", "full_car_hiirs"])
def test_merge_equals_the_pairwise_one(preset):
    system = build_system(load_config(preset))
    got = [(p.s, p.kind, p.source) for p in singular_points(system, -2e4)]
    assert got == _merged_pairwise(system, -2e4)
    assert len(got) > 50          # many lines' Bessel zeros, several elements sharing each
    assert any(", " in source for _, _, source in got)
