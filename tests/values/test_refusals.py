"""The maths layer's refusals, word for word: they reach users of the Python API as they are."""

from __future__ import annotations

import pytest

from shgen.basis import order_of
from shgen.kernels import lambert_band_factor, quantity_band_factor


@pytest.mark.parametrize("count", [0, 2, 5, 15, 17])
def test_a_count_that_is_no_square_of_an_order_is_refused(count: int) -> None:
    with pytest.raises(ValueError) as refused:
        order_of(count)
    assert str(refused.value) == f"{count} coefficients is not a square number N*N"
    assert order_of(1) == 1 and order_of(16) == 4


def test_kernel_refusals() -> None:
    with pytest.raises(ValueError) as negative:
        lambert_band_factor(-1)
    assert str(negative.value) == "band index must be non-negative"
    with pytest.raises(ValueError) as unknown:
        quantity_band_factor("glow", 0)
    assert str(unknown.value) == "unknown quantity 'glow'; expected one of radiance, irradiance, sky"
