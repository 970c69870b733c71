"""OpenEXR's luminance and chroma channels (Y, RY, BY) are read as the RGB they stand for:
R = Y (1 + RY), B = Y (1 + BY) and G from Y = wR R + wG G + wB B, the weights being the Y row of
Rec. 709's RGB to XYZ matrix (worked out here from its primaries and D65). Written for the
mutant the second reading of the record found not equivalent (docs/mutation-review.md: the
reader's rows_66 took the channels in stored order, swapping RY and BY)."""

from __future__ import annotations

import json

import numpy as np
import reference
from values.written import write_image

from shgen.cli import main

PRIMARIES = np.array([[0.64, 0.33], [0.30, 0.60], [0.15, 0.06]])  # Rec. 709 red, green, blue
WHITE = np.array([0.3127, 0.3290])  # D65


def _luminance_weights() -> np.ndarray:
    xyz = np.array([[x / y, 1.0, (1.0 - x - y) / y] for x, y in PRIMARIES]).T  # columns: X, Y, Z per primary
    white = np.array([WHITE[0] / WHITE[1], 1.0, (1.0 - WHITE.sum()) / WHITE[1]])
    scale = np.linalg.solve(xyz, white)
    return xyz[1] * scale


def test_y_ry_by_is_read_as_the_rgb_it_stands_for(tmp_path) -> None:
    rng = np.random.default_rng(11)
    luminance = 0.5 + rng.random((16, 32, 1))
    ry = 0.2 * rng.random((16, 32, 1)) - 0.1
    by = -0.3 * rng.random((16, 32, 1))
    stored = np.concatenate([luminance, ry, by], axis=-1).astype(np.float32)
    path = write_image(tmp_path / "yc.exr", stored, names=("Y", "RY", "BY"))
    y, ry, by = (stored[..., k].astype(np.float64) for k in range(3))
    weights = _luminance_weights()
    red, blue = y * (1 + ry), y * (1 + by)
    green = (y - weights[0] * red - weights[2] * blue) / weights[1]
    expected = reference.project(np.stack([red, green, blue], axis=-1), 2)
    assert main(["bake", str(path), "--order", "2", "-o", str(tmp_path / "c.json")]) == 0
    baked = np.array(json.loads((tmp_path / "c.json").read_text())["coefficients"])
    np.testing.assert_allclose(baked, expected, rtol=1e-5, atol=1e-7)
    assert abs(expected[0, 0] - expected[0, 2]) > 0.1 * expected[0, 0]  # red and blue differ: a swap shows
