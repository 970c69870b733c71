"""Values from published definitions, not from shgen: the sRGB decoding of IEC 61966-2-1 at
known codes, each band window's factors evaluated by hand from its formula, and what
`--nonfinite clamp` puts in place of each kind of non-finite texel."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest
import reference
from conftest import baked, write_exr

from shgen.images import read_image
from shgen.windows import band_window


def _png(path: Path, codes: list[int]) -> Path:
    pixels = np.array(codes, dtype=np.uint8).reshape(1, len(codes), 1).repeat(3, axis=2)
    output = oiio.ImageOutput.create(str(path))
    assert output.open(str(path), oiio.ImageSpec(len(codes), 1, 3, oiio.UINT8)) and output.write_image(pixels)
    output.close()
    return path


def test_srgb_codes_decode_to_the_iec_61966_2_1_values(tmp_path) -> None:
    # IEC 61966-2-1: V <= 0.04045 -> V / 12.92, else ((V + 0.055) / 1.055)^2.4, with V = code / 255.
    published = {0: 0.0, 10: 0.003035270, 128: 0.2158605, 188: 0.5028865, 255: 1.0}
    pixels = read_image(_png(tmp_path / "codes.png", list(published))).pixels[0, :, 0]
    np.testing.assert_allclose(pixels, list(published.values()), rtol=2e-7, atol=1e-9)


@pytest.mark.parametrize("name", ["hann", "lanczos", "sinc4"])
def test_window_factors_follow_their_formula(name: str) -> None:
    for order in (3, 5, 9):
        np.testing.assert_allclose(
            band_window(name, order), reference.window_factors(name, order), rtol=1e-14, atol=1e-15
        )


def test_lanczos_at_order_5_is_the_tabulated_sinc() -> None:
    np.testing.assert_allclose(band_window("lanczos", 5), [1.0, 0.9355, 0.7568, 0.5046, 0.2339], atol=5e-5)


def test_nonfinite_clamp_puts_the_largest_finite_value_for_inf_and_zero_for_the_rest(tmp_path) -> None:
    pixels = np.full((8, 16, 3), 2.0, np.float32)
    pixels[1, 1] = 7.0  # the largest finite value
    marked = {(2, 3): np.inf, (4, 5): -np.inf, (6, 7): np.nan}
    for (row, column), value in marked.items():
        pixels[row, column] = value
    write_exr(tmp_path / "odd.exr", pixels)
    fixed = pixels.copy()
    fixed[2, 3], fixed[4, 5], fixed[6, 7] = 7.0, 0.0, 0.0
    write_exr(tmp_path / "fixed.exr", fixed)
    odd = baked(tmp_path / "odd.json", tmp_path / "odd.exr", "--nonfinite", "clamp")
    expected = baked(tmp_path / "fixed.json", tmp_path / "fixed.exr")
    assert np.array_equal(odd, expected)  # the same texels, so the same doubles
