"""specular.base_cube on maps at least twice the cube's density (the splatting path): each cube
texel is the solid-angle-weighted mean of the map texels whose (turned) directions fall in it,
written out here from the conventions' face table (tests/reference.py) and exact solid angles,
with maps tall enough to be read in several strips."""

from __future__ import annotations

import numpy as np
from reference import equirect_directions, equirect_solid_angles, face_solid_angles

from shgen.inputs import rotation
from shgen.layouts import CubeMap, Equirect
from shgen.specular import base_cube


def _cube_texel(d: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Face, row, column of each direction, inverting the conventions' face table."""
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    face = np.where(
        (ax >= ay) & (ax >= az), np.where(x > 0, 0, 1), np.where(ay >= az, np.where(y > 0, 2, 3), np.where(z > 0, 4, 5))
    )
    a = np.choose(face, [-z / ax, z / ax, x / ay, x / ay, x / az, -x / az])
    b = np.choose(face, [-y / ax, -y / ax, z / ay, -z / ay, -y / az, -y / az])
    column = np.clip(np.floor((a + 1) / 2 * size), 0, size - 1).astype(int)
    row = np.clip(np.floor((b + 1) / 2 * size), 0, size - 1).astype(int)
    return face, row, column


def _splat(directions: np.ndarray, weights: np.ndarray, radiance: np.ndarray, size: int) -> np.ndarray:
    face, row, column = _cube_texel(directions, size)
    index = (face * size + row) * size + column
    totals = np.zeros((6 * size * size, 4))
    np.add.at(totals, index, np.concatenate([radiance * weights[:, None], weights[:, None]], axis=1))
    return (totals[:, :3] / totals[:, 3:]).reshape(6, size, size, 3)


def test_an_equirect_is_box_filtered_into_the_cube_turned_or_not() -> None:
    height, width, size = 160, 320, 16
    pixels = np.random.default_rng(41).random((height, width, 3)).astype(np.float32)
    directions = equirect_directions(height, width).reshape(-1, 3)
    weights = equirect_solid_angles(height, width).reshape(-1)
    radiance = pixels.reshape(-1, 3).astype(np.float64)
    result = base_cube(Equirect(pixels), size)
    assert result.shape == (6, size, size, 3) and result.dtype == np.float32
    np.testing.assert_allclose(result, _splat(directions, weights, radiance, size), rtol=2e-6)
    turn = rotation("30,20,10")
    turned = base_cube(Equirect(pixels), size, turn)
    np.testing.assert_allclose(turned, _splat(directions @ turn.matrix.T, weights, radiance, size), rtol=2e-6)


def test_a_fine_cube_is_averaged_block_by_block() -> None:
    fine, size = 128, 32  # four texels a side per cube texel; faces read 64 rows at a time
    faces = tuple(np.random.default_rng(43 + k).random((fine, fine, 3)).astype(np.float32) for k in range(6))
    result = base_cube(CubeMap(faces), size)
    weights = face_solid_angles(fine)
    step = fine // size
    for face in range(6):
        blocks = (faces[face] * weights[..., None]).reshape(size, step, size, step, 3).sum(axis=(1, 3))
        expected = blocks / weights.reshape(size, step, size, step).sum(axis=(1, 3))[..., None]
        np.testing.assert_allclose(result[face], expected, rtol=2e-6)


def test_a_fine_cube_turned_is_splatted_texel_by_texel() -> None:
    from reference import face_directions

    fine, size = 128, 32
    faces = tuple(np.random.default_rng(47 + k).random((fine, fine, 3)).astype(np.float32) for k in range(6))
    turn = rotation("30,20,10")
    directions = np.concatenate([face_directions(fine, k).reshape(-1, 3) for k in range(6)])
    weights = np.tile(face_solid_angles(fine).reshape(-1), 6)
    radiance = np.concatenate([face.reshape(-1, 3) for face in faces]).astype(np.float64)
    expected = _splat(directions @ turn.matrix.T, weights, radiance, size)
    np.testing.assert_allclose(base_cube(CubeMap(faces), size, turn), expected, rtol=2e-6)


def test_a_direction_a_rounding_error_past_a_pole_looks_up_the_poles_row() -> None:
    from shgen.specular import _lookup

    pixels = np.arange(4 * 8 * 3, dtype=np.float32).reshape(4, 8, 3)
    look = _lookup(Equirect(pixels))
    past = np.nextafter(1.0, 2.0)
    directions = np.array([[0.0, past, 0.0], [0.0, -past, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]])
    found = look(directions)
    np.testing.assert_array_equal(found[0], found[2])  # the top row
    np.testing.assert_array_equal(found[1], found[3])  # the bottom row
    assert any(np.array_equal(found[2], texel) for texel in pixels[0])
    assert any(np.array_equal(found[3], texel) for texel in pixels[3])


def _equirect_texel(pixels: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The texel an equirect map holds at each direction (CONVENTIONS: u = atan2(z, x) / 2 pi + 1/2,
    v = 1/2 - asin(y) / pi), nearest."""
    height, width = pixels.shape[:2]
    u = np.arctan2(d[:, 2], d[:, 0]) / (2 * np.pi) + 0.5
    v = 0.5 - np.arcsin(np.clip(d[:, 1], -1, 1)) / np.pi
    return pixels[np.clip(np.floor(v * height), 0, height - 1).astype(int), np.floor(u * width).astype(int) % width]


def test_a_coarse_equirect_is_sampled_at_s_by_s_points_per_texel() -> None:
    from reference import face_vectors

    height, width, size = 240, 480, 80  # a quarter turn is 120 texels, under twice the cube's 80
    steps = 3  # ceil(2 x 120 / 80)
    pixels = np.random.default_rng(53).random((height, width, 3)).astype(np.float32)
    offsets = ((np.arange(steps) + 0.5) / steps - 0.5) * (2.0 / size)
    centres = 2.0 * (np.arange(size) + 0.5) / size - 1.0
    for turn in (None, rotation("40,-15,5")):
        result = base_cube(Equirect(pixels), size, turn)
        assert result.shape == (6, size, size, 3) and result.dtype == np.float32
        for face in range(6):
            total = np.zeros((size, size, 3))
            for db in offsets:
                for da in offsets:
                    b, a = np.meshgrid(centres + db, centres + da, indexing="ij")
                    d = face_vectors(face, a, b).reshape(-1, 3)
                    d /= np.linalg.norm(d, axis=1, keepdims=True)
                    if turn is not None:
                        d = turn.seen_from(d)
                    total += _equirect_texel(pixels, d).reshape(size, size, 3)
            np.testing.assert_allclose(result[face], total / steps**2, rtol=2e-6, atol=1e-7)
