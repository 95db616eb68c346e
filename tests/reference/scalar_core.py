"""Independent scalar references of the core model, written from the paper's equations.

Everything here works at one complex frequency at a time with plain numpy (or mpmath) and
none of the vectorised machinery of ``hiirs.network.solve`` or ``hiirs.system``: the
element transfer matrices are the only piece of the package that is reused (and
``pipeline_transfer_mp`` checks those too).
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np

# ------------------------------------------------------------------ pipeline (Eq. 19)


def pipeline_transfer_mp(s: complex, pipe, *, flip: bool = False, dps: int = 40) -> np.ndarray:
    """Eq. 19 (erratum 3) with Bessel J of complex argument, in ``dps`` digits.

    ``z = i r sqrt(s/ν)``, ``b = 1 − 2 J1(z)/(z J0(z))``, ``Z_C = (ρ a / A) b^(-1/2)``,
    ``Γ = (L s / a) b^(-1/2)``. ``flip`` takes the other branch of both square roots
    (``z → −z`` and ``b^(-1/2) → −b^(-1/2)``); the matrix does not depend on it.
    """
    with mp.workdps(dps):
        s = mp.mpc(complex(s))
        rho = mp.mpf(pipe.fluid.density)
        nu = mp.mpf(pipe.fluid.dynamic_viscosity) / rho
        r = mp.mpf(pipe.inner_diameter) / 2
        area = mp.pi * r ** 2
        a0 = mp.sqrt(mp.mpf(pipe.fluid.bulk_modulus) / rho)
        a = a0 / mp.sqrt(1 + 2 * r * a0 ** 2 * rho
                         / (mp.mpf(pipe.wall_thickness) * mp.mpf(pipe.wall_modulus)))
        z = mp.mpc(0, 1) * r * mp.sqrt(s / nu)
        if flip:
            z = -z
        b = 1 - 2 * mp.besselj(1, z) / (z * mp.besselj(0, z))
        inv_sqrt_b = 1 / mp.sqrt(b)
        if flip:
            inv_sqrt_b = -inv_sqrt_b
        zc = a * rho / area * inv_sqrt_b
        gamma = mp.mpf(pipe.length) * s / a * inv_sqrt_b
        ch, sh = mp.cosh(gamma), mp.sinh(gamma)
        return np.array([[complex(ch), complex(-zc * sh)],
                         [complex(-sh / zc), complex(ch)]])


def lossless_transfer(omega: float, length: float, wave_speed: float, z0: float) -> np.ndarray:
    """Lossless line at ``s = jω``: ``[[cos, −j Z0 sin], [−j sin/Z0, cos]]`` of ``ωL/a``."""
    th = omega * length / wave_speed
    return np.array([[math.cos(th), -1j * z0 * math.sin(th)],
                     [-1j * math.sin(th) / z0, math.cos(th)]])


# ------------------------------------------------------------------ networks


def y_parameters(t: np.ndarray) -> np.ndarray:
    """2x2 admittance matrix ``[[y_ii, y_io], [y_oi, y_oo]]`` of one transfer matrix.

    Erratum 4: ``Q_in = (P_out − T11 P_in)/T12``, ``Q_out = T21 P_in + T22 Q_in``; the
    rows are the flows the inlet and the outlet node send into the element
    (``Q_in`` and ``−Q_out``).
    """
    t11, t12, t21, t22 = t[0, 0], t[0, 1], t[1, 0], t[1, 1]
    # Q_in = a P_in + b P_out
    a, b = -t11 / t12, 1.0 / t12
    # Q_out = T21 P_in + T22 (a P_in + b P_out)
    c, d = t21 + t22 * a, t22 * b
    return np.array([[a, b], [-c, -d]])


def _resolve(network, name: str) -> int:
    target = dict(network.aliases).get(name, name)
    return list(network.ports + network.nodes).index(target)


def dense_nodal(network, s: complex) -> np.ndarray:
    """Nodal admittance matrix (ports first) at one ``s``, from scalar element calls."""
    n = len(network.ports) + len(network.nodes)
    y = np.zeros((n, n), dtype=complex)
    for br in network.branches:
        t = np.asarray(br.element.transfer(np.complex128(s)), dtype=complex).reshape(2, 2)
        yp = y_parameters(t)
        idx = (_resolve(network, br.inlet), _resolve(network, br.outlet))
        for a in range(2):
            for b in range(2):
                y[idx[a], idx[b]] += yp[a, b]
    for sh in network.shunts:
        k = _resolve(network, sh.node)
        y[k, k] += complex(np.asarray(sh.element.admittance(np.complex128(s))))
    return y


def dense_port_admittance(network, s: complex) -> np.ndarray:
    """Schur complement of the internal block: ``Y_pp − Y_pi Y_ii⁻¹ Y_ip``."""
    y = dense_nodal(network, s)
    p = len(network.ports)
    ypp, ypi, yip, yii = y[:p, :p], y[:p, p:], y[p:, :p], y[p:, p:]
    if yii.size == 0:
        return ypp
    return ypp - ypi @ np.linalg.solve(yii, yip)


def dense_node_pressures(network, s: complex, port_pressures: np.ndarray) -> np.ndarray:
    """All node pressures for given port pressures (no injection at internal nodes)."""
    y = dense_nodal(network, s)
    p = len(network.ports)
    out = np.zeros(y.shape[0], dtype=complex)
    out[:p] = port_pressures
    if y.shape[0] > p:
        out[p:] = np.linalg.solve(y[p:, p:], -y[p:, :p] @ port_pressures)
    return out


# ------------------------------------------------------------------ half car (Eq. 2)


def paper_mck(ml, mr, mb, inertia, ksl, ksr, ktl, ktr, ctl, ctr, bl, br,
              csl=0.0, csr=0.0):
    """M, C, K of Eq. 2 written out entry by entry, with erratum 1 (K22 = k_sr + k_tr).

    ``csl``, ``csr`` are passive struts dampers (zero in the paper's HIIRS car); they enter
    C exactly as the springs enter K.
    """
    m = np.array([[ml, 0, 0, 0], [0, mr, 0, 0], [0, 0, mb, 0], [0, 0, 0, inertia]], float)

    def strut(kl, kr, tl, tr):
        return np.array([
            [kl + tl, 0.0, -kl, bl * kl],
            [0.0, kr + tr, -kr, -br * kr],
            [-kl, -kr, kl + kr, -bl * kl + br * kr],
            [bl * kl, -br * kr, -bl * kl + br * kr, bl ** 2 * kl + br ** 2 * kr],
        ])

    return m, strut(csl, csr, ctl, ctr), strut(ksl, ksr, ktl, ktr)


# Eq. 2 / Eq. 6 matrices (chambers 1..4 = left upper, left lower, right upper, right lower)


def paper_d1(bl: float, br: float) -> np.ndarray:
    """D1 of Eq. 1 as printed."""
    return np.array([[-1, 1, 0, 0], [0, 0, -1, 1], [1, -1, 1, -1], [-bl, bl, br, -br]], float)


def paper_d2(bl: float, br: float) -> np.ndarray:
    """D2 of Eq. 6 as printed."""
    return np.array([[1, 0, -1, bl], [1, 0, -1, bl], [0, 1, -1, -br], [0, 1, -1, -br]], float)


def paper_leakage(rl: float, rr: float) -> np.ndarray:
    """R of Eq. 6 as printed."""
    return np.array([[-1 / rl, 1 / rl, 0, 0], [-1 / rl, 1 / rl, 0, 0],
                     [0, 0, -1 / rr, 1 / rr], [0, 0, -1 / rr, 1 / rr]])


#: orientation of the chambers 1..4 (erratum 5): q_A1, q_A3 leave the upper chambers into
#: the circuit, q_A2, q_A4 enter the lower chambers from it.
SIGMA = np.diag([1.0, -1.0, 1.0, -1.0])


def paper_dynamic_stiffness(s: complex, m, c, k, areas, bl, br, port_admittance,
                            leakage=None) -> np.ndarray:
    """B(s) of Eq. 10: ``s² M + s (C − D1 A E A D2) + K``, ``E = (Z⁻¹ − R)⁻¹``.

    ``port_admittance`` is the flow injected into the circuit at chambers 1..4 per unit
    chamber pressure; in the paper's flow convention ``Z⁻¹ = diag(1, −1, 1, −1) Y``.
    ``leakage`` is the R of Eq. 6 (``None``: leakage already inside the circuit).
    """
    a = np.diag(areas)
    zinv = SIGMA @ port_admittance
    if leakage is not None:
        zinv = zinv - leakage
    e = np.linalg.inv(zinv)
    cbar = c - paper_d1(bl, br) @ a @ e @ a @ paper_d2(bl, br)
    return s * s * m + s * cbar + k


def product_y_parameters_mp(matrices, dps: int = 30) -> np.ndarray:
    """y-parameters of ``T_m ⋯ T_2 T_1`` (``matrices`` in chain order), product in ``dps`` digits.

    In double precision the product of a long chain loses a few digits to cancellation in
    ``T11/T12``; done in extended precision it is an exact reference for the given factors.
    """
    with mp.workdps(dps):
        t = mp.eye(2)
        for m in matrices:
            t = mp.matrix([[mp.mpc(complex(x)) for x in row] for row in np.asarray(m)]) * t
        t11, t12, t21, t22 = t[0, 0], t[0, 1], t[1, 0], t[1, 1]
        a, b = -t11 / t12, 1 / t12
        c, d = t21 + t22 * a, t22 * b
        return np.array([[complex(a), complex(b)], [complex(-c), complex(-d)]])
