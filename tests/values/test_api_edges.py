"""The Python API's edges, with the exact line each refusal says: an array whose length is not
a square, a Coefficients value that keeps its order through emit, export's unknown keys named
as export's, its -o checked for the profile's extension and against its inputs, and the
specular images beside -o checked before any work."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import shgen
from shgen.errors import ShgenError

FOREST = Path(__file__).resolve().parents[2] / "samples" / "forest.exr"


def _refusal(call) -> str:
    with pytest.raises(ShgenError) as refused:
        call()
    return str(refused.value)


def test_an_array_whose_length_is_not_a_square_is_refused_as_such() -> None:
    said = _refusal(lambda: shgen.Coefficients.from_array(np.zeros((8, 3))))
    assert said == "coefficients must be an (N*N, 3) array, got shape (8, 3)"


def test_coefficients_given_as_a_value_keep_their_order(tmp_path) -> None:
    values = np.arange(27, dtype=np.float64).reshape(9, 3) / 27.0
    text = shgen.emit(shgen.Coefficients.from_array(values), lang="glsl")
    assert "--order 3 " in text and "SH order 3," in text


def test_export_names_itself_and_checks_its_output_first(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    said = _refusal(lambda: shgen.export(FOREST, profile="three", bogus=1))
    assert said.startswith("shgen.export: unknown key 'bogus'; valid keys: colorspace,")
    assert _refusal(lambda: shgen.export(FOREST, profile="three", output="x.txt")) == (
        "-o 'x.txt': expected a file ending in .json"
    )
    shgen.bake(FOREST, output="forest.json", order=3)
    assert _refusal(lambda: shgen.export("forest.json", profile="three", output="forest.json")) == (
        "-o 'forest.json' is the input 'forest.json': it would be overwritten"
    )
    os.makedirs("g/probe-specular-0-px.png")
    assert _refusal(lambda: shgen.export(FOREST, profile="gltf", specular_size=32, output="g/probe.json")) == (
        "the specular image beside -o 'g/probe-specular-0-px.png': is a folder, not a file"
    )
    assert not Path("g/probe.json").exists()
    # -o is checked first, before the files planned beside it
    assert _refusal(lambda: shgen.export(FOREST, profile="gltf", specular_size=32, output="g/probe.txt")) == (
        "-o 'g/probe.txt': expected a file ending in .json"
    )
