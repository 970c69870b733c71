"""Compact lights found in the texels (issue 10's extraction): a disc sun of known direction,
angular radius 0.5 degrees and 1e4 times a smooth sky, written by the reference with exact
coverage, must come back within 0.25 degrees and 1% of its flux, wherever it sits: a generic
direction, the equirect seam, near a pole, on a cube-face edge and on a corner; two suns of
different colours come back as two lights; a map with no compact source gives none."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import reference

from shgen.layouts import CubeMap, Equirect
from shgen.lights import find_lights, light_irradiance

SUN_RADIUS = math.radians(0.5)
SUN_SOLID_ANGLE = 2 * math.pi * (1 - math.cos(SUN_RADIUS))
SKY = np.array([0.3, 0.5, 0.9])
HEIGHT, FACE = 256, 96


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _sky(directions: np.ndarray) -> np.ndarray:
    """A smooth gradient, brighter towards +Y (up)."""
    return (SKY * (1.0 + 0.5 * directions[..., 1:2])).astype(np.float32)


def _equirect(suns: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    pixels = _sky(reference.equirect_directions(HEIGHT, 2 * HEIGHT))
    for centre, colour in suns:
        disc = reference.cap_map(HEIGHT, centre, math.cos(SUN_RADIUS), 1.0, samples=64)
        pixels = pixels + disc * colour.astype(np.float32)
    return pixels


def _faces(suns: list[tuple[np.ndarray, np.ndarray]]) -> list[np.ndarray]:
    faces = [_sky(reference.face_directions(FACE, face)) for face in range(6)]
    for centre, colour in suns:
        discs = reference.cap_faces(FACE, centre, math.cos(SUN_RADIUS), 1.0, samples=64)
        faces = [face + disc * colour.astype(np.float32) for face, disc in zip(faces, discs, strict=True)]
    return faces


def _angle(a, b) -> float:
    return math.degrees(math.acos(min(1.0, float(np.dot(_unit(a), _unit(b))))))


SUN = np.array([1e4, 0.9e4, 0.7e4]) * float(SKY @ [0.2126, 0.7152, 0.0722]) / 0.87
PLACES = {
    "generic": _unit([0.4, 0.5, -0.7]),
    "seam": _unit([-1.0, 0.3, 0.0]),  # u = 0 / 1 looks at -X
    "pole": _unit([0.02, 1.0, 0.01]),
    "face_edge": _unit([1.0, 0.3, 1.0]),  # between +X and +Z
    "corner": _unit([1.0, 1.0, -1.0]),
}


@pytest.mark.parametrize("place", PLACES)
@pytest.mark.parametrize("layout", ["equirect", "faces"])
def test_one_sun_comes_back(layout: str, place: str) -> None:
    centre = PLACES[place]
    if layout == "equirect":
        environment = Equirect(_equirect([(centre, SUN)]))
    else:
        environment = CubeMap(tuple(_faces([(centre, SUN)])))
    found = find_lights(environment, 4)
    assert len(found.lights) == 1
    light = found.lights[0]
    assert _angle(light.direction, centre) < 0.25
    assert np.allclose(light.irradiance, SUN * SUN_SOLID_ANGLE, rtol=0.01)
    assert light.angular_radius < math.radians(2.0)
    # the residual is the sky, with no hole where the sun was: its projection at order 3
    # is the sky's to a small fraction
    residual = reference.project(found.residual.pixels if layout == "equirect" else list(found.residual.faces), 3)
    sky = reference.project(
        _sky(reference.equirect_directions(HEIGHT, 2 * HEIGHT))
        if layout == "equirect"
        else [_sky(reference.face_directions(FACE, f)) for f in range(6)],
        3,
    )
    assert np.abs(residual - sky).max() <= 2e-3 * np.abs(sky).max()


def test_two_suns_of_different_colours() -> None:
    warm, cold = _unit([0.6, 0.3, 0.7]), _unit([-0.5, 0.2, -0.8])
    warm_colour, cold_colour = SUN * np.array([1.0, 0.6, 0.3]), 0.5 * SUN * np.array([0.3, 0.6, 1.0])
    found = find_lights(Equirect(_equirect([(warm, warm_colour), (cold, cold_colour)])), 4)
    assert len(found.lights) == 2
    first, second = found.lights  # the brighter first
    assert _angle(first.direction, warm) < 0.25 and _angle(second.direction, cold) < 0.25
    assert np.allclose(first.irradiance, warm_colour * SUN_SOLID_ANGLE, rtol=0.01)
    assert np.allclose(second.irradiance, cold_colour * SUN_SOLID_ANGLE, rtol=0.01)
    assert len(find_lights(Equirect(_equirect([(warm, warm_colour), (cold, cold_colour)])), 1).lights) == 1


def test_a_smooth_sky_has_no_light() -> None:
    environment = Equirect(_sky(reference.equirect_directions(HEIGHT, 2 * HEIGHT)))
    found = find_lights(environment, 4)
    assert found.lights == () and found.residual is environment


def test_light_irradiance_is_the_clamped_cosine() -> None:
    from shgen.lights import Light

    light = Light((0.0, 1.0, 0.0), (2.0, 3.0, 4.0), 0.01)
    normals = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.6, 0.8, 0.0]])
    expected = np.array([[2.0, 3.0, 4.0], [0, 0, 0], [0, 0, 0], [1.6, 2.4, 3.2]])
    assert np.allclose(light_irradiance((light,), normals), expected, rtol=1e-15)


def _sample_errors(name: str, counts: tuple[int, ...]) -> list[float]:
    """Max irradiance error at order 3 of SH(residual) + the lights against brute force from the
    texels, over the check normals, per number of lights asked for."""
    from pathlib import Path

    full = reference.read_image(Path(__file__).resolve().parent.parent / "samples" / f"{name}.exr")[..., :3]
    height, width = full.shape[0] // 2, full.shape[1] // 2  # 2x2 texel means: a map four times smaller
    pixels = full[: 2 * height, : 2 * width].reshape(height, 2, width, 2, 3).mean(axis=(1, 3))
    normals = reference.check_normals(256)
    truth = reference.brute_force_irradiance(pixels, normals)
    errors = []
    for count in counts:
        found = find_lights(Equirect(pixels), count)
        coefficients = reference.project(found.residual.pixels, 3)
        model = reference.evaluate(coefficients, normals, "irradiance") + light_irradiance(found.lights, normals)
        errors.append(float(np.abs(model - truth).max() / np.abs(truth).max()))
    return errors


def test_lights_help_the_sample_with_lamps_and_leave_the_overcast_one_alone() -> None:
    studio = _sample_errors("studio", (0, 1, 2, 4))
    assert studio[0] > 0.1 and studio[3] < 0.35 * studio[0]
    assert all(later < earlier for earlier, later in itertools.pairwise(studio))
    courtyard = _sample_errors("courtyard", (0, 4))
    assert courtyard[1] == courtyard[0]  # no compact source there
    forest = _sample_errors("forest", (0, 1))
    assert forest[1] < 0.85 * forest[0]
