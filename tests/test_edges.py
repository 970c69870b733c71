"""Edges the mutation run found untested: narrowed windows, layout shape refusals word for word,
images read in many strips, colour-space names. Expected values come from the formulas, the
conventions' layouts (tests/reference.py) and the texts the tool promises."""

from __future__ import annotations

import numpy as np
import pytest
import reference
from conftest import baked, run_cli, write_exr

from shgen import images
from shgen.windows import band_window


@pytest.mark.parametrize("name", ["hann", "lanczos", "sinc4"])
def test_a_narrowed_window_is_zero_beyond_its_width(name: str) -> None:
    # w(l / h) with h = 2.5 at order 6: bands 3, 4 and 5 lie at or beyond x = 1 and get 0.
    expected = reference.window_factors(name, 6, 2.5)
    np.testing.assert_allclose(band_window(name, 6, 2.5), expected, rtol=1e-14, atol=1e-15)
    assert list(band_window(name, 6, 2.5)[3:]) == [0.0, 0.0, 0.0]


@pytest.mark.parametrize(
    ("layout", "width", "height"),
    [
        ("hcross", 64, 47),
        ("hcross", 63, 48),
        ("hcross", 64, 44),
        ("vcross", 48, 60),
        ("hstrip", 96, 15),
        ("vstrip", 16, 95),
    ],
)
def test_an_image_that_does_not_fit_its_layout_is_refused(tmp_path, layout: str, width: int, height: int) -> None:
    path = write_exr(tmp_path / "odd.exr", np.ones((height, width, 3), np.float32))
    result = run_cli("bake", path, "--layout", layout, "-o", tmp_path / "c.json")
    faces = {"hcross": "4x3", "vcross": "3x4", "hstrip": "6x1", "vstrip": "1x6"}[layout]
    assert result.code == 2
    assert result.stderr.strip().endswith(f"a {width}x{height} image does not fit the {layout} layout ({faces} faces)")


def test_face_files_that_are_no_cube_are_refused_word_for_word(tmp_path) -> None:
    def faces(shapes):
        return [write_exr(tmp_path / f"f{k}.exr", np.ones((*shape, 3), np.float32)) for k, shape in enumerate(shapes)]

    def refusal(paths) -> str:
        result = run_cli("bake", *paths, "-o", tmp_path / "c.json")
        assert result.code == 2 and result.stderr.count("\n") == 1
        return result.stderr.strip()

    assert refusal(faces([(8, 8)] * 5 + [(8, 9)])).endswith("f5.exr: a cube face must be square, this one is 9x8")
    assert refusal(faces([(8, 8)] * 5 + [(4, 4)])).endswith(
        "the six cube faces differ in size (+X 8, -X 8, +Y 8, -Y 8, +Z 8, -Z 4)"
    )
    one_texel = faces([(1, 1)] * 6)
    result = run_cli("bake", *one_texel, "--order", 1, "-o", tmp_path / "c.json")
    assert result.code == 0, result.stderr  # a 1x1 face is a cube map, if a coarse one


