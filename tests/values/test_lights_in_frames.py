"""A sun found by --lights, in each engine's frame: the snippet lights the engine's world as the
brute-force irradiance of the map at the normal written in shgen's frame (the frames as the
engines' own documents give them, test_frames.ENGINE_TO_SHGEN)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli
from test_frames import ENGINE_TO_SHGEN, write_exr
from test_lights import PLACES, SUN, _equirect

from shgen.languages import LANGUAGES


@pytest.mark.parametrize("frame", sorted(ENGINE_TO_SHGEN))
def test_a_found_sun_lights_the_engines_world(tmp_path: Path, frame: str) -> None:
    pixels = _equirect([(PLACES["generic"], SUN)])
    image = write_exr(tmp_path / "map.exr", pixels)
    snippet = tmp_path / "f.glsl"
    words = ["--lang", "glsl", "--order", "3", "--frame", frame, "--quantity", "irradiance", "--lights", "1"]
    result = run_cli("emit", image, *words, "-o", snippet)
    assert result.code == 0, result.stderr
    text = snippet.read_text()
    assert "// Lights: none found" not in text and "// Lights: 1 " in text, text[:1500]
    normals = reference.check_normals(256)  # in the engine's world
    truth = reference.brute_force_irradiance(pixels, normals @ ENGINE_TO_SHGEN[frame].T)
    output = LANGUAGES["glsl"].run(text, "shIrradiance", normals, None)
    assert np.abs(output - truth).max() <= 0.02 * np.abs(truth).max()
