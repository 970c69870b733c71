"""The prefilter's GGX lobe (shgen.specular) written out from Walter et al.'s distribution,
D(h) = alpha^2 / (pi ((alpha^2 - 1) cos^2 theta_h + 1)^2), with n = v = r, so that a direction
at cosine c from r has cos^2 theta_h = (1 + c) / 2, weighted by c (= n.l): the lobe, its
half-width, and the roughness of each mip."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shgen.specular import half_width, lobe_constants, lobe_weight, mip_roughness


def _ggx_times_cosine(alpha: float, c: np.ndarray) -> np.ndarray:
    cos2 = (1.0 + c) / 2.0
    d = alpha**2 / (math.pi * ((alpha**2 - 1.0) * cos2 + 1.0) ** 2)
    return np.where(c > 0.0, d * c, 0.0)


@pytest.mark.parametrize("alpha", [0.05, 0.25, 0.5, 0.75, 1.0])
def test_the_lobe_is_ggx_times_the_cosine_up_to_a_constant(alpha: float) -> None:
    c = np.linspace(1e-3, 1.0, 500)
    ratio = lobe_weight(alpha, c) / _ggx_times_cosine(alpha, c)
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-12)
    behind = np.array([-1.0, -0.5, -1e-9, 0.0])
    assert np.array_equal(lobe_weight(alpha, behind), np.zeros(4))
    a, b = lobe_constants(alpha)
    assert (a, b) == pytest.approx(((1 + alpha**2) / 2, (alpha**2 - 1) / 2), rel=1e-15, abs=1e-15)


@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.5, 0.8, 1.0])
def test_the_half_width_is_where_the_lobe_halves(alpha: float) -> None:
    # c / (a + b c)^2 = peak / 2 with peak = 1 / alpha^4: b^2 c^2 + (2ab - 2 alpha^4) c + a^2 = 0
    a, b = (1 + alpha**2) / 2, (alpha**2 - 1) / 2
    if b == 0.0:
        c = 0.5
    else:
        roots = np.roots([b * b, 2 * a * b - 2 * alpha**4, a * a]).real
        (c,) = [r for r in roots if 0.0 < r < 1.0]
    assert half_width(alpha) == pytest.approx(math.acos(c), abs=1e-12)
    assert half_width(1.0) == pytest.approx(math.pi / 3, abs=1e-12)  # 60 degrees


def test_each_mip_has_its_roughness_evenly_from_zero_to_one() -> None:
    assert mip_roughness(1) == [0.0]
    assert mip_roughness(2) == [0.0, 1.0]
    assert mip_roughness(3) == [0.0, 0.5, 1.0]
    assert mip_roughness(5) == [0.0, 0.25, 0.5, 0.75, 1.0]
