"""Results of the modal analysis of a coupled system (:func:`hiirs.modal.modal_analysis`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hiirs.errors import ModelError
from hiirs.modal._arrays import complex_to_dict
from hiirs.modal.certificate import Certificate
from hiirs.modal.labels import base_label
from hiirs.modal.modes import Mode
from hiirs.modal.region import Rectangle
from hiirs.modal.singular import SingularPoint

__all__ = ["ModalAnalysis", "RealEigenvalue"]


@dataclass(frozen=True)
class RealEigenvalue:
    """A real (overdamped) eigenvalue.

    Attributes
    ----------
    s : float
        1/s (negative: a decaying motion ``exp(s t)``).
    residual : float
        Relative residual of the scaled augmented matrix (of ``B`` without a network).
    mechanical_fraction : float
        ``||y|| / ||[y; p/sigma]||`` of its eigenvector (1 without a network).
    kind : str
        ``"vehicle"`` or ``"hydraulic"``.
    """

    s: float
    residual: float
    mechanical_fraction: float
    kind: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"s": float(self.s), "residual": float(self.residual),
                "mechanical_fraction": float(self.mechanical_fraction), "kind": self.kind,
                "time_constant_s": float(-1.0 / self.s) if self.s != 0 else math.inf}


@dataclass(frozen=True)
class ModalAnalysis:
    """Result of :func:`modal_analysis`.

    Attributes
    ----------
    modes : tuple of Mode
        Vehicle modes inside the (possibly moved) region, sorted by frequency; shapes
        are the mechanical DOFs scaled so that the largest component is 1 (Table 3).
    residuals : numpy.ndarray, shape (len(modes),)
        Relative residuals of ``B(s) v = 0`` (definition in :mod:`hiirs.modal.refine`).
    mechanical_fractions : numpy.ndarray, shape (len(modes),)
    hydraulic_modes : tuple of Mode
        Eigenvalues in the region whose eigenvector has a negligible mechanical part;
        shapes are the node pressures (``dof_names`` = node names), label ``"hydraulic"``.
    hydraulic_residuals, hydraulic_fractions : numpy.ndarray
    real_eigenvalues : tuple of RealEigenvalue
        Sign changes of ``det A`` on ``real_interval`` outside the excluded neighbourhoods.
    real_poles : numpy.ndarray
        Sign changes through infinity found on the real interval (not eigenvalues).
    singular_points : tuple of SingularPoint
        Singular points of the matrices on ``real_interval``.
    excluded : numpy.ndarray, shape (m, 2)
        Excluded neighbourhoods ``[lo, hi]`` of the real-axis search.
    certificate : Certificate
        Argument-principle count of the complex eigenvalues (``det A`` with a network,
        ``det B`` without).
    method : str
        ``"stiffness"`` (Beyn/Newton on ``B``, certificate on ``det A``),
        ``"augmented"`` (everything on the scaled augmented matrix, after the fast path
        failed to certify) or ``"polynomial"`` (no network: ``B`` is quadratic).
    region : Rectangle
    real_interval : (float, float)
    notes : tuple of str
    rigorous : RigorousCertificate or None
        The ball-arithmetic proof (:mod:`hiirs.modal.rigorous`) when requested.
    real_certificate : RealCertificate or None
        Whether ``real_eigenvalues`` is complete: the argument principle on a thin box
        around each segment of ``real_interval`` between the excluded neighbourhoods
        (:mod:`hiirs.modal.realcert`); None when the real axis was not searched.
    """

    modes: tuple[Mode, ...]
    residuals: np.ndarray
    mechanical_fractions: np.ndarray
    hydraulic_modes: tuple[Mode, ...]
    hydraulic_residuals: np.ndarray
    hydraulic_fractions: np.ndarray
    real_eigenvalues: tuple[RealEigenvalue, ...]
    real_poles: np.ndarray
    singular_points: tuple[SingularPoint, ...]
    excluded: np.ndarray
    certificate: Certificate
    method: str
    region: Rectangle
    real_interval: tuple[float, float]
    notes: tuple[str, ...] = ()
    rigorous: object | None = None
    real_certificate: object | None = None

    @property
    def holds(self) -> bool:
        """Whether the certificate holds."""
        return bool(self.certificate.holds)

    @property
    def real_certified(self) -> bool | None:
        """Whether the real list is certified complete (None when the real axis was not searched)."""
        return None if self.real_certificate is None else bool(self.real_certificate.certified)

    @property
    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of the vehicle modes, complex ``(len(modes),)``."""
        return np.array([m.eigenvalue for m in self.modes], dtype=complex)

    def mode(self, label: str) -> Mode:
        """The vehicle mode with a given label, or of that base label the lowest in frequency.

        Parameters
        ----------
        label : str
            :attr:`Mode.label` (``"bounce"``, ``"roll"``, …); a base label (``"roll"``)
            names ``"roll (1)"`` where the label repeats (:func:`~hiirs.modal.labels.base_label`).

        Returns
        -------
        Mode

        Raises
        ------
        ModelError
            If no vehicle mode has that label.
        """
        for m in self.modes:
            if m.label == label:
                return m
        repeats = sorted((m for m in self.modes if base_label(m.label) == label), key=lambda m: m.frequency_hz)
        if repeats:
            return repeats[0]
        raise ModelError(f"no mode labelled {label!r}; found {[m.label for m in self.modes]}")

    def to_dataframe(self):
        """The vehicle and hydraulic modes as a table (needs ``pip install hiirs[io]``).

        Returns
        -------
        pandas.DataFrame
            One row per mode: ``kind`` (vehicle or hydraulic), ``label``, ``eigenvalue``
            (complex, 1/s), ``frequency_hz``, ``damping_ratio``, ``multiplicity``,
            ``residual``, ``mechanical_fraction``; ``attrs["units"]`` gives each column's unit
            and ``attrs["certificate"]`` whether the count holds.
        """
        from hiirs.output.frames import require

        pd = require("pandas", "ModalAnalysis.to_dataframe()")
        rows = [("vehicle", m, r, f) for m, r, f in zip(self.modes, self.residuals, self.mechanical_fractions)]
        rows += [("hydraulic", m, r, f) for m, r, f in
                 zip(self.hydraulic_modes, self.hydraulic_residuals, self.hydraulic_fractions)]
        df = pd.DataFrame({
            "kind": [k for k, _, _, _ in rows],
            "label": [m.label for _, m, _, _ in rows],
            "eigenvalue": [complex(m.eigenvalue) for _, m, _, _ in rows],
            "frequency_hz": [float(m.frequency_hz) for _, m, _, _ in rows],
            "damping_ratio": [float(m.damping_ratio) for _, m, _, _ in rows],
            "multiplicity": [int(m.multiplicity) for _, m, _, _ in rows],
            "residual": [float(r) for _, _, r, _ in rows],
            "mechanical_fraction": [float(f) for _, _, _, f in rows],
        })
        df.attrs["units"] = {"eigenvalue": "1/s", "frequency_hz": "Hz", "damping_ratio": "1",
                             "multiplicity": "1", "residual": "1", "mechanical_fraction": "1"}
        df.attrs["certificate"] = bool(self.holds)
        return df

    def _repr_html_(self) -> str:
        """The modes (label, eigenvalue, frequency, damping) and the certificate."""
        from hiirs.output import html

        c = self.certificate
        rows = [(m.label, f"{m.eigenvalue.real:.4f} {m.eigenvalue.imag:+.4f}i", m.frequency_hz, m.damping_ratio)
                for m in self.modes]
        rows += [(f"hydraulic: {m.label}", f"{m.eigenvalue.real:.4f} {m.eigenvalue.imag:+.4f}i", m.frequency_hz,
                  m.damping_ratio) for m in self.hydraulic_modes]
        verdict = (f"certificate {'holds' if c.holds else 'DOES NOT HOLD'}: {c.found} of {c.expected} "
                   f"eigenvalues in the contour ({self.method}); {len(self.real_eigenvalues)} real eigenvalues "
                   f"({'not searched' if self.real_certificate is None else self.real_certificate.note}), "
                   f"{len(self.singular_points)} singular points excluded")
        return html.block("Modal analysis",
                          html.table(rows, header=("mode", "eigenvalue [1/s]", "f_n [Hz]", "zeta [1]"),
                                     caption=verdict))

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""

        def mode_dict(m: Mode, res: float, frac: float) -> dict[str, object]:
            return {
                "label": m.label,
                "eigenvalue": complex_to_dict(m.eigenvalue),
                "frequency_hz": float(m.frequency_hz),
                "damping_ratio": float(m.damping_ratio),
                "shape": {name: complex_to_dict(z) for name, z in zip(m.dof_names, m.shape)},
                "multiplicity": int(m.multiplicity),
                "residual": float(res),
                "mechanical_fraction": float(frac),
            }

        c = self.certificate
        return {
            "modes": [mode_dict(m, r, f) for m, r, f in zip(self.modes, self.residuals, self.mechanical_fractions)],
            "hydraulic_modes": [mode_dict(m, r, f) for m, r, f in
                                zip(self.hydraulic_modes, self.hydraulic_residuals, self.hydraulic_fractions)],
            "real_eigenvalues": [r.to_dict() for r in self.real_eigenvalues],
            "real_poles": [float(x) for x in self.real_poles],
            "singular_points": [p.to_dict() for p in self.singular_points],
            "excluded": [[float(a), float(b)] for a, b in self.excluded],
            "certificate": {
                "expected": int(c.expected),
                "found": int(c.found),
                "holds": bool(c.holds),
                "moved": bool(c.moved),
                "note": c.note,
                "contour": c.contour.to_dict(),
                "winding": int(c.winding),
                "poles_inside": int(c.poles_inside),
            },
            "method": self.method,
            "region": self.region.to_dict(),
            "real_interval": [float(self.real_interval[0]), float(self.real_interval[1])],
            "notes": list(self.notes),
        } | ({} if self.rigorous is None else {"rigorous": self.rigorous.to_dict()}) | (
            {} if self.real_certificate is None else {"real_certificate": self.real_certificate.to_dict()})

