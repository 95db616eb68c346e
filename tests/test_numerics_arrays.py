"""hiirs.numerics.arrays.check_finite_response: the one check of a frequency response's finiteness
(``hiirs frf``, ``road_transfer``, ``road_mean_powers``)."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.errors import ModelError
from hiirs.numerics.arrays import check_finite_response


@pytest.mark.parametrize("shape", [(5, 3), (5, 2, 2), (5,)])
def test_the_first_frequency_that_is_not_finite_is_named(shape):
    f = np.array([0.5, 1.0, 2.0, 4.0, 8.0])
    values = np.ones(shape, dtype=np.complex128)
    check_finite_response(values, f)                      # finite: nothing raised
    values[3] = np.nan
    values[(4,) + (0,) * (len(shape) - 1)] = np.inf
    with pytest.raises(ModelError, match=r"not finite at 4 Hz: a configuration value beyond"):
        check_finite_response(values, f)
