"""An equirect row's texel solid angle, (2 pi / W)(sin b_top - sin b_bottom), to a few units in
the last place of its exact value (mpmath at 50 digits), polar rows included: the product form
alone left a 2048-row map's polar rows 1268 units off, from the cosine of an angle near pi/2."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

from shgen import sphere


@pytest.mark.parametrize("height", [1, 2, 3, 7, 32, 100, 511, 2048])
def test_each_rows_solid_angle_is_exact_to_a_few_units_in_the_last_place(height: int) -> None:
    width = 2 * height
    got = sphere.equirect_row_solid_angles(height, width)
    with mpmath.workdps(50):
        exact = []
        for row in range(height):
            top = mpmath.pi * (mpmath.mpf(1) / 2 - mpmath.mpf(row) / height)
            bottom = mpmath.pi * (mpmath.mpf(1) / 2 - mpmath.mpf(row + 1) / height)
            exact.append(float(2 * mpmath.pi / width * (mpmath.sin(top) - mpmath.sin(bottom))))
    exact_values = np.array(exact)
    assert np.all(np.abs(got - exact_values) <= 4 * np.spacing(exact_values)), height
