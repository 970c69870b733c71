"""Results computed from image files are remembered for the rest of the process (emitting one
map in five languages reads it once), and never outlive the bytes they came from: a file
rewritten in place or replaced is read again, a warning the map earned is given by every
command that uses it, and no caller can change what the next one gets."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
import reference
from conftest import run_cli, write_exr

from shgen import inputs
from shgen.inputs import ImageOptions, load_coefficients


def _map(level: float, negative: bool = False) -> np.ndarray:
    pixels = np.full((16, 32, 3), level, dtype=np.float32)
    pixels[2, 3] = [2.0 * level, 0.5 * level, level]
    if negative:
        pixels[5, 9] = -0.5
    return pixels


def _band_zero(path) -> float:
    return float(reference.project(reference.read_image(path), 1)[0, 0])


@pytest.mark.parametrize("how", ["in place", "renamed over"])
def test_a_changed_file_is_read_again(tmp_path, how: str) -> None:
    path = tmp_path / "map.exr"
    write_exr(path, _map(1.0))
    first = load_coefficients([str(path)], 2, ImageOptions()).values[0, 0]
    if how == "in place":  # the same inode, rewritten at once (within the clock's tick)
        inode = path.stat().st_ino
        write_exr(tmp_path / "other.exr", _map(3.0))
        path.write_bytes((tmp_path / "other.exr").read_bytes())
        assert path.stat().st_ino == inode
    else:
        write_exr(tmp_path / "other.exr", _map(3.0))
        os.replace(tmp_path / "other.exr", path)
    second = load_coefficients([str(path)], 2, ImageOptions()).values[0, 0]
    assert first == pytest.approx(_band_zero(tmp_path / "map.exr") / 3.0, rel=1e-6)
    assert second == pytest.approx(_band_zero(path), rel=1e-6) and second != first


def test_the_second_use_is_remembered_and_says_the_maps_warning_again(tmp_path) -> None:
    path = write_exr(tmp_path / "map.exr", _map(1.0, negative=True))
    inputs._REMEMBERED.clear()
    outputs = []
    for lang in ("glsl", "hlsl"):
        result = run_cli("emit", path, "--lang", lang, "-o", tmp_path / f"f.{lang}")
        assert result.code == 0 and "1 texel(s) have negative values" in result.stderr, result.stderr
        outputs.append(result)
    assert len(inputs._REMEMBERED) == 1  # one map, one order, one way of reading it
    baked = run_cli("bake", path, "--order", 3, "-o", tmp_path / "c.json")
    assert "1 texel(s) have negative values" in baked.stderr
    expected = reference.project(reference.read_image(path), 3)
    assert np.allclose(json.loads((tmp_path / "c.json").read_text())["coefficients"], expected, rtol=1e-6, atol=1e-9)


def test_a_remembered_result_cannot_be_changed_by_its_user(tmp_path) -> None:
    path = write_exr(tmp_path / "map.exr", _map(1.0))
    coefficients = load_coefficients([str(path)], 2, ImageOptions())
    with pytest.raises(ValueError, match="read-only"):
        coefficients.values[0, 0] = 0.0
    assert load_coefficients([str(path)], 2, ImageOptions()).values[0, 0] == pytest.approx(_band_zero(path))


def test_a_file_that_cannot_be_looked_at_fails_as_it_would(tmp_path) -> None:
    result = run_cli("bake", tmp_path / "missing.exr", "-o", tmp_path / "c.json")
    assert result.code == 2 and "missing.exr" in result.stderr and len(result.stderr.splitlines()) == 1
