"""Small array helpers shared by the modal modules."""

from __future__ import annotations

import numpy as np


def frozen(a: object, dtype: object = None) -> np.ndarray:
    """Read-only copy of ``a`` (optionally cast to ``dtype``)."""
    out = np.array(a, dtype=dtype, copy=True)
    out.setflags(write=False)
    return out


def complex_to_dict(z: complex) -> dict[str, float]:
    """``{"re": ..., "im": ...}`` of a complex number."""
    z = complex(z)
    return {"re": float(z.real), "im": float(z.imag)}
