"""Orientation end to end: a small hot disc at a known pixel of an equirect, six face files, both
crosses and both strips; every language emitted from the file and executed; the output must peak
in the disc's direction and equal the closed-form irradiance of the cap (Funk-Hecke: the cap's
zonal coefficients times A_l, truncated at the same order) to 1e-5 of its maximum.

The disc's direction comes from the pixel through tests/reference.py, which follows
docs/conventions.md and imports nothing from shgen: a mirrored azimuth, a swapped face or a
cross cell in the wrong place moves the peak and fails here."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, run_snippet, write_exr

LANGUAGES = {"glsl": ".glsl", "glsl-es": ".glsl", "hlsl": ".hlsl", "metal": ".metal"}
ORDER = 3
RADIUS = math.radians(4.0)
RADIANCE = 1000.0
TOLERANCE = 1e-5
EQUIRECT_HEIGHT = 384
FACE_SIZE = 256

# (row, column) of the disc's centre texel: a generic one, one next to the north pole and one
# on the u = 0 seam (looking at -X), where the disc wraps around the image's edge.
EQUIRECT_PIXELS = {"generic": (150, 530), "pole": (4, 90), "seam": (250, 0)}
# (face, row, column): off-centre on -Z (the face the vertical cross turns), next to the corner
# shared by +X, +Y and -Z (the disc spans three faces) and on -Y, off-centre both ways.
FACE_TEXELS = {"minus-z": (5, 60, 190), "corner": (2, 1, 254), "minus-y": (3, 200, 40)}
CUBE_LAYOUTS = ("faces", "hcross", "vcross", "hstrip", "vstrip")


def _normals(centre: np.ndarray) -> np.ndarray:
    """The disc's direction first, then a Fibonacci sphere, and a ring 10 degrees around it."""
    helper = np.array([0.0, 0.0, 1.0]) if abs(centre[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = np.cross(centre, helper)
    u /= np.linalg.norm(u)
    v = np.cross(centre, u)
    angles = np.linspace(0, 2 * math.pi, 16, endpoint=False)
    ring = math.cos(0.17) * centre + math.sin(0.17) * (np.cos(angles)[:, None] * u + np.sin(angles)[:, None] * v)
    return np.concatenate([centre[None, :], reference.fibonacci(1024), ring])


def _check(outputs: dict[str, np.ndarray], centre: np.ndarray, normals: np.ndarray) -> None:
    closed_form = reference.evaluate(
        np.repeat(reference.cap_coefficients(ORDER, centre, math.cos(RADIUS), RADIANCE)[:, None], 3, axis=1),
        normals,
        "radiance",
    )
    peak = np.abs(closed_form).max()
    for lang, result in outputs.items():
        assert int(np.argmax(result[:, 0])) == 0, f"{lang}: the peak is not at the disc's direction"
        deviation = np.abs(result - closed_form).max() / peak
        assert deviation <= TOLERANCE, f"{lang}: {deviation:.3g} of the maximum from the closed form"


def _emit_and_run(inputs: list[Path], folder: Path, layout: str, normals: np.ndarray) -> dict[str, np.ndarray]:
    outputs = {}
    for lang, suffix in LANGUAGES.items():
        snippet = folder / f"disc-{layout}-{lang}{suffix}"
        result = run_cli("emit", *inputs, "--layout", layout, "--lang", lang, "--order", ORDER, "-o", snippet)
        assert result.code == 0, result.stderr
        outputs[lang] = run_snippet(lang, snippet.read_text(), "shRadiance", normals)
    return outputs


@pytest.mark.parametrize("position", EQUIRECT_PIXELS)
def test_equirect_disc(tmp_path, position: str) -> None:
    row, column = EQUIRECT_PIXELS[position]
    centre = reference.equirect_directions(EQUIRECT_HEIGHT, 2 * EQUIRECT_HEIGHT)[row, column]
    image = reference.cap_map(EQUIRECT_HEIGHT, centre, math.cos(RADIUS), RADIANCE)
    assert image[row, column, 0] == RADIANCE  # the hot texel is the one named
    path = write_exr(tmp_path / "disc.exr", image)
    normals = _normals(centre)
    _check(_emit_and_run([path], tmp_path, "equirect", normals), centre, normals)


@pytest.fixture(scope="module", params=list(FACE_TEXELS))
def cube_disc(request) -> tuple[np.ndarray, list[np.ndarray], tuple[int, int, int]]:
    face, row, column = FACE_TEXELS[request.param]
    centre = reference.face_directions(FACE_SIZE, face)[row, column]
    faces = reference.cap_faces(FACE_SIZE, centre, math.cos(RADIUS), RADIANCE)
    return centre, faces, (face, row, column)


@pytest.mark.parametrize("layout", CUBE_LAYOUTS)
def test_cube_disc(tmp_path, cube_disc, layout: str) -> None:
    centre, faces, (face, row, column) = cube_disc
    assert faces[face][row, column, 0] == RADIANCE
    if layout == "faces":
        inputs = [write_exr(tmp_path / f"face{k}.exr", faces[k]) for k in range(6)]
    else:
        inputs = [write_exr(tmp_path / f"{layout}.exr", reference.compose(faces, layout))]
    normals = _normals(centre)
    _check(_emit_and_run(inputs, tmp_path, layout, normals), centre, normals)
