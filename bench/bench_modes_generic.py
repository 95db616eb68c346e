"""Timing of the certified eigenvalue solver on model-independent problems.

Run: ``python bench/bench_modes_generic.py``. Prints the best of ``REPEATS`` wall
times, the number of matrix evaluation points and the certificate of each case.
"""

from __future__ import annotations

import time

import numpy as np

from hiirs.modal import DEFAULT_MODAL_REGION, Rectangle, find_real_eigenvalues, solve_nep

REPEATS = 5


def half_car(copies: int = 1):
    m_w, m_b, inertia, k_t, k_s, c, b = 60.0, 1400.0, 625.0, 300e3, 80e3, 4400.0, 0.9

    def coupling(k):
        return np.array([[k, 0, -k, b * k], [0, k, -k, -b * k], [-k, -k, 2 * k, 0], [b * k, -b * k, 0, 2 * b * b * k]])

    mass = np.kron(np.eye(copies), np.diag([m_w, m_w, m_b, inertia]))
    damp = np.kron(np.diag(np.linspace(1.0, 1.5, copies)), coupling(c))
    stiff = np.kron(np.eye(copies), coupling(k_s) + np.diag([k_t, k_t, 0, 0]))
    return lambda s: s[:, None, None] ** 2 * mass + s[:, None, None] * damp + stiff


def best(fn):
    times = []
    for _ in range(REPEATS):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main() -> None:
    for copies in (1, 4):
        t, r = best(lambda: solve_nep(half_car(copies), DEFAULT_MODAL_REGION))
        print(
            f"half car x{copies} (n={4 * copies}): {t * 1e3:.1f} ms, {r.n_evaluations} points, "
            f"{r.n_boxes} boxes, expected {r.certificate.expected}, holds {r.certificate.holds}"
        )

    def lam(s):
        out = np.zeros((s.size, 2, 2), complex)
        out[:, 0, 0] = s + np.exp(-s)
        out[:, 1, 1] = np.cosh(s / 2)
        return out

    t, r = best(lambda: solve_nep(lam, Rectangle(-4.0, 1.0, 0.5, 60.0)))
    print(f"s + exp(-s), cosh(s/2): {t * 1e3:.1f} ms, {r.certificate.expected} eigenvalues, holds {r.certificate.holds}")

    def acc(s):
        return np.sin(1.0 / (s + 3.0))[:, None, None] * (s - 1.0)[:, None, None]

    t, r = best(lambda: find_real_eigenvalues(acc, (-4.0, 3.0), singular_points=[-3.0], exclusion=1e-3))
    print(f"real axis sin(1/(s+3)) (s-1): {t * 1e3:.1f} ms, {r.roots.size} roots, {r.n_grid} grid points")


if __name__ == "__main__":
    main()
