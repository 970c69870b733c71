"""specular.halved, the step down a cube's mip chain: each texel of the half-size cube is the
solid-angle-weighted mean of its four, with the exact texel solid angles of tests/reference.py."""

from __future__ import annotations

import numpy as np
from reference import face_solid_angles

from shgen.specular import halved


def test_each_texel_is_the_solid_angle_weighted_mean_of_its_four() -> None:
    size = 8
    cube = np.random.default_rng(31).random((6, size, size, 3)).astype(np.float32) * 4.0
    weights = face_solid_angles(size)
    result = halved(cube)
    assert result.shape == (6, size // 2, size // 2, 3) and result.dtype == np.float32
    for face in range(6):
        for i in range(size // 2):
            for j in range(size // 2):
                block = (slice(2 * i, 2 * i + 2), slice(2 * j, 2 * j + 2))
                w = weights[block][..., None]
                expected = (cube[face][block] * w).sum(axis=(0, 1)) / w.sum()
                np.testing.assert_allclose(result[face, i, j], expected, rtol=2e-6)


def test_a_uniform_cube_stays_uniform_down_to_one_texel() -> None:
    cube = np.full((6, 16, 16, 3), 0.75, np.float32)
    cube[..., 1] = 2.0
    while cube.shape[1] > 1:
        cube = halved(cube)
        np.testing.assert_allclose(cube[..., 0], 0.75, rtol=1e-6)
        np.testing.assert_allclose(cube[..., 1], 2.0, rtol=1e-6)
    assert cube.shape == (6, 1, 1, 3)
