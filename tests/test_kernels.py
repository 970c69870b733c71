"""Lambert band factors against quadrature, and the quantities built from them."""

from __future__ import annotations

import math

import mpmath
import pytest

from shgen.kernels import lambert_band_factor, quantity_band_factor


def _clamped_cosine_factor(l: int) -> mpmath.mpf:
    """A_l = 2 pi * integral_0^1 t P_l(t) dt: the Funk-Hecke eigenvalue of max(0, cos)."""
    return 2 * mpmath.pi * mpmath.quad(lambda t: t * mpmath.legendre(l, t), [0, 1])


@pytest.mark.parametrize("l", range(17))
def test_matches_quadrature(l: int) -> None:
    mpmath.mp.dps = 30
    expected = float(_clamped_cosine_factor(l))
    assert lambert_band_factor(l) == pytest.approx(expected, rel=1e-14, abs=1e-15)


def test_listed_values_and_odd_zeros() -> None:
    assert lambert_band_factor(0) == math.pi
    assert lambert_band_factor(1) == pytest.approx(2 * math.pi / 3, rel=1e-16)
    assert lambert_band_factor(2) == pytest.approx(math.pi / 4, rel=1e-16)
    assert all(lambert_band_factor(l) == 0.0 for l in range(3, 200, 2))


def test_high_band_has_no_overflow() -> None:
    mpmath.mp.dps = 40
    l = 200
    exact = 2 * mpmath.pi * (-1) ** (l // 2 - 1) / ((l + 2) * (l - 1)) * mpmath.binomial(l, l // 2) / mpmath.mpf(2) ** l
    assert lambert_band_factor(l) == pytest.approx(float(exact), rel=1e-13)


def test_quantities() -> None:
    assert quantity_band_factor("irradiance", 2) == lambert_band_factor(2)
    assert quantity_band_factor("radiance", 2) == pytest.approx(0.25, rel=1e-16)
    assert quantity_band_factor("sky", 7) == 1.0
    with pytest.raises(ValueError, match="unknown quantity"):
        quantity_band_factor("glow", 0)
