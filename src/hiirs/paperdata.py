"""Every number printed by the paper (Guo et al., Micromachines 12(7):733, 2021).

These are the paper's numbers, transcribed from its Tables 2, 3, 5, 6 and 7, its abstract,
section 3.2.2 and its conclusion, and used only to be shown beside computed values and as
calibration targets; no result of hiirs is taken from them. Where the paper contradicts
itself every value is kept. This module is the one place of these numbers:
:mod:`hiirs.analysis.paper_tables`, :mod:`hiirs.energy.table7`, :mod:`hiirs.report` and
:mod:`hiirs.calibration` read them from here.

Quantity names are those of :mod:`hiirs.outputs` (``heave_acc`` is the paper's bounce
acceleration); the mode labels are those of :mod:`hiirs.modal` (``"bounce"``, ``"roll"``,
``"wheel hop synchronous"``, ``"wheel hop oppositional"``).
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

__all__ = ["TABLE2_EIGENVALUES", "TABLE3_MODES", "TABLE3_SHAPE_ROLES", "TABLE5", "TABLE6",
           "TABLE56_QUANTITIES", "TABLE56_RMS_ROUNDING", "TABLE5_ROAD_CLASSES", "TABLE56_SPEEDS_KMH", "TABLE6_ROAD_CLASS", "REDUCTION_CLAIMS",
           "REDUCTION_TEXT_SPEED_KMH", "REDUCTION_ABSTRACT_BOUNCE_SPEED_KMH",
           "TABLE7_ROAD_CLASS", "TABLE7_SPEEDS_KMH", "TABLE7_POWER_W", "CONCLUSION_POWER_W",
           "ABSTRACT_POWER_W", "table7_inconsistency_note"]

#: Table 2: approximate eigenvalues (1/s); the paper prints negative imaginary parts,
#: Table 3 gives the same values as conjugate pairs.
TABLE2_EIGENVALUES = {
    "bounce": complex(-3.7850, 8.5587),
    "roll": complex(-3.6440, 13.1938),
    "wheel hop synchronous": complex(-24.4428, 46.8497),
    "wheel hop oppositional": complex(-25.7550, 49.1905),
}

#: Table 3: the degree of freedom of each mode-shape component, by its role in the model
#: (:data:`hiirs.mechanics.model.DOF_ROLES`): the two wheels in the model's wheel order
#: (the paper's left, then right), the body heave (bounce), the body roll.
TABLE3_SHAPE_ROLES = ("wheel", "wheel", "heave", "roll")

#: Table 3: natural frequency (Hz), damping ratio and mode shape in the order of
#: :data:`TABLE3_SHAPE_ROLES` (the extraction lost some signs: "0.210.23i" is read as
#: 0.21 − 0.23i, "0.290.18i" as 0.29 − 0.18i, "0.060.14i" as 0.06 − 0.14i).
TABLE3_MODES = {
    "bounce": {"frequency_hz": 1.49, "damping_ratio": 0.40,
               "shape": (complex(0.21, -0.23), complex(0.21, -0.23), 1, 0)},
    "roll": {"frequency_hz": 2.18, "damping_ratio": 0.27,
             "shape": (complex(-0.29, 0.18), complex(0.29, -0.18), 0, 1)},
    "wheel hop synchronous": {"frequency_hz": 8.41, "damping_ratio": 0.46,
                              "shape": (1, 1, complex(-0.02, 0.08), 0)},
    "wheel hop oppositional": {"frequency_hz": 8.84, "damping_ratio": 0.46,
                               "shape": (1, -1, 0, complex(0.06, -0.14))},
}

#: Quantities of Tables 5-6 (catalogue names, :mod:`hiirs.outputs`), in the paper's
#: column order: the "natural frequency" (acceleration-PSD peak) and the RMS
#: acceleration of body bounce and roll.
TABLE56_QUANTITIES = ("heave_acc_peak_hz", "roll_acc_peak_hz", "heave_acc_rms", "roll_acc_rms")


def _t(bp, rp, b, r) -> Mapping[str, float]:
    return MappingProxyType(dict(zip(TABLE56_QUANTITIES, (bp, rp, b, r))))


#: Road classes (ISO 8608) and speeds (km/h) of Tables 5-6.
TABLE5_ROAD_CLASSES = ("B", "C")
TABLE56_SPEEDS_KMH = (36.0, 72.0, 108.0)

#: Table 5 ("The natural frequency and RMS acceleration response of the HIIRS-equipped
#: vehicle", section 3.2.2), keyed by (ISO 8608 road class, speed in km/h).
TABLE5: Mapping[tuple[str, float], Mapping[str, float]] = MappingProxyType({
    ("B", 36.0): _t(1.48, 2.19, 0.0049, 0.0246),
    ("B", 72.0): _t(1.50, 2.19, 0.0120, 0.0614),
    ("B", 108.0): _t(1.51, 2.19, 0.0196, 0.1029),
    ("C", 36.0): _t(1.48, 2.19, 0.0109, 0.0985),
    ("C", 72.0): _t(1.50, 2.19, 0.0480, 0.2457),
    ("C", 108.0): _t(1.51, 2.19, 0.0393, 0.2059),
})

#: The road class of Table 6.
TABLE6_ROAD_CLASS = "B"

#: Table 6 ("The comparison of the natural frequency and RMS bounce/roll acceleration
#: between the HIIRS system and traditional suspension system", Class B), keyed by
#: (suspension, speed in km/h). Its HIIRS rows repeat the Class-B rows of Table 5.
TABLE6: Mapping[tuple[str, float], Mapping[str, float]] = MappingProxyType({
    ("hiirs", 36.0): _t(1.48, 2.19, 0.0049, 0.0246),
    ("hiirs", 72.0): _t(1.50, 2.19, 0.0120, 0.0614),
    ("hiirs", 108.0): _t(1.51, 2.19, 0.0196, 0.1029),
    ("traditional", 36.0): _t(1.48, 2.04, 0.0139, 0.0276),
    ("traditional", 72.0): _t(1.48, 2.04, 0.0342, 0.0690),
    ("traditional", 108.0): _t(1.48, 2.04, 0.0554, 0.1150),
})

#: Half a unit of the last printed digit of the RMS values of Tables 5-6.
TABLE56_RMS_ROUNDING = 0.5e-4

#: Reductions (%) of RMS bounce / roll acceleration claimed in the text, by where.
REDUCTION_CLAIMS: Mapping[str, tuple[float, float]] = MappingProxyType({
    "abstract": (64.62, 11.21),
    "section 3.2.2 and conclusion (72 km/h, Class B)": (64.91, 12.38),
})
#: The speed (km/h) of the reductions quoted in section 3.2.2 and the conclusion.
REDUCTION_TEXT_SPEED_KMH = 72.0
#: The speed (km/h) at which Table 6 gives the abstract's bounce reduction.
REDUCTION_ABSTRACT_BOUNCE_SPEED_KMH = 108.0

#: Table 7: mean harvested power (W) on this ISO 8608 road class at these speeds (km/h).
TABLE7_ROAD_CLASS = "C"
TABLE7_SPEEDS_KMH = (36.0, 72.0, 108.0)
TABLE7_POWER_W = (186.93, 417.39, 655.90)
#: The conclusion gives other values for the same cases.
CONCLUSION_POWER_W = (186.93, 416.40, 656.90)
#: The abstract.
ABSTRACT_POWER_W = (186.93, 417.40, 655.90)


def table7_inconsistency_note() -> str:
    """Where the conclusion and the abstract contradict Table 7, in words.

    Returns
    -------
    str
        ``"the paper's conclusion gives 416.40/656.90 W where its Table 7 gives
        417.39/655.90 W (abstract: 417.40 W)"`` for the transcribed values.
    """
    k = [i for i, (t, c) in enumerate(zip(TABLE7_POWER_W, CONCLUSION_POWER_W)) if t != c]
    a = [i for i, (t, c) in enumerate(zip(TABLE7_POWER_W, ABSTRACT_POWER_W)) if t != c]
    con = "/".join(f"{CONCLUSION_POWER_W[i]:.2f}" for i in k)
    tab = "/".join(f"{TABLE7_POWER_W[i]:.2f}" for i in k)
    abst = "/".join(f"{ABSTRACT_POWER_W[i]:.2f}" for i in a)
    return (f"the paper's conclusion gives {con} W where its Table 7 gives {tab} W"
            + (f" (abstract: {abst} W)" if a else ""))
