"""--prune's decision per coefficient: it drops L_lm when its largest contribution over the
sphere, max |L_lm| max |Y_lm|, is below the threshold times the function's peak, each basis
function with its own maximum (written out here: sqrt(3 / 4 pi) for band 1, sqrt(5 / 4 pi) for
Y_20 at the poles), not the largest of them all."""

from __future__ import annotations

import math

import numpy as np

from shgen.forms.prepare import prepare


def test_each_basis_function_is_bounded_by_its_own_maximum() -> None:
    coefficients = np.zeros((9, 3))
    coefficients[0] = 1.0
    coefficients[1] = 0.05  # Y_1-1: at most 0.05 sqrt(3 / 4 pi) = 0.0244
    peak = 1.0 / (2 * math.sqrt(math.pi)) + 0.05 * math.sqrt(3 / (4 * math.pi))  # at +y
    own = 0.05 * math.sqrt(3 / (4 * math.pi)) / peak  # 0.080 of the peak
    largest = 0.05 * math.sqrt(5 / (4 * math.pi)) / peak  # 0.103 with Y_20's maximum instead
    assert own < 0.09 < largest
    assert prepare(coefficients, "sky", prune=0.09).dropped == (1,)
    assert prepare(coefficients, "sky", prune=0.07).dropped == ()
