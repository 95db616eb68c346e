"""Reference values printed in the paper (Guo et al., Micromachines 12(7):733, 2021).

These are the paper's numbers, transcribed from its Tables 2, 3 and 7 and its text, and
used only to be shown beside computed values and as calibration targets; no result of
hiirs is taken from them. Where the paper contradicts itself both values are kept.
"""

from __future__ import annotations

__all__ = ["TABLE2_EIGENVALUES", "TABLE3_MODES", "TABLE7_SPEEDS_KMH", "TABLE7_POWER_W",
           "CONCLUSION_POWER_W", "ABSTRACT_POWER_W"]

#: Table 2: approximate eigenvalues (1/s); the paper prints negative imaginary parts,
#: Table 3 gives the same values as conjugate pairs.
TABLE2_EIGENVALUES = {
    "bounce": complex(-3.7850, 8.5587),
    "roll": complex(-3.6440, 13.1938),
    "wheel hop synchronous": complex(-24.4428, 46.8497),
    "wheel hop oppositional": complex(-25.7550, 49.1905),
}

#: Table 3: natural frequency (Hz), damping ratio and mode shape
#: [y_wl, y_wr, y_b, theta] (the extraction lost some signs: "0.210.23i" is read as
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

#: Table 7: mean harvested power on a Class C road (W).
TABLE7_SPEEDS_KMH = (36.0, 72.0, 108.0)
TABLE7_POWER_W = (186.93, 417.39, 655.90)
#: The conclusion gives other values for the same cases.
CONCLUSION_POWER_W = (186.93, 416.40, 656.90)
#: The abstract.
ABSTRACT_POWER_W = (186.93, 417.40, 655.90)
