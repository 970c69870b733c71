"""The numerical extremes: high orders, bright suns and ringing, half precision, degenerate
normals, odd texels and tiny maps (issue: numerical stability)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import mpmath
import numpy as np
import pytest
from conftest import SAMPLE_MAPS, SAMPLES, run_cli, run_snippet, unit_vectors, write_exr
from reference import cap_map, single_basis_function
from test_basis import _mpmath_real_sh

from shgen import ranges, sphere, windows
from shgen.basis import flat_index
from shgen.errors import ShgenError
from shgen.expr import Const, Function, interpret
from shgen.images import read_image
from shgen.inputs import ImageOptions, load_coefficients
from shgen.layouts import Equirect, assemble_faces
from shgen.model import Variant, build
from shgen.projection import basis_matrix, evaluate, project
from shgen.sphere import check_normals, fibonacci_directions

# Ramamoorthi and Hanrahan (2001), Table 1: Grace Cathedral, bands 0-2 (RGB).
GRACE_CATHEDRAL = [
    [0.79, 0.44, 0.54],
    [0.39, 0.35, 0.60],
    [-0.34, -0.18, -0.27],
    [-0.29, -0.06, 0.01],
    [-0.11, -0.05, -0.12],
    [-0.26, -0.22, -0.47],
    [-0.16, -0.09, -0.15],
    [0.56, 0.21, 0.14],
    [0.21, -0.05, -0.30],
]


def _coefficient_file(path: Path, rows) -> Path:
    path.write_text(json.dumps({"order": math.isqrt(len(rows)), "coefficients": np.asarray(rows).tolist()}))
    return path


def _sun_map(sun: float, height: int = 512) -> np.ndarray:
    """Sky of radiance 1 plus a disc of the given radiance over 1e-3 sr."""
    centre = np.array([0.3, 0.8, 0.52])
    centre /= np.linalg.norm(centre)
    cos_radius = 1.0 - 1e-3 / (2.0 * math.pi)
    return 1.0 + cap_map(height, centre, cos_radius, sun)


# High orders ---------------------------------------------------------------------------------


@pytest.mark.parametrize(("l", "tolerance"), [(30, 1e-12), (100, 1e-9)])
def test_basis_at_high_degree_against_mpmath(l: int, tolerance: float) -> None:
    mpmath.mp.dps = 50
    directions = np.concatenate([unit_vectors(5, seed=21), np.eye(3), -np.eye(3)])
    values = basis_matrix(l + 1, directions)
    assert np.all(np.isfinite(values))
    scale = math.sqrt((2 * l + 1) / (4 * math.pi))
    orders = range(-l, l + 1) if l <= 30 else [0, 1, -2, 17, -50, 51, -98, 99, 100, -100]
    for m in orders:
        exact = np.array([_mpmath_real_sh(l, m, d) for d in directions])
        ours = values[:, flat_index(l, m)]
        sizable = np.abs(exact) > 1e-10 * scale  # relative error where the value is not ~0
        assert np.all(np.abs(ours - exact)[sizable] <= tolerance * np.abs(exact)[sizable]), m
        assert np.all(np.abs(ours - exact)[~sizable] <= tolerance * scale), m


@pytest.mark.parametrize(("l", "m"), [(29, 17), (29, -29), (20, 0), (25, -4)])
def test_order_30_projection_recovers_one_basis_function(l: int, m: int) -> None:
    order = 30
    values = single_basis_function(l, m, sphere.equirect_directions(512, 1024))
    np.testing.assert_allclose(
        values[::97, ::89],
        basis_matrix(l + 1, sphere.equirect_directions(512, 1024)[::97, ::89].reshape(-1, 3))[
            :, flat_index(l, m)
        ].reshape(values[::97, ::89].shape),
        atol=1e-12,
    )
    pixels = np.repeat(values[:, :, None], 3, axis=2).astype(np.float32)
    coefficients = project(Equirect(pixels), order)[:, 0]
    expected = np.zeros(order * order)
    expected[flat_index(l, m)] = 1.0
    assert np.abs(coefficients - expected).max() < 1e-3


# Bright suns and ringing ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def sun_file(tmp_path_factory) -> Path:
    return write_exr(tmp_path_factory.mktemp("sun") / "sun.exr", _sun_map(1e5))


def test_bright_sun_rings_negative_and_says_where(sun_file, tmp_path) -> None:
    output = tmp_path / "sun.glsl"
    result = run_cli("emit", sun_file, "--lang", "glsl", "--quantity", "irradiance", "-o", output)
    assert result.code == 0
    assert "goes negative" in result.stderr and "--window auto" in result.stderr
    minimum = float(result.stderr.split("minimum ")[1].split()[0])
    assert -0.9 < minimum < -0.7  # the sky alone gives pi; the sun's ringing takes it below zero
    assert "Warning: the emitted irradiance goes negative" in output.read_text()


def test_auto_window_removes_the_ringing_and_reports_the_peak_loss(sun_file, tmp_path) -> None:
    output = tmp_path / "auto.glsl"
    result = run_cli("emit", sun_file, "--lang", "glsl", "--quantity", "irradiance", "--window", "auto", "-o", output)
    assert result.code == 0 and "goes negative" not in result.stderr
    text = output.read_text()
    assert "Window: hann of width" in text and "the peak drops by" in text
    coefficients = load_coefficients([str(sun_file)], 3, ImageOptions()).values
    built = build(coefficients, Variant("irradiance", "folded", "high", 0.0, "auto"))
    normals = fibonacci_directions(40000)
    emitted = interpret(built.function, normals)
    assert emitted.min() >= -1e-6 * emitted.max()
    assert 0.0 < built.prepared.peak_loss < 0.5
    assert run_cli("validate", output).code == 0


@pytest.mark.parametrize("order", [2, 3, 5, 7])
def test_auto_window_is_non_negative_at_every_order(sun_file, order: int) -> None:
    coefficients = load_coefficients([str(sun_file)], order, ImageOptions()).values
    for quantity in ("irradiance", "sky"):
        prepared = build(coefficients, Variant(quantity, "folded", "high", 0.0, "auto")).prepared
        assert prepared.lowest is not None and prepared.lowest.value >= -1e-6 * prepared.peak


@pytest.mark.parametrize("name", ["hann", "lanczos", "sinc4"])
def test_named_windows(name: str) -> None:
    factors = windows.band_window(name, 5)
    assert factors[0] == 1.0 and np.all(np.diff(factors) < 0) and np.all(factors > 0)


def test_directional_light_textbook_figures(tmp_path) -> None:
    light = np.array([0.1, 0.7, -0.4])
    light /= np.linalg.norm(light)
    rows = np.repeat(basis_matrix(3, light[None])[0][:, None], 3, axis=1)  # a delta of unit power
    source = _coefficient_file(tmp_path / "light.json", rows)
    output = tmp_path / "light.glsl"
    assert run_cli("emit", source, "--lang", "glsl", "--quantity", "irradiance", "-o", output).code == 0
    normals = fibonacci_directions(200000)
    exact = np.maximum(normals @ light, 0.0)
    approximation = interpret(build(rows, Variant("irradiance", "folded", "high", 0.0)).function, normals)[:, 0]
    error = approximation - exact
    assert np.abs(error).max() == pytest.approx(0.09375, abs=2e-4)
    assert np.sqrt(np.mean(error**2)) == pytest.approx(0.0361, abs=2e-4)
    assert approximation.min() == pytest.approx(-0.0396, abs=2e-4)
    gpu = run_snippet("glsl", output.read_text(), "shIrradiance", normals[:4096])[:, 0]
    np.testing.assert_allclose(gpu, approximation[:4096], atol=1e-6)


# Half precision ------------------------------------------------------------------------------


def _half_errors(coefficients: np.ndarray, form: str) -> tuple[float, float, float]:
    built = build(coefficients, Variant("radiance", form, "medium", 0.0))
    normals = check_normals(8192)
    half = interpret(built.function, normals, np.float16)
    exact = evaluate(coefficients, normals, "radiance")
    peak = np.abs(exact).max()
    bright = np.abs(exact) >= 0.1 * peak
    relative = (np.abs(half - exact)[bright] / np.abs(exact)[bright]).max()
    return float(np.abs(half - exact).max() / peak), float(relative), ranges.largest_value(built.function)


HALF_CASES = [
    *((name, order, form) for name in SAMPLE_MAPS for order in (3, 5, 9) for form in ("folded", "recurrence")),
    *((name, order, "packed") for name in SAMPLE_MAPS for order in (3, 5)),
    *(
        (case, 3, form)
        for case in ("grace x 2e4", "sun 1e6")
        for form in ("folded", "folded-uniform", "packed", "recurrence")
    ),
]


@pytest.mark.parametrize(("case", "order", "form"), HALF_CASES)
def test_half_precision_stays_in_range_and_accurate(case: str, order: int, form: str, tmp_path) -> None:
    if case == "grace x 2e4":
        coefficients = np.array(GRACE_CATHEDRAL) * 2e4
    elif case == "sun 1e6":
        sun = write_exr(tmp_path / "sun6.exr", _sun_map(1e6, height=256))
        coefficients = load_coefficients([str(sun)], order, ImageOptions()).values
    else:
        coefficients = load_coefficients([str(SAMPLES / f"{case}.exr")], order, ImageOptions()).values
    absolute, relative, largest = _half_errors(coefficients, form)
    assert largest <= ranges.HALF_LIMIT
    assert absolute <= 2e-3 and relative <= 0.01


def test_half_precision_scale_is_emitted_at_full_precision(tmp_path) -> None:
    source = _coefficient_file(tmp_path / "grace.json", np.array(GRACE_CATHEDRAL) * 2e4)
    for lang, pattern in {
        "glsl-es": "highp vec3 result = ",
        "hlsl": "float3 result = (float3)(",
        "metal": "float3 result = float3(",
    }.items():
        output = tmp_path / f"g-{lang}.h"
        assert run_cli("emit", source, "--lang", lang, "--precision", "medium", "-o", output).code == 0
        text = output.read_text()
        assert pattern in text and "scaled back at full precision" in text
        factor = float(text.split("return result * ")[1].split()[0].rstrip("f;"))
        assert factor > 1.0 and math.log2(factor).is_integer()  # exact in binary
        assert run_cli("validate", output).code == 0


def test_a_medium_body_that_cannot_fit_is_refused() -> None:
    with pytest.raises(ShgenError, match="use --precision high"):
        ranges.check_range(Function((), Const((1e5, 1e5, 1e5))), "medium")


# Normals -------------------------------------------------------------------------------------


@pytest.mark.parametrize("lang", ["glsl", "metal"])
def test_normalize_handles_zero_nan_and_unnormalized_normals(tmp_path, lang: str) -> None:
    plain, normalized = tmp_path / f"plain-{lang}.h", tmp_path / f"normalized-{lang}.h"
    source = SAMPLES / "courtyard.exr"
    assert run_cli("emit", source, "--lang", lang, "-o", plain).code == 0
    assert run_cli("emit", source, "--lang", lang, "--normalize", "-o", normalized).code == 0
    coefficients = load_coefficients([str(source)], 3, ImageOptions()).values
    unit = check_normals(500)
    reference = evaluate(coefficients, unit, "radiance")
    peak = np.abs(reference).max()
    band_zero = coefficients[0] * (1.0 / math.sqrt(4 * math.pi))  # radiance: A_0 / pi = 1
    odd = np.array([[0.0, 0.0, 0.0], [np.nan, 0.2, 0.3]])
    axes = np.concatenate([np.eye(3), -np.eye(3)])
    # Each snippet runs once, over all the normals: the odd ones, the unit ones scaled by 0.9
    # and by 1.1, and the axes.
    normals = np.concatenate([odd, unit * 0.9, unit * 1.1, axes])
    ends = np.cumsum([len(odd), len(unit), len(unit), len(axes)])
    off = np.split(run_snippet(lang, plain.read_text(), "shRadiance", normals), ends[:-1])
    fixed = np.split(run_snippet(lang, normalized.read_text(), "shRadiance", normals), ends[:-1])
    np.testing.assert_allclose(fixed[0], np.stack([band_zero, band_zero]), rtol=1e-6)
    for part in (1, 2):
        assert np.abs(off[part] - reference).max() > 0.01 * peak  # the error an unnormalized normal makes
        assert np.abs(fixed[part] - reference).max() < 1e-6 * peak  # and none with --normalize
    np.testing.assert_allclose(off[3], evaluate(coefficients, axes, "radiance"), rtol=2e-7, atol=1e-7 * peak)


# Texels and resolutions ----------------------------------------------------------------------


def test_negative_texels_warn_or_clamp(tmp_path) -> None:
    pixels = np.ones((16, 32, 3), np.float32)
    pixels[5, 9, 2] = -0.5
    source = write_exr(tmp_path / "neg.exr", pixels)
    kept = run_cli("bake", source, "-o", tmp_path / "kept.json")
    assert kept.code == 0 and "1 texel(s) have negative values, the lowest -0.5 at row 5, column 9" in kept.stderr
    clamped = run_cli("bake", source, "--negative", "clamp", "-o", tmp_path / "clamped.json")
    assert clamped.code == 0 and "clamped to 0" in clamped.stderr
    low = json.loads((tmp_path / "kept.json").read_text())["coefficients"][0][2]
    high = json.loads((tmp_path / "clamped.json").read_text())["coefficients"][0][2]
    assert low < high


def test_too_small_images_warn_with_the_expected_error(tmp_path) -> None:
    tiny = write_exr(tmp_path / "tiny.exr", np.ones((8, 16, 3)))
    result = run_cli("bake", tiny, "--order", 9, "-o", tmp_path / "t.json")
    assert result.code == 0 and "fewer than 4 each" in result.stderr and "expect coefficient errors" in result.stderr
    faces = [write_exr(tmp_path / f"f{k}.exr", np.ones((4, 4, 3))) for k in range(6)]
    result = run_cli("bake", *faces, "--order", 7, "-o", tmp_path / "f.json")
    assert result.code == 0 and "smaller than band 6" in result.stderr
    quiet = run_cli("bake", SAMPLES / "studio.exr", "--order", 9, "--negative", "clamp", "-o", tmp_path / "s.json")
    assert "expect coefficient errors" not in quiet.stderr
    with pytest.raises(ShgenError, match="no texels"):
        assemble_faces([np.zeros((0, 0, 3))] * 6, ["f"] * 6)


@pytest.mark.parametrize("scale", [1e-30, 1e-40])
def test_tiny_maps_scale_exactly(tmp_path, scale: float) -> None:
    base = load_coefficients([str(SAMPLES / "courtyard.exr")], 3, ImageOptions()).values
    pixels = read_image(SAMPLES / "courtyard.exr").pixels.astype(np.float64)
    source = write_exr(tmp_path / "dim.exr", (pixels * scale).astype(np.float32))
    dim = load_coefficients([str(source)], 3, ImageOptions()).values
    tolerance = 1e-6 if scale >= 1e-37 else 2e-3  # float32 subnormal texels keep fewer digits
    np.testing.assert_allclose(dim / scale, base, rtol=0, atol=tolerance * np.abs(base).max())
    built = build(dim, Variant("radiance", "folded", "high", 0.0))
    normals = check_normals(500)
    result = interpret(built.function, normals, np.float32)
    expected = evaluate(dim, normals, "radiance")
    assert np.abs(result - expected).max() <= 1e-5 * np.abs(expected).max()
    assert np.abs(result).max() > 0.0
