"""The texel checks strip by strip, and the reader's own details, in this process: counts and
the lowest texel carried across strips, per-channel minima, clamping, a data window offset
differently in x and y, and truncated files of each kind refused with the decoder's words."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shgen import diagnostics, images
from shgen.errors import ShgenError
from shgen.images import TexelCheck, read_image


def _strips() -> list[tuple[int, np.ndarray]]:
    first = np.ones((2, 3, 3), np.float32)
    first[0, 1] = [-0.5, 2.0, 2.0]  # negative in the red channel only
    first[1, 2] = [2.0, -0.75, 0.0]  # in the green channel only: the lowest, at row 1, column 2
    first[1, 0] = [0.0, 0.0, 0.0]  # zero is not negative
    second = np.full((3, 3, 3), 0.5, np.float32)  # values in [0, 1) are not negative either
    second[2, 1] = [1.0, 1.0, -0.25]  # higher than the lowest so far, at a row number below it
    third = np.ones((2, 3, 3), np.float32)
    third[1, 1] = [-0.75, 1.0, 1.0]  # as low as the lowest, later: the first one stays named
    return [(0, first), (2, second), (5, third)]


@pytest.mark.parametrize("negative", ["keep", "clamp"])
def test_negatives_are_counted_across_strips_and_the_first_lowest_is_named(negative: str) -> None:
    check = TexelCheck("sky.exr", "error", negative)
    diagnostics.discard()
    for top, pixels in _strips():
        original = pixels.copy()
        returned = check.apply(top, pixels)
        expected = np.maximum(original, 0.0) if negative == "clamp" else original
        assert np.array_equal(returned, expected) and returned.dtype == np.float32
    assert (check.negatives, check.lowest) == (4, (-0.75, 1, 2))
    check.finish()
    verdict = "clamped to 0" if negative == "clamp" else "kept (--negative clamp sets them to 0)"
    assert diagnostics.pending() == [
        f"shgen: warning: sky.exr: 4 texel(s) have negative values, the lowest -0.75 at row 1, column 2; {verdict}"
    ]
    diagnostics.discard()


def test_a_strip_without_negatives_leaves_the_count_alone() -> None:
    check = TexelCheck("sky.exr", "error", "keep")
    pixels = np.zeros((2, 4, 3), np.float32)
    pixels[1, 3, 1] = -2.0
    check.apply(7, pixels)
    check.apply(9, np.zeros((3, 4, 3), np.float32))
    assert (check.negatives, check.lowest) == (1, (-2.0, 8, 3))
    diagnostics.discard()
    TexelCheck("sky.exr", "error", "keep").finish()
    assert diagnostics.pending() == []


def test_a_data_window_offset_differently_in_x_and_y_is_cut_to_the_display_window(tmp_path: Path) -> None:
    oiio = images._import_oiio()
    spec = oiio.ImageSpec(10, 7, 3, oiio.FLOAT)
    spec.x, spec.y = -3, -1
    spec.full_x, spec.full_y, spec.full_width, spec.full_height = 0, 0, 6, 4
    rows, columns = np.mgrid[-1:6, -3:7]
    path = tmp_path / "window.exr"
    out = oiio.ImageOutput.create(str(path))
    out.open(str(path), spec)
    out.write_image(np.stack([columns, rows, np.ones_like(rows)], -1).astype(np.float32))
    out.close()
    pixels = read_image(path).pixels
    assert pixels.shape == (4, 6, 3)
    assert np.array_equal(pixels[..., 0], np.tile(np.arange(6.0), (4, 1)))
    assert np.array_equal(pixels[..., 1], np.tile(np.arange(4.0)[:, None], (1, 6)))


def _write(path: Path, pixels: np.ndarray, basetype: object) -> Path:
    oiio = images._import_oiio()
    out = oiio.ImageOutput.create(str(path))
    out.open(str(path), oiio.ImageSpec(pixels.shape[1], pixels.shape[0], 3, basetype))
    out.write_image(pixels)
    out.close()
    return path


def test_eight_bit_values_decode_by_the_srgb_curve_in_process(tmp_path: Path) -> None:
    oiio = images._import_oiio()
    pixels = np.zeros((2, 2, 3), np.float32)
    pixels[0, 0], pixels[0, 1], pixels[1, 0], pixels[1, 1] = 128 / 255, 188 / 255, 1.0, 0.0
    image = read_image(_write(tmp_path / "grey.png", pixels, oiio.UINT8))
    assert image.encoding == "srgb"  # IEC 61966-2-1 at 128, 188, 255 and 0
    assert image.pixels[:, :, 0].tolist() == [
        [pytest.approx(0.2158605, abs=1e-7), pytest.approx(0.5028865, abs=1e-7)],
        [1.0, 0.0],
    ]


# What OpenImageIO's decoders say when the file ends early (JPEG's decoder hands back the rows
# it has with the error set; the others hand back nothing).
TRUNCATED = {
    "exr": "Some scanline chunks were missing or corrupted",
    "hdr": "Read error on scanline",
    "png": "Read error: hit end of file in png reader",
    "tif": "TIFFReadRawStrip failed reading line y=0",
    "jpg": "JPEG error: Premature end of JPEG file",
}


@pytest.mark.parametrize("extension", sorted(TRUNCATED))
def test_a_truncated_file_is_refused_in_the_decoders_words(tmp_path: Path, extension: str) -> None:
    oiio = images._import_oiio()
    basetype = {"exr": oiio.HALF, "hdr": oiio.FLOAT, "tif": oiio.UINT16}.get(extension, oiio.UINT8)
    pixels = np.random.default_rng(1).random((32, 64, 3)).astype(np.float32)
    whole = _write(tmp_path / f"whole.{extension}", pixels, basetype)
    cut = tmp_path / f"cut.{extension}"
    cut.write_bytes(whole.read_bytes()[: whole.stat().st_size // 2])
    with pytest.raises(ShgenError) as refused:
        read_image(cut)
    prefix = f"{cut}: the file is truncated or corrupt: {TRUNCATED[extension]}"
    assert str(refused.value).startswith(prefix) and "\n" not in str(refused.value)
