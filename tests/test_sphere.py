"""Texel directions and solid angles against docs/conventions.md and independent integration."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

from shgen import sphere


@pytest.mark.parametrize(("height", "width"), [(8, 16), (512, 1024), (1000, 2000)])
def test_equirect_solid_angles_sum_to_four_pi(height: int, width: int) -> None:
    total = math.fsum(sphere.equirect_row_solid_angles(height, width) * width)
    assert total == pytest.approx(4 * math.pi, rel=1e-14)


def test_equirect_directions_follow_conventions() -> None:
    h, w = 64, 128
    d = sphere.equirect_directions(h, w)
    assert d[0, :, 1].min() > 0.99  # the top row looks at +Y
    centre = d[h // 2 - 1 : h // 2 + 1, w // 2 - 1 : w // 2 + 1].mean(axis=(0, 1))
    np.testing.assert_allclose(centre / np.linalg.norm(centre), [1, 0, 0], atol=1e-3)
    quarter = d[h // 2 - 1 : h // 2 + 1, 3 * w // 4 - 1 : 3 * w // 4 + 1].mean(axis=(0, 1))
    np.testing.assert_allclose(quarter / np.linalg.norm(quarter), [0, 0, 1], atol=1e-3)
    np.testing.assert_allclose(np.linalg.norm(d, axis=-1), 1.0, atol=1e-15)


@pytest.mark.parametrize("size", [1, 2, 32, 255])
def test_cube_solid_angles_sum_to_four_pi(size: int) -> None:
    total = 6 * math.fsum(sphere.cube_texel_solid_angles(size).ravel())
    assert total == pytest.approx(4 * math.pi, rel=0, abs=1e-13)


def test_cube_texel_solid_angle_against_direct_integration() -> None:
    mpmath.mp.dps = 30
    size = 16
    angles = sphere.cube_texel_solid_angles(size)
    for row, column in [(0, 0), (3, 11), (7, 8)]:
        a0, a1 = 2 * column / size - 1, 2 * (column + 1) / size - 1
        b0, b1 = 2 * row / size - 1, 2 * (row + 1) / size - 1
        exact = mpmath.quad(lambda a, b: (1 + a * a + b * b) ** -1.5, [a0, a1], [b0, b1])
        assert angles[row, column] == pytest.approx(float(exact), rel=1e-13)


def test_cube_corner_texel_of_a_large_face_is_exact() -> None:
    mpmath.mp.dps = 40
    size = 4096
    edges = 2.0 * np.arange(3) / size - 1.0  # the first two texels' edges of a 4096 face
    corner = float(sphere.face_rectangle_solid_angles(edges, edges)[0, 0])

    def area(a: float, b: float) -> mpmath.mpf:
        return mpmath.atan2(a * b, mpmath.sqrt(a * a + b * b + 1))

    edge0, edge1 = mpmath.mpf(-1), mpmath.mpf(-1) + mpmath.mpf(2) / size
    exact = area(edge1, edge1) - area(edge0, edge1) - area(edge1, edge0) + area(edge0, edge0)
    assert corner == pytest.approx(float(exact), rel=1e-12)


FACE_CENTRES = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
# Direction of the top-left texel's corner, (a, b) = (-1, -1), from the OpenGL table.
FACE_TOP_LEFT = [(1, 1, 1), (-1, 1, -1), (-1, 1, -1), (-1, -1, 1), (-1, 1, 1), (1, 1, -1)]


@pytest.mark.parametrize("face", range(6))
def test_cube_face_orientation(face: int) -> None:
    d = sphere.cube_face_directions(2, face)
    np.testing.assert_allclose(
        d.mean(axis=(0, 1)) / np.linalg.norm(d.mean(axis=(0, 1))), FACE_CENTRES[face], atol=1e-15
    )
    top_left = np.sign(d[0, 0])
    np.testing.assert_array_equal(top_left, FACE_TOP_LEFT[face])
