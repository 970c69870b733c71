"""Layout detection and the texel checks of a whole image, at the cases the samples never
reach: a vertical cross whose width is no multiple of 4, every refusal word for word, a map
with nothing finite, the row a warning names, the count of negative texels."""

from __future__ import annotations

import numpy as np
import pytest

from shgen import diagnostics
from shgen.errors import ShgenError
from shgen.images import checked_pixels
from shgen.layouts import detect_layout, plan_single_image


def test_a_vertical_cross_of_any_width_is_recognised() -> None:
    assert detect_layout(200, 150) == "vcross"  # 150 is no multiple of 4
    assert detect_layout(150, 200) == "hcross"
    assert [plan_single_image(h, w, "auto").layout for h, w in ((8, 16), (6, 8), (8, 6), (2, 12), (12, 2))] == [
        "equirect",
        "hcross",
        "vcross",
        "hstrip",
        "vstrip",
    ]


def test_layout_refusals_word_for_word() -> None:
    with pytest.raises(ShgenError) as odd:
        detect_layout(10, 13)
    assert str(odd.value) == (
        "a 13x10 image fits no layout: expected an equirect (2:1), a horizontal cross (4:3),"
        " a vertical cross (3:4) or a strip (6:1 or 1:6)"
    )
    with pytest.raises(ShgenError) as equirect:
        plan_single_image(10, 30, "equirect")
    assert str(equirect.value) == "a 30x10 image is not an equirect map (width must be twice the height)"
    with pytest.raises(ShgenError) as faces:
        plan_single_image(10, 20, "faces")
    assert str(faces.value) == "--layout faces needs six face images, one per file"


def test_nothing_finite_clamps_to_zero() -> None:
    pixels = np.full((2, 2, 3), np.inf, np.float32)
    pixels[0, 0] = np.nan
    assert np.array_equal(checked_pixels(pixels, "map", "clamp", "keep"), np.zeros((2, 2, 3), np.float32))


def test_a_whole_image_is_refused_by_name_and_first_row() -> None:
    pixels = np.ones((3, 2, 3), np.float32)
    pixels[2, 1, 1] = np.nan
    with pytest.raises(ShgenError) as refused:
        checked_pixels(pixels, "sky.exr", "error", "keep")
    assert str(refused.value).startswith("sky.exr: 1 texel(s) are NaN or infinite, the first at row 2, column 1;")


def test_negatives_are_counted_and_clamped_on_request() -> None:
    pixels = np.ones((2, 3, 3), np.float32)
    pixels[1, 2] = [-0.5, 1.0, 1.0]
    pixels[0, 1] = [1.0, -0.25, -0.1]
    diagnostics.discard()
    kept = checked_pixels(pixels, "sky.exr", "error", "keep")
    assert np.array_equal(kept, pixels)
    assert diagnostics.pending() == [
        "shgen: warning: sky.exr: 2 texel(s) have negative values, the lowest -0.5 at row 1, column 2;"
        " kept (--negative clamp sets them to 0)"
    ]
    diagnostics.discard()
    clamped = checked_pixels(pixels, "sky.exr", "error", "clamp")
    assert np.array_equal(clamped, np.maximum(pixels, 0.0))
    diagnostics.discard()


def test_an_image_is_read_in_process_by_layer_and_refused_beyond_its_pixel_limit(tmp_path) -> None:
    # the command-line tests of the same run in a child process, out of mutation testing's sight
    from test_pipeline_safety import _write_channels

    from shgen.images import read_image

    rgb = 1.0 + np.random.default_rng(5).random((4, 8, 3))
    names = ("diffuse.R", "diffuse.G", "diffuse.B", "spec.R", "spec.G", "spec.B")
    path = _write_channels(tmp_path / "two.exr", names, np.concatenate([rgb, 2.0 * rgb], 2))
    assert np.array_equal(read_image(path, layer="spec").pixels, (2.0 * rgb).astype(np.float32))
    assert read_image(path, layer="spec").pixels.dtype == np.float32
    with pytest.raises(ShgenError, match="--max-pixels"):
        read_image(path, layer="diffuse", max_pixels=31)
    assert read_image(path, layer="diffuse", max_pixels=32).pixels.shape == (4, 8, 3)
