"""shgen.zh3's coefficient sets against the paper's formulas written out here (Roughton et
al., "ZH3: Quadratic Zonal Harmonics", I3D 2024): bands 0 and 1 kept, band 2 one zonal term
z Y_20(a . n) per channel about the luminance's band-1 axis a, with z the least-squares zonal
fit of band 2 (zonal_projection) or L0 (0.08 r + 0.6 r^2), r = |L1 . a| / L0 (hallucinated);
and channels with no light, or a band 0 below zero, which the estimate leaves without a term."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import reference

from shgen import zh3

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])
UNIT = math.sqrt(4.0 * math.pi / 5.0)  # z Y_20(a . n) = z UNIT sum_m Y_2m(a) Y_2m(n)


def _axis(coefficients: np.ndarray) -> np.ndarray:
    axis = coefficients[[3, 1, 2]] @ LUMINANCE
    return axis / np.linalg.norm(axis)


def _band_two(axis: np.ndarray, zonal: np.ndarray) -> np.ndarray:
    return UNIT * reference.real_sh(3, axis[None, :])[0, 4:9, None] * zonal[None, :]


def _estimate(coefficients: np.ndarray) -> np.ndarray:
    """The paper's z per channel; none where band 0 is not above zero."""
    axis = _axis(coefficients)
    band_zero = coefficients[0]
    zonal = np.zeros(coefficients.shape[1])
    for c in range(coefficients.shape[1]):
        if band_zero[c] > 0:
            r = abs(axis @ coefficients[[3, 1, 2], c]) / band_zero[c]
            zonal[c] = band_zero[c] * (0.08 * r + 0.6 * r * r)
    return zonal


def _order_three(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    coefficients = rng.normal(0.0, 0.4, (9, 3))
    coefficients[0] = [2.0, 1.5, 1.2]
    return coefficients


@pytest.mark.parametrize("seed", [1, 2])
def test_the_estimate_reads_bands_zero_and_one_of_any_order(seed: int) -> None:
    coefficients = _order_three(seed)
    expected = np.concatenate([coefficients[:4], _band_two(_axis(coefficients), _estimate(coefficients))])
    np.testing.assert_allclose(zh3.hallucinated(coefficients), expected, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(zh3.hallucinated(coefficients[:4]), expected, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("band_zero", [0.0, -0.5])
def test_channels_without_light_or_below_zero_get_no_term_and_no_warning(band_zero: float) -> None:
    coefficients = _order_three(3)[:4]
    coefficients[:, 1] = 0.0  # no light: 0 / 0
    coefficients[0, 2], coefficients[1:, 2] = band_zero, [0.3, 0.2, -0.1]  # band 1 over band 0 <= 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        estimated = zh3.hallucinated(coefficients)
    assert np.all(estimated[4:9, 1:] == 0.0) and np.all(np.isfinite(estimated))
    np.testing.assert_allclose(estimated[4:9, 0], _band_two(_axis(coefficients), _estimate(coefficients))[:, 0])


def test_the_zonal_fit_is_the_least_squares_zonal_part_of_band_two() -> None:
    coefficients = _order_three(4)
    axis = _axis(coefficients)
    # the zonal coefficient that minimises |band 2 - z UNIT Y_2(a)|: z = UNIT Y_2(a) . band 2
    # (|UNIT Y_2(a)|^2 = 1 by the addition theorem)
    direction = UNIT * reference.real_sh(3, axis[None, :])[0, 4:9]
    assert direction @ direction == pytest.approx(1.0, rel=1e-14)
    zonal = direction @ coefficients[4:9]
    expected = np.concatenate([coefficients[:4], _band_two(axis, zonal)])
    np.testing.assert_allclose(zh3.zonal_projection(coefficients), expected, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(zh3.zonal_projection(np.concatenate([coefficients, np.ones((7, 3))])), expected)


def test_no_band_one_means_no_axis_and_no_term() -> None:
    coefficients = _order_three(5)
    coefficients[1:4] = 0.0
    assert zh3.zonal_axis(coefficients) is None
    for made in (zh3.hallucinated(coefficients), zh3.zonal_projection(coefficients)):
        np.testing.assert_array_equal(made[4:9], 0.0)
        np.testing.assert_array_equal(made[:4], coefficients[:4])
    grey = _order_three(6)[:, :1]  # one channel: its own band 1 is the axis
    np.testing.assert_allclose(zh3.zonal_axis(grey), grey[[3, 1, 2], 0] / np.linalg.norm(grey[[3, 1, 2], 0]))


NOTE = "// The arrangement relies on |n| = 1 (the zonal term is written 3 t^2 - 1 with t = n.a)."


def _emitted(tmp_path, pixels: np.ndarray, form: str, keep: int = 9) -> str:
    """The GLSL of the form, from the map's coefficients with all but the first `keep` made 0."""
    import json

    from conftest import run_cli, write_exr

    image = write_exr(tmp_path / f"{form}.exr", pixels.astype(np.float32))
    baked = tmp_path / f"{form}.json"
    assert run_cli("bake", image, "--order", "3", "-o", baked).code == 0
    document = json.loads(baked.read_text())
    document["coefficients"] = [row if k < keep else [0.0, 0.0, 0.0] for k, row in enumerate(document["coefficients"])]
    baked.write_text(json.dumps(document))
    order = "3" if form == "zh3" else "2"
    snippet = tmp_path / f"{form}.glsl"
    result = run_cli("emit", baked, "--lang", "glsl", "--form", form, "--order", order, "-o", snippet)
    assert result.code == 0, result.stderr
    return snippet.read_text()


@pytest.mark.parametrize("form", ["zh3", "zh3-hallucinated"])
def test_a_map_with_no_band_one_is_its_constant_alone(tmp_path, form: str) -> None:
    text = _emitted(tmp_path, np.full((16, 32, 3), [0.5, 0.3, 0.2]), form, keep=1)
    assert NOTE in text  # the note stands whatever the terms
    assert "t2" not in text and "n.x" not in text and "n.y" not in text and "dot(" not in text


@pytest.mark.parametrize("form", ["zh3", "zh3-hallucinated"])
def test_a_white_map_splats_its_one_polynomial(tmp_path, form: str) -> None:
    rows = np.linspace(2.0, 0.2, 16)[:, None, None] * np.ones((16, 32, 3))  # bright above, grey
    text = _emitted(tmp_path, rows, form)
    assert NOTE in text and "float grey = " in text and "vec3(grey, grey, grey)" in text
    assert "float t2 = t * t;" in text
