"""`shgen import --profile gltf` on lights of every legal shape and on each way one is not: the
defaults glTF's EXT_lights_image_based gives (intensity 1, rotation [0, 0, 0, 1]), a bare array
of rows, the intensity's bounds and the rotation's normalisation, each refusal in its words."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import shgen
from shgen.profiles import GLTF_INTENSITY_MOST

ROWS = [[0.8 - 0.05 * k, 0.5 + 0.02 * k, 0.3 + 0.01 * k] for k in range(9)]


def _document(light: dict) -> dict:
    return {"asset": {"version": "2.0"}, "extensions": {"EXT_lights_image_based": {"lights": [light]}}}


def _read(tmp_path: Path, document: object, name: str = "light.json", **options: object) -> shgen.Coefficients:
    path = tmp_path / name
    path.write_text(json.dumps(document))
    return shgen.import_coefficients(path, profile="gltf", **options)


def test_the_defaults_are_the_extensions(tmp_path: Path) -> None:
    bare = _read(tmp_path, _document({"irradianceCoefficients": ROWS}))
    explicit = _read(
        tmp_path,
        _document({"irradianceCoefficients": ROWS, "intensity": 1.0, "rotation": [0.0, 0.0, 0.0, 1.0]}),
        "e.json",
    )
    rows_alone = _read(tmp_path, ROWS, "rows.json")
    assert np.array_equal(bare.coefficients, explicit.coefficients)
    assert np.array_equal(bare.coefficients, rows_alone.coefficients)


def test_the_intensity_scales_and_the_rotation_is_normalized(tmp_path: Path) -> None:
    one = _read(tmp_path, _document({"irradianceCoefficients": ROWS}))
    double = _read(tmp_path, _document({"irradianceCoefficients": ROWS, "intensity": 2}), "d.json")
    np.testing.assert_array_equal(double.coefficients, 2.0 * one.coefficients)
    zero = _read(tmp_path, _document({"irradianceCoefficients": ROWS, "intensity": 0}), "z.json")
    assert not zero.coefficients.any()
    most = _read(tmp_path, _document({"irradianceCoefficients": ROWS, "intensity": GLTF_INTENSITY_MOST}), "m.json")
    np.testing.assert_allclose(most.coefficients, GLTF_INTENSITY_MOST * one.coefficients, rtol=1e-15)
    long = _read(tmp_path, _document({"irradianceCoefficients": ROWS, "rotation": [0.0, 0.0, 0.0, 1.0009]}), "l.json")
    assert np.array_equal(long.coefficients, one.coefficients)  # normalized to the identity exactly
    turned = [0.0, 0.5**0.5, 0.0, 0.5**0.5]
    a = _read(tmp_path, _document({"irradianceCoefficients": ROWS, "rotation": turned}), "a.json")
    b = _read(tmp_path, _document({"irradianceCoefficients": ROWS, "rotation": [1.0009 * v for v in turned]}), "b.json")
    np.testing.assert_allclose(a.coefficients, b.coefficients, rtol=1e-12, atol=1e-15)
    assert not np.allclose(a.coefficients, one.coefficients)


def test_the_file_and_the_texture_asked_for_are_recorded(tmp_path: Path) -> None:
    for texture in (None, "equirect", "cube"):
        options = {"texture": texture} if texture else {}
        target = tmp_path / f"{texture}.out.json"
        read = _read(tmp_path, _document({"irradianceCoefficients": ROWS}), output=target, **options)
        assert [s.path for s in read.sources] == [str(tmp_path / "light.json")]
        assert json.loads(target.read_text())["texture"] == (texture or "cube")


@pytest.mark.parametrize(
    ("light", "words"),
    [
        ({"intensity": -0.5}, f"the light's 'intensity' must be a number from 0 to {GLTF_INTENSITY_MOST:g}"),
        ({"intensity": GLTF_INTENSITY_MOST * 1.0000001}, "the light's 'intensity' must be a number from 0 to 1e+06"),
        ({"intensity": True}, "the light's 'intensity' must be a number from 0 to 1e+06"),
        ({"intensity": "1"}, "the light's 'intensity' must be a number from 0 to 1e+06"),
        ({"rotation": [0, 0, 1]}, "the light's 'rotation' must be a quaternion [x, y, z, w] of four numbers"),
        ({"rotation": [0, 0, 0, 1.0011]}, "the light's 'rotation' is not a unit quaternion (its length is 1.0011)"),
        ({"rotation": [0, 0, 0, 0.9989]}, "the light's 'rotation' is not a unit quaternion (its length is 0.9989)"),
    ],
)
def test_a_light_out_of_bounds_is_refused_in_its_words(tmp_path: Path, light: dict, words: str) -> None:
    with pytest.raises(shgen.ShgenError) as raised:
        _read(tmp_path, _document({"irradianceCoefficients": ROWS, **light}))
    assert str(raised.value) == f"{tmp_path / 'light.json'}: {words}"


def test_rows_too_large_once_scaled_are_refused_with_the_file(tmp_path: Path) -> None:
    big = [[1e300, 1e300, 1e300]] * 9
    with pytest.raises(shgen.ShgenError) as raised:
        _read(tmp_path, _document({"irradianceCoefficients": big, "intensity": GLTF_INTENSITY_MOST}))
    assert str(raised.value).startswith(f"{tmp_path / 'light.json'}: ")
