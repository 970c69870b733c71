"""The ground truth every measured error is taken against: irradiance summed over every texel,
E(n) = sum L max(0, n . w) dOmega, against tests/reference.py's own sum, for an equirect map and a
cube map large enough to need several blocks of texels."""

from __future__ import annotations

import numpy as np
import pytest
import reference

from shgen.layouts import CubeMap, Equirect
from shgen.projection import texel_irradiance


@pytest.mark.parametrize("layout", ["equirect", "cube"])
def test_texel_irradiance_is_the_brute_force_sum(layout: str) -> None:
    rng = np.random.default_rng(12)
    normals = reference.fibonacci(40)
    if layout == "equirect":
        pixels = rng.uniform(0.0, 3.0, (128, 320, 3)).astype(np.float32)  # 40960 texels: two blocks
        environment = Equirect(pixels)
        expected = reference.brute_force_irradiance(pixels, normals)
    else:
        faces = [rng.uniform(0.0, 3.0, (80, 80, 3)).astype(np.float32) for _ in range(6)]
        environment = CubeMap(tuple(faces))
        expected = reference.brute_force_irradiance(faces, normals)
    assert np.allclose(texel_irradiance(environment, normals), expected, rtol=1e-12, atol=0)
