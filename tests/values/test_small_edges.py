"""Small edges with exact answers: a path with a control character named escaped in a refusal
(and a symbolic link loop named as such), the list of valid keys a misspelt key gets when
nothing is close, validate through the API running desktop GL unless asked for the browser,
the preview's thumbnail of six faces laid out as a horizontal cross, and what --normalize
returns for a zero normal when lights are modelled (the function's average: band 0 plus a
quarter of each light's colour, the mean of max(0, n . d) over the sphere)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, write_exr

import shgen
from shgen.commands.preview import _thumbnail
from shgen.errors import ShgenError
from shgen.languages import LANGUAGES
from shgen.layouts import CubeMap
from shgen.optionset import nearest
from shgen.reading import named, read_text

FOREST = Path(__file__).resolve().parents[2] / "samples" / "forest.exr"


def test_a_path_with_a_control_character_is_named_escaped() -> None:
    assert named("plain/name.json") == "plain/name.json"
    assert named("bad\x1b[31mname.json") == "'bad\\x1b[31mname.json'"


def test_a_symbolic_link_loop_is_refused_as_one(tmp_path) -> None:
    loop = tmp_path / "loop.json"
    os.symlink(loop, loop)
    with pytest.raises(ShgenError) as refused:
        read_text(loop)
    assert str(refused.value) == f"{loop}: cannot read: a symbolic link loop"


def test_a_key_with_nothing_close_gets_every_valid_key_spelled_as_written() -> None:
    assert nearest("zzzz", ["max_error", "lang", "order"]) == "; valid keys: lang, max-error, order"
    assert nearest("langg", ["max_error", "lang", "order"]) == "; did you mean 'lang'?"
    # half the letters in common is close enough: 2 * 3 matching / (3 + 8) = 0.545
    assert nearest("qty", ["max_error", "quantity", "order"]) == "; did you mean 'quantity'?"


def test_the_apis_validate_runs_desktop_gl_unless_asked(tmp_path) -> None:
    snippet = tmp_path / "f.glsl"
    assert run_cli("emit", FOREST, "--lang", "glsl-es", "-o", snippet).code == 0
    outcome = shgen.validate(snippet)
    assert outcome.ok and "Chromium" not in outcome.backend, outcome.backend
    assert "Chromium" in shgen.validate(snippet, browser=True).backend


def test_six_faces_make_a_horizontal_cross_thumbnail() -> None:
    """Faces of 256 are shrunk by 2 to 128 (a quarter of the 512-wide thumbnail) and laid out at
    the horizontal cross's cells: +X (1, 2), -X (1, 0), +Y (0, 1), -Y (2, 1), +Z (1, 1), -Z (1, 3)."""
    faces = tuple(np.full((256, 256, 3), k + 1.0, dtype=np.float32) for k in range(6))
    thumbnail = _thumbnail(CubeMap(faces))
    assert thumbnail.shape == (384, 512, 3)
    expected = np.zeros((3, 4))
    for face, (row, column) in enumerate(((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (1, 3))):
        expected[row, column] = face + 1.0
    cells = thumbnail.reshape(3, 128, 4, 128, 3)
    assert np.array_equal(cells.min(axis=(1, 3, 4)), expected) and np.array_equal(cells.max(axis=(1, 3, 4)), expected)


def test_a_zero_normal_returns_the_average_with_the_lights(tmp_path) -> None:
    pixels = np.zeros((64, 128, 3), dtype=np.float32)
    pixels[:32] = [0.3, 0.5, 1.0]
    pixels[14:16, 40:42] = 3e4  # a sun, taken out as a light
    sun = write_exr(tmp_path / "sun.exr", pixels)
    snippet = tmp_path / "f.glsl"
    result = run_cli("emit", sun, "--lang", "glsl", "--order", "3", "--lights", "1", "--normalize", "-o", snippet)
    assert result.code == 0, result.stderr
    text = snippet.read_text()
    normals = reference.fibonacci(20000)
    mean = LANGUAGES["glsl"].run(text, "shRadiance", normals, None).mean(axis=0)  # the average over the sphere
    at_zero = LANGUAGES["glsl"].run(text, "shRadiance", np.zeros((1, 3)), None)[0]
    light = re.search(r"vec3\(([^)]*)\) \* max\(dot\(", text)  # the light's colour c in c max(0, n . d)
    assert light is not None and min(float(v) for v in light.group(1).split(",")) > 1.0  # it matters here
    assert np.allclose(at_zero, mean, rtol=2e-3), (at_zero, mean)
