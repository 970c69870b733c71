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
from conftest import baked, run_cli, world_languages, write_exr

from shgen.languages import LANGUAGES

WORLD_LANGUAGES = {name: LANGUAGES[name] for name in world_languages()}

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


Discs = dict[tuple[str, str], tuple[np.ndarray, list[Path]]]


def _disc_files(folder: Path, height: int, face_size: int, radius: float, samples: int = 4096) -> Discs:
    """(layout, position) -> (the disc's direction, the files holding it), for maps of the given
    equirect height and face size (the named texels scaled to them)."""
    made: Discs = {}
    cos_radius = math.cos(radius)
    for position, (row, column) in EQUIRECT_PIXELS.items():
        row, column = row * height // EQUIRECT_HEIGHT, column * height // EQUIRECT_HEIGHT
        centre = reference.equirect_directions(height, 2 * height)[row, column]
        image = reference.cap_map(height, centre, cos_radius, RADIANCE, samples)
        assert image[row, column, 0] == RADIANCE  # the hot texel is the one named
        made["equirect", position] = (centre, [write_exr(folder / f"equirect-{height}-{position}.exr", image)])
    for position, (face, row, column) in FACE_TEXELS.items():
        row, column = row * face_size // FACE_SIZE, column * face_size // FACE_SIZE
        centre = reference.face_directions(face_size, face)[row, column]
        faces = reference.cap_faces(face_size, centre, cos_radius, RADIANCE, samples)
        assert faces[face][row, column, 0] == RADIANCE
        for layout in CUBE_LAYOUTS:
            stem = folder / f"{layout}-{face_size}-{position}"
            if layout == "faces":
                files = [write_exr(stem.with_name(f"{stem.name}-{k}.exr"), faces[k]) for k in range(6)]
            else:
                files = [write_exr(stem.with_suffix(".exr"), reference.compose(faces, layout))]
            made[layout, position] = (centre, files)
    return made


@pytest.fixture(scope="module")
def executed(tmp_path_factory) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]]:
    """Every disc file emitted in every language; each language's snippets run as one batch
    (the normals differ per disc, so each batch runs over all of them)."""
    folder = tmp_path_factory.mktemp("discs")
    inputs = _disc_files(folder, EQUIRECT_HEIGHT, FACE_SIZE, RADIUS)
    normals = {key: _normals(centre) for key, (centre, _) in inputs.items()}
    everything = np.concatenate(list(normals.values()))
    results: dict[tuple[str, str], dict[str, np.ndarray]] = {key: {} for key in inputs}
    for lang, language in WORLD_LANGUAGES.items():
        batch = []
        for number, (key, (_, files)) in enumerate(inputs.items()):
            snippet = folder / f"disc{number}-{lang}{language.extensions[0]}"
            name = f"disc{number}"
            result = run_cli(
                "emit", *files, "--layout", key[0], "--lang", lang, "--order", ORDER, "--name", name, "-o", snippet
            )
            assert result.code == 0, result.stderr
            batch.append((snippet.read_text(), name, None))
        outputs = language.run_batch(batch, everything)
        for offset, key in enumerate(inputs):  # each function at its own disc's normals
            begin = sum(len(normals[k]) for k in list(inputs)[:offset])
            results[key][lang] = outputs[offset][begin : begin + len(normals[key])]
    return {key: (inputs[key][0], normals[key], results[key]) for key in inputs}


@pytest.mark.parametrize("position", EQUIRECT_PIXELS)
def test_equirect_disc(executed, position: str) -> None:
    centre, normals, outputs = executed["equirect", position]
    _check(outputs, centre, normals)


@pytest.mark.parametrize("position", FACE_TEXELS)
@pytest.mark.parametrize("layout", CUBE_LAYOUTS)
def test_cube_disc(executed, layout: str, position: str) -> None:
    centre, normals, outputs = executed[layout, position]
    _check(outputs, centre, normals)


# The same discs, small and baked only (no shader): the quick check mutation testing runs.
SMALL_HEIGHT, SMALL_FACE, SMALL_RADIUS = 64, 32, math.radians(12.0)


def test_baked_discs_are_where_the_conventions_put_them(tmp_path) -> None:
    """Every layout's baked coefficients are the closed-form cap's, to 1% of the band-0 value."""
    for (layout, _), (centre, files) in _disc_files(tmp_path, SMALL_HEIGHT, SMALL_FACE, SMALL_RADIUS, 32).items():
        red = baked(tmp_path / "c.json", *files, "--layout", layout, "--order", 4)[:, 0]
        closed_form = reference.cap_coefficients(4, centre, math.cos(SMALL_RADIUS), RADIANCE)
        assert np.abs(red - closed_form).max() < 1e-2 * closed_form[0], (layout, files[0].name)
