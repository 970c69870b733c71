"""The texels' irradiance is remembered by content: the same texels and normals give the same
numbers without the product, and any change to either is computed afresh."""

from __future__ import annotations

import numpy as np
import reference

from shgen import projection
from shgen.layouts import CubeMap, Equirect


def _brute_force(pixels: np.ndarray, normals: np.ndarray) -> np.ndarray:
    height, width = pixels.shape[:2]
    directions = reference.equirect_directions(height, width).reshape(-1, 3)
    flux = pixels.reshape(-1, 3).astype(np.float64) * reference.equirect_solid_angles(height, width).reshape(-1, 1)
    return np.maximum(normals @ directions.T, 0.0) @ flux


def _faces_brute_force(six: tuple[np.ndarray, ...], normals: np.ndarray) -> np.ndarray:
    size = six[0].shape[0]
    directions = np.concatenate([reference.face_directions(size, f).reshape(-1, 3) for f in range(6)])
    flux = np.concatenate([face.reshape(-1, 3) for face in six]).astype(np.float64)
    flux *= np.tile(reference.face_solid_angles(size).reshape(-1), 6)[:, None]
    return np.maximum(normals @ directions.T, 0.0) @ flux


def test_a_remembered_truth_is_the_truth_of_exactly_those_texels_and_normals(monkeypatch) -> None:
    products = []
    computed = projection.point_irradiance
    monkeypatch.setattr(projection, "point_irradiance", lambda *a, **k: products.append(1) or computed(*a, **k))
    rng = np.random.default_rng(5)
    pixels = rng.uniform(0.0, 2.0, (8, 16, 3)).astype(np.float32)
    normals = reference.fibonacci(40)
    first = projection.texel_irradiance(Equirect(pixels), normals)
    np.testing.assert_allclose(first, _brute_force(pixels, normals), rtol=1e-12)
    assert len(products) == 1
    first[:] = -1.0  # the caller's copy: the remembered one stays as it was
    again = projection.texel_irradiance(Equirect(pixels.copy()), normals.copy())
    assert len(products) == 1  # equal texels and normals, other arrays: remembered
    np.testing.assert_allclose(again, _brute_force(pixels, normals), rtol=1e-12)
    again[:] = -1.0  # a hit is a copy too
    np.testing.assert_allclose(
        projection.texel_irradiance(Equirect(pixels), normals), _brute_force(pixels, normals), rtol=1e-12
    )
    changed = pixels.copy()
    changed[3, 5, 1] += 1.0  # one texel
    np.testing.assert_allclose(
        projection.texel_irradiance(Equirect(changed), normals), _brute_force(changed, normals), rtol=1e-12
    )
    moved = normals.copy()
    moved[7] = -moved[7]  # one normal
    np.testing.assert_allclose(
        projection.texel_irradiance(Equirect(pixels), moved), _brute_force(pixels, moved), rtol=1e-12
    )
    # the same bytes in another layout, or in another shape, are other texels: six 8 x 8 faces
    # hold exactly the bytes of a 48 x 8 map made of them, and of a 24 x 16 one
    six = tuple(rng.uniform(0.0, 2.0, (8, 8, 3)).astype(np.float32) for _ in range(6))
    tall = np.concatenate(six, axis=0)
    np.testing.assert_allclose(
        projection.texel_irradiance(Equirect(tall), normals), _brute_force(tall, normals), rtol=1e-12
    )
    np.testing.assert_allclose(
        projection.texel_irradiance(CubeMap(six), normals), _faces_brute_force(six, normals), rtol=1e-12
    )
    wide = tall.reshape(24, 16, 3)
    np.testing.assert_allclose(
        projection.texel_irradiance(Equirect(wide), normals), _brute_force(wide, normals), rtol=1e-12
    )
    # and no normals at all is no irradiance
    assert projection.texel_irradiance(Equirect(pixels), np.zeros((0, 3))).shape == (0, 3)
    wider = pixels.astype(np.float64)
    np.testing.assert_allclose(
        projection.texel_irradiance(Equirect(wider), normals), _brute_force(pixels, normals), rtol=1e-12
    )