@pytest.mark.parametrize("layout", ["hcross", "vcross", "hstrip", "vstrip"])
def test_a_layout_read_in_many_strips_is_the_layout_read_at_once(tmp_path, monkeypatch, layout: str) -> None:
    """Strips of 5 rows cut every face cell at other rows than its own: the baked coefficients
    must not change, and must be those of the faces the reference composes."""
    rng = np.random.default_rng(5)
    faces = [rng.uniform(0.5, 2.0, (24, 24, 3)).astype(np.float32) for _ in range(6)]
    path = write_exr(tmp_path / f"{layout}.exr", reference.compose(faces, layout))
    whole = baked(tmp_path / "whole.json", path, "--layout", layout, "--order", 4)
    width = reference.compose(faces, layout).shape[1]
    monkeypatch.setattr(images, "STRIP_BYTES", 12 * width * 5)
    strips = baked(tmp_path / "strips.json", path, "--layout", layout, "--order", 4)
    np.testing.assert_allclose(strips, whole, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(whole, reference.project(faces, 4), rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize(
    ("declared", "linear"),
    [
        *[("raw", True), ("acescg", True), ("aces2065-1", True), ("scene_linear", True), ("lin_rec709", True)],
        *[("linear", True), ("rec709_linear", True), ("srgb", False), ("rec709", False), ("", False)],
    ],
)
def test_colour_space_names_that_mean_linear(declared: str, linear: bool) -> None:
    # OpenImageIO's and OpenColorIO's names (lower-cased, as the reader compares them): the
    # linear ones and the lin_ / _linear families, against display encodings. Files cannot carry
    # most of them (PNG stores only a gamma), so the reader's test of the name is checked.
    assert images._is_linear_name(declared) is linear


def _bake(tmp_path, pixels: np.ndarray, name: str, *options: object) -> np.ndarray:
    return baked(tmp_path / f"{name}.json", write_exr(tmp_path / f"{name}.exr", pixels), *options)


def test_nonfinite_zero_and_a_dim_clamp_by_value(tmp_path) -> None:
    pixels = np.full((8, 16, 3), 0.25, np.float32)  # every finite value below 1
    pixels[2, 3], pixels[4, 5], pixels[6, 7] = np.inf, -np.inf, np.nan
    zeroed, clamped = pixels.copy(), pixels.copy()
    zeroed[2, 3] = zeroed[4, 5] = zeroed[6, 7] = 0.0
    clamped[2, 3], clamped[4, 5], clamped[6, 7] = 0.25, 0.0, 0.0  # +Inf -> the largest finite value
    assert np.array_equal(_bake(tmp_path, pixels, "zero", "--nonfinite", "zero"), _bake(tmp_path, zeroed, "zeroed"))
    assert np.array_equal(_bake(tmp_path, pixels, "clamp", "--nonfinite", "clamp"), _bake(tmp_path, clamped, "clamped"))


def test_nonfinite_texels_are_counted_over_every_strip(tmp_path, monkeypatch) -> None:
    pixels = np.ones((32, 64, 3), np.float32)
    pixels[3, 10, 1], pixels[17, 2, 0], pixels[30, 63, 2] = np.nan, np.inf, -np.inf
    write_exr(tmp_path / "bad.exr", pixels)
    monkeypatch.setattr(images, "STRIP_BYTES", 12 * 64 * 4)  # strips of 4 rows
    result = run_cli("bake", tmp_path / "bad.exr", "-o", tmp_path / "bad.json")
    assert result.code == 2
    assert "3 texel(s) are NaN or infinite, the first at row 3, column 10" in result.stderr


def test_solid_angles_of_large_faces_row_by_row(monkeypatch) -> None:
    # Faces above CACHED_FACE_SIZE compute the rows asked for; the same exact values.
    from shgen import sphere

    monkeypatch.setattr(sphere, "CACHED_FACE_SIZE", 4)
    np.testing.assert_allclose(sphere.cube_row_solid_angles(8, 2, 5), reference.face_solid_angles(8)[2:5], rtol=1e-13)
    np.testing.assert_allclose(sphere.cube_row_solid_angles(8, 0, 8), reference.face_solid_angles(8), rtol=1e-13)


def test_a_coarse_grid_says_the_coefficient_error_to_expect(tmp_path) -> None:
    # 8 x 16 texels for order 8 (64 coefficients): the warning gives max |G - I| of the Gram
    # matrix of the basis summed over the texels, which the reference computes on its own.
    path = write_exr(tmp_path / "coarse.exr", np.ones((8, 16, 3), np.float32))
    result = run_cli("bake", path, "--order", 8, "-o", tmp_path / "c.json")
    assert result.code == 0, result.stderr
    directions = reference.equirect_directions(8, 16).reshape(-1, 3)
    basis = reference.real_sh(8, directions)
    gram = basis.T @ (basis * reference.equirect_solid_angles(8, 16).reshape(-1, 1))
    defect = np.abs(gram - np.eye(64)).max()
    assert f"128 texels for 64 coefficients (fewer than 4 each): expect coefficient errors of about {defect:.2g}" in (
        result.stderr
    )
