"""Properties that hold for every map (hypothesis): linearity, rotation invariance of band
energy, a constant map has only band 0, and a rotated map's function is the original function
at the rotated normal. Rotations are the 24 of the cube, which move cube texels onto cube
texels exactly, so nothing is resampled."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from shgen import sphere
from shgen.expr import interpret
from shgen.layouts import CubeMap
from shgen.model import Variant, build
from shgen.projection import project
from shgen.sphere import check_normals

ROTATIONS = [
    np.array(m, dtype=float)
    for perm in itertools.permutations(range(3))
    for signs in itertools.product((-1.0, 1.0), repeat=3)
    for m in [np.eye(3)[list(perm)] * np.array(signs)[:, None]]
    if np.linalg.det(m) > 0
]
assert len(ROTATIONS) == 24

SETTINGS = settings(max_examples=20, deadline=None, derandomize=True)  # the same examples in every CI run


def _face_and_texel(vector: np.ndarray, size: int) -> tuple[int, int, int]:
    """Which face and texel an unnormalized face vector (one component exactly +-1) lies on."""
    axis = int(np.argmax(np.abs(vector)))
    face = 2 * axis + (0 if vector[axis] > 0 else 1)
    for row, column in itertools.product(range(size), range(size)):
        a, b = sphere.face_coordinates(size)
        if np.allclose(sphere.face_vector(face, np.array(a[row, column]), np.array(b[row, column])), vector):
            return face, row, column
    raise AssertionError("not a texel centre")


def rotate_cube(cube: CubeMap, rotation: np.ndarray) -> CubeMap:
    """L'(d) = L(R^T d): the map turned by R."""
    size = cube.size
    a, b = sphere.face_coordinates(size)
    faces = [np.empty_like(face) for face in cube.faces]
    for face in range(6):
        vectors = sphere.face_vector(face, a, b)
        for row, column in itertools.product(range(size), range(size)):
            source = _face_and_texel(rotation.T @ vectors[row, column], size)
            faces[face][row, column] = cube.faces[source[0]][source[1], source[2]]
    return CubeMap(tuple(faces))


def cubes(size: int) -> st.SearchStrategy[CubeMap]:
    """Random maps with a few bright texels (a sun), drawn from a seed so that examples stay small."""

    def make(seed: int) -> CubeMap:
        rng = np.random.default_rng(seed)
        faces = rng.uniform(0.0, 2.0, (6, size, size, 3)).astype(np.float32)
        faces.reshape(-1, 3)[rng.integers(0, 6 * size * size, 3)] *= 500.0
        return CubeMap(tuple(faces))

    return st.integers(0, 2**32 - 1).map(make)


@SETTINGS
@given(cubes(4), cubes(4), st.floats(-3, 3), st.floats(-3, 3), st.integers(1, 6))
def test_projection_is_linear(first: CubeMap, second: CubeMap, a: float, b: float, order: int) -> None:
    mixed = CubeMap(
        tuple(
            a * f.astype(np.float64) + b * g.astype(np.float64) for f, g in zip(first.faces, second.faces, strict=True)
        )
    )
    combined = a * project(first, order) + b * project(second, order)
    scale = 1.0 + np.abs(combined).max()
    np.testing.assert_allclose(project(mixed, order), combined, atol=1e-12 * scale)


@SETTINGS
@given(cubes(4), st.sampled_from(range(24)), st.integers(1, 7))
def test_band_energy_is_invariant_under_rotation(cube: CubeMap, which: int, order: int) -> None:
    before = project(cube, order)
    after = project(rotate_cube(cube, ROTATIONS[which]), order)
    for l in range(order):
        band = slice(l * l, (l + 1) * (l + 1))
        energy_before = (before[band] ** 2).sum(axis=0)
        energy_after = (after[band] ** 2).sum(axis=0)
        np.testing.assert_allclose(energy_after, energy_before, rtol=1e-10, atol=1e-20)


@SETTINGS
@given(st.floats(1e-3, 1e3), st.integers(1, 9))
def test_a_constant_map_has_only_band_zero(value: float, size: int) -> None:
    cube = CubeMap(tuple(np.full((size, size, 3), value, np.float32) for _ in range(6)))
    coefficients = project(cube, 4)  # bands 1-3: the cube's symmetry cancels them exactly
    np.testing.assert_allclose(coefficients[0], np.float32(value) * np.sqrt(4 * np.pi), rtol=1e-12)
    assert np.abs(coefficients[1:]).max() <= 1e-13 * abs(coefficients[0, 0])


@SETTINGS
@given(cubes(4), st.sampled_from(range(24)), st.sampled_from(["radiance", "irradiance", "sky"]))
def test_rotated_map_function_is_the_function_at_the_rotated_normal(cube: CubeMap, which: int, quantity: str) -> None:
    rotation = ROTATIONS[which]
    original = build(project(cube, 3), Variant(quantity, "folded", "high", 0.0)).function
    turned = build(project(rotate_cube(cube, rotation), 3), Variant(quantity, "folded", "high", 0.0)).function
    normals = check_normals(300)
    expected = interpret(original, normals @ rotation)  # f(R^T n) for each row n
    scale = 1.0 + np.abs(expected).max()
    np.testing.assert_allclose(interpret(turned, normals), expected, atol=2e-6 * scale)
