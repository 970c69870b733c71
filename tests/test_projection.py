"""Projection against exact values, analytic discs and brute-force integration over texels."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import SAMPLE_MAPS, SAMPLES
from reference import brute_force_irradiance, cap_map, cap_zonal_integrals, read_image

from shgen import sphere
from shgen.inputs import ImageOptions, load_environment
from shgen.layouts import CubeMap, Equirect
from shgen.projection import basis_matrix, evaluate, project
from shgen.sphere import fibonacci_directions


def test_constant_sky_has_only_band_zero_and_irradiance_pi() -> None:
    for environment in (
        Equirect(np.ones((256, 512, 3), np.float32)),
        CubeMap(tuple(np.ones((64, 64, 3), np.float32) for _ in range(6))),
    ):
        c = project(environment, 5)
        np.testing.assert_allclose(c[0], math.sqrt(4 * math.pi), rtol=1e-13)
        assert np.abs(c[1:]).max() < 5e-4  # only the midpoint-rule error of the texel grid
        e = evaluate(c, fibonacci_directions(200), "irradiance")
        np.testing.assert_allclose(e, math.pi, rtol=1e-4)
        np.testing.assert_allclose(evaluate(c, fibonacci_directions(200), "radiance"), 1.0, rtol=1e-4)


def test_cube_quadrature_error_falls_fourfold_when_the_face_doubles() -> None:
    def error(size: int) -> float:
        faces = tuple(np.ones((size, size, 3), np.float32) for _ in range(6))
        return float(np.abs(project(CubeMap(faces), 5)[1:, 0]).max())

    ratios = [error(n) / error(2 * n) for n in (16, 32, 64)]
    assert all(3.6 < r < 4.4 for r in ratios), ratios


@pytest.mark.parametrize("index", [0, 1, 5, 6, 8, 13, 24, 40, 63])
def test_single_basis_function_comes_back(index: int) -> None:
    order = 8
    values = basis_matrix(order, sphere.equirect_directions(512, 1024).reshape(-1, 3))[:, index]
    pixels = np.repeat(values.reshape(512, 1024, 1), 3, axis=2)
    c = project(Equirect(pixels), order)[:, 0]
    expected = np.zeros(order * order)
    expected[index] = 1.0
    np.testing.assert_allclose(c, expected, atol=1e-4)


def test_small_bright_disc_matches_funk_hecke() -> None:
    order = 6
    centre = np.array([0.3, 0.5, -0.2])
    centre /= np.linalg.norm(centre)
    cos_radius = math.cos(math.radians(8.0))
    pixels = cap_map(512, centre, cos_radius, radiance=50.0)
    c = project(Equirect(pixels), order)[:, 0]
    zonal = cap_zonal_integrals(order, cos_radius)
    bands = np.repeat(zonal[:order], [2 * l + 1 for l in range(order)])
    expected = 50.0 * bands * basis_matrix(order, centre[None, :])[0]
    np.testing.assert_allclose(c, expected, atol=2e-3 * abs(expected[0]))


@pytest.mark.parametrize("name", SAMPLE_MAPS)
def test_sample_irradiance_error_is_the_truncation_error(name: str) -> None:
    environment, _ = load_environment([str(SAMPLES / f"{name}.exr")], ImageOptions())
    normals = fibonacci_directions(300)
    truth = brute_force_irradiance(read_image(SAMPLES / f"{name}.exr"), normals)
    peak = truth.max()
    high = project(environment, 64)
    order3 = evaluate(high[:9], normals, "irradiance")
    truncation = evaluate(high, normals, "irradiance") - order3  # what bands 3..63 add
    assert np.abs((truth - order3) - truncation).max() < 1e-3 * peak
    errors = [np.abs(evaluate(high[: n * n], normals, "irradiance") - truth).max() / peak for n in (3, 5, 9, 17)]
    assert errors == sorted(errors, reverse=True)  # more bands, less error
    assert errors[0] < 0.15


def test_cube_irradiance_matches_brute_force() -> None:
    size = 48
    rng = np.random.default_rng(11)
    faces = tuple(rng.uniform(0.0, 2.0, (size, size, 3)).astype(np.float32) for _ in range(6))
    cube = CubeMap(faces)
    normals = fibonacci_directions(100)
    truth = brute_force_irradiance(faces, normals)
    high = evaluate(project(cube, 40), normals, "irradiance")
    assert np.abs(high - truth).max() < 1e-3 * truth.max()


def test_tradeoff_ground_truth_is_the_independent_brute_force() -> None:
    from shgen.projection import texel_irradiance as product_brute_force

    rng = np.random.default_rng(3)
    normals = fibonacci_directions(64)
    for environment in (
        Equirect(rng.uniform(0, 4, (32, 64, 3)).astype(np.float32)),
        CubeMap(tuple(rng.uniform(0, 4, (12, 12, 3)).astype(np.float32) for _ in range(6))),
    ):
        pixels = environment.pixels if isinstance(environment, Equirect) else environment.faces
        np.testing.assert_allclose(
            product_brute_force(environment, normals),
            brute_force_irradiance(pixels, normals),
            rtol=1e-12,
        )
