"""The equirect's column azimuths are phi = 2 pi (u - 0.5) at the column centres, as
docs/conventions.md says: strictly inside (-pi, pi), the centre column at 0 (+X). A whole turn
added or taken away looks the same on the sphere, but not in the last digits of a bake (the
second reading of the record, docs/mutation-review.md: equirect_azimuths_4 and _9)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shgen import sphere


@pytest.mark.parametrize("width", [1, 2, 3, 64, 1025, 4096])
def test_the_azimuths_are_the_column_centres_inside_one_turn(width: int) -> None:
    azimuths = sphere.equirect_azimuths(width)
    centres = [2 * math.pi * ((column + 0.5) / width - 0.5) for column in range(width)]
    assert np.all(azimuths > -math.pi) and np.all(azimuths < math.pi)
    np.testing.assert_allclose(azimuths, centres, rtol=0, atol=1e-15 * math.pi)
