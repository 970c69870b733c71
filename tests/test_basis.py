"""The SH basis against docs/conventions.md's table and an independent mpmath evaluation."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from conftest import unit_vectors

from shgen.basis import MAX_ORDER, check_order, flat_index
from shgen.projection import basis_matrix


def test_bands_0_to_2_match_the_conventions_table() -> None:
    d = unit_vectors(50)
    x, y, z = d.T
    # Exact forms of the constants that docs/conventions.md lists to six digits.
    c0, c1, c2 = math.sqrt(1 / (4 * math.pi)), math.sqrt(3 / (4 * math.pi)), math.sqrt(15 / (4 * math.pi))
    expected = np.stack(
        [
            c0 + 0 * x,
            c1 * y,
            c1 * z,
            c1 * x,
            c2 * x * y,
            c2 * y * z,
            math.sqrt(5 / (16 * math.pi)) * (3 * z * z - 1),
            c2 * x * z,
            math.sqrt(15 / (16 * math.pi)) * (x * x - y * y),
        ],
        axis=-1,
    )
    np.testing.assert_allclose(basis_matrix(3, d), expected, rtol=0, atol=1e-15)
    for value, listed in zip(
        (c0, c1, c2, math.sqrt(5 / (16 * math.pi)), math.sqrt(15 / (16 * math.pi))),
        (0.282095, 0.488603, 1.092548, 0.315392, 0.546274),
        strict=True,
    ):
        assert round(value, 6) == listed


def _mpmath_real_sh(l: int, m: int, d: np.ndarray) -> float:
    """Real SH from mpmath's complex Y_l^m (factorials, Condon-Shortley phase), phase removed."""
    x, y, z = (mpmath.mpf(float(v)) for v in d)
    theta = mpmath.acos(max(-1, min(1, z)))
    phi = mpmath.atan2(y, x)
    complex_y = mpmath.spherharm(l, abs(m), theta, phi) * (-1) ** abs(m)
    if m == 0:
        return float(mpmath.re(complex_y))
    part = mpmath.re(complex_y) if m > 0 else mpmath.im(complex_y)
    return float(mpmath.sqrt(2) * part)


@pytest.mark.parametrize("order", [5, 17])
def test_matches_mpmath_factorial_formula(order: int) -> None:
    mpmath.mp.dps = 40
    d = np.concatenate([unit_vectors(6, seed=3), np.eye(3), -np.eye(3)])
    values = basis_matrix(order, d)
    for l in range(order):
        for m in range(-l, l + 1):
            expected = np.array([_mpmath_real_sh(l, m, v) for v in d])
            scale = math.sqrt((2 * l + 1) / (4 * math.pi))
            np.testing.assert_allclose(values[:, flat_index(l, m)], expected, rtol=0, atol=1e-13 * scale)


def test_orthonormal_under_exact_quadrature() -> None:
    order = 9
    # Gauss-Legendre in z times uniform azimuth integrates polynomials of this degree exactly.
    nodes, weights = np.polynomial.legendre.leggauss(order + 1)
    phi = 2 * np.pi * np.arange(2 * order + 1) / (2 * order + 1)
    z = np.repeat(nodes, len(phi))
    s = np.sqrt(1 - z * z)
    azimuth = np.tile(phi, len(nodes))
    d = np.stack([s * np.cos(azimuth), s * np.sin(azimuth), z], axis=-1)
    w = np.repeat(weights, len(phi)) * (2 * np.pi / len(phi))
    y = basis_matrix(order, d)
    np.testing.assert_allclose(y.T @ (y * w[:, None]), np.eye(order * order), atol=1e-13)


def test_poles_are_exact_and_finite() -> None:
    values = basis_matrix(MAX_ORDER, np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]))
    assert np.all(np.isfinite(values))
    for l in range(MAX_ORDER):
        for m in range(-l, l + 1):
            column = values[:, flat_index(l, m)]
            if m == 0:
                np.testing.assert_allclose(
                    column, np.array([1, (-1) ** l]) * np.sqrt((2 * l + 1) / (4 * np.pi)), rtol=1e-12
                )
            else:
                assert np.all(column == 0.0)


def test_orders_beyond_support_are_refused() -> None:
    with pytest.raises(ValueError, match="beyond the supported maximum"):
        check_order(MAX_ORDER + 1)
    with pytest.raises(ValueError, match="at least 1"):
        check_order(0)
