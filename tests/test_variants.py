"""Variants: forms, precisions, pruning, chroma collapse, costs, the trade-off and --max-error."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import SAMPLES, run_cli, run_snippet

from shgen.cost import measure_cost
from shgen.expr import interpret
from shgen.forms import FORMS, build_function, prepare
from shgen.inputs import ImageOptions, load_coefficients
from shgen.model import Variant, build
from shgen.polynomial import expand, reduce_on_sphere
from shgen.projection import evaluate
from shgen.sphere import check_normals

FOREST = SAMPLES / "forest.exr"


@pytest.fixture(scope="module")
def forest16() -> np.ndarray:
    return load_coefficients([str(FOREST)], 16, ImageOptions()).values


def _emit_sky(order: int, form: str, output: Path):
    return run_cli(
        "emit", FOREST, "--order", order, "--form", form, "--quantity", "sky", "--lang", "glsl", "-o", output
    )


def _grey_file(path: Path, colour: tuple[float, float, float]) -> Path:
    grey = np.random.default_rng(4).normal(size=9)
    grey[0] = 3.0
    rows = [[float(g * c) for c in colour] for g in grey]
    path.write_text(json.dumps({"order": 3, "coefficients": rows}))
    return path


# Scalar operations of forest.exr's functions (RGB, every coefficient non-zero), as SPIR-V counts
# them after spirv-opt -O: (quantity, order) -> (folded, folded-uniform, packed, recurrence). The
# folded form is Horner's scheme over the monomials left once z^2 = 1 - x^2 - y^2: one
# multiply-add per monomial after the first, per channel, so 3 (T - 1) for T monomials: T = 1,
# 4, 9 at orders 1-3, 16 and 25 for the sky at orders 4 and 5 (radiance at order 4 is order 3:
# A_3 = 0). folded-uniform is the same arithmetic, its vec3 constants read from uniforms; at
# order 1 the map is grey, one constant times its colour, which spirv-opt folds away between
# literals (0) but not with the colour in a uniform (3 multiplies), as packed (3). Packed order
# 2 is three dot4s; order 3 the engines' seven-vec4 layout: six dot4s (24), three adds, the six
# quadratic monomials (five multiplies, one multiply-add, x^2 - y^2).
EXACT_COSTS = {
    ("radiance", 1): (0, 3, 3, 0),
    ("radiance", 2): (9, 9, 12, 10),
    ("radiance", 3): (24, 24, 37, 33),
    ("radiance", 4): (24, 24, 35, 33),
    ("radiance", 5): (63, 63, 77, 91),
    ("sky", 4): (45, 45, 69, 65),
    ("sky", 5): (72, 72, 111, 106),
}


@pytest.mark.parametrize(("quantity", "order"), EXACT_COSTS)
def test_exact_costs(forest16, quantity: str, order: int) -> None:
    prepared = prepare(forest16[: order * order], quantity)
    costs = tuple(measure_cost(build_function(prepared, form)).scalar_ops for form in FORMS)
    assert costs == EXACT_COSTS[quantity, order]


def test_order_three_layouts(forest16) -> None:
    prepared = prepare(forest16[:9], "radiance")
    folded = measure_cost(build_function(prepared, "folded"))
    packed_function = build_function(prepared, "packed")
    assert folded.fmas == folded.scalar_ops == 24  # Horner: every operation is a multiply-add
    assert len(packed_function.uniforms) == 7  # the engines' layout: 3 + 3 per-channel vec4s, 1 RGB
    assert measure_cost(packed_function).dots == 24


@pytest.mark.parametrize("colour", [(1.0, 1.0, 1.0), (0.9, 0.6, 0.3)])
def test_grey_map_is_one_polynomial_times_its_colour(tmp_path, colour) -> None:
    coefficients = load_coefficients([str(_grey_file(tmp_path / "g.json", colour))], None, ImageOptions())
    prepared = prepare(coefficients.values, "radiance")
    assert prepared.channels == 1 and prepared.colour is not None
    np.testing.assert_allclose(prepared.colour, np.array(colour) / max(colour), rtol=1e-12)
    assert measure_cost(build_function(prepared, "folded")).scalar_ops <= 12
    result = run_cli("emit", tmp_path / "g.json", "--lang", "glsl", "-o", tmp_path / "g.glsl")
    text = (tmp_path / "g.glsl").read_text()
    assert result.code == 0 and "one scalar polynomial times the colour" in text
    code = text.split("\n{\n", 1)[1]
    assert code.count("vec3(") <= 1  # at most the colour itself: no per-channel constants


@pytest.mark.parametrize("order", [5, 7])
def test_higher_orders_cost_no_more_than_terms_times_channels_plus_monomials(forest16, order) -> None:
    prepared = prepare(forest16[: order * order], "radiance")
    terms = reduce_on_sphere(expand(prepared.values))
    monomials_needed = sum(1 for m in terms if sum(m) >= 2)
    bound = len(terms) * 3 + monomials_needed
    assert measure_cost(build_function(prepared, "folded")).scalar_ops <= bound


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("order", range(1, 10))
def test_float32_gpu_agrees_with_float64_interpreter(forest16, form, order, tmp_path) -> None:
    normals = check_normals(1024)
    prepared = prepare(forest16[: order * order], "sky")
    function = build_function(prepared, form)
    exact = interpret(function, normals)
    assert _emit_sky(order, form, tmp_path / "s.glsl").code == 0
    constants = np.array(function.uniforms) if function.uniforms else None
    gpu = run_snippet("glsl", (tmp_path / "s.glsl").read_text(), "shSky", normals, constants)
    assert np.abs(gpu - exact).max() <= 1e-5 * np.abs(exact).max()


def test_recurrence_stays_accurate_at_order_16_where_folded_loses(forest16, tmp_path) -> None:
    normals = check_normals(1024)
    reference = evaluate(forest16, normals, "sky")
    scale = np.abs(reference).max()
    # The folded form's float32 evaluation misses the tolerance: emit refuses it, names the
    # recurrence form that passes, and writes nothing.
    folded = build(forest16, Variant("sky", "folded", "high"))
    assert folded.float32_error > 1e-5
    refused = _emit_sky(16, "folded", tmp_path / "folded.glsl")
    assert refused.code == 2 and "loses digits" in refused.stderr and "--form recurrence at order 16" in refused.stderr
    assert not (tmp_path / "folded.glsl").exists()
    result = _emit_sky(16, "recurrence", tmp_path / "recurrence.glsl")
    assert result.code == 0, result.stderr
    text = (tmp_path / "recurrence.glsl").read_text()
    gpu = run_snippet("glsl", text, "shSky", normals)
    assert np.abs(gpu - reference).max() / scale < 1e-5
    assert float(text.split("max |error| ")[1].split()[0]) < 1e-5


def test_medium_precision_text_per_language(tmp_path) -> None:
    expected = {
        "glsl-es": ("highp vec3 shRadiance(highp vec3 n)", "mediump vec3 m = n;", "mediump float"),
        "hlsl": ("float3 shRadiance(float3 n)", "min16float3 m = (min16float3)n;", "(float3)("),
        "metal": ("inline float3 shRadiance(float3 n)", "half3 m = half3(n);", "float3 result = float3("),
    }
    for lang, fragments in expected.items():
        output = tmp_path / f"m-{lang}.h"
        assert (
            run_cli("emit", FOREST, "--lang", lang, "--precision", "medium", "--form", "recurrence", "-o", output).code
            == 0
        )
        text = output.read_text()
        for fragment in fragments:
            assert fragment in text, (lang, fragment)
    metal_body = (tmp_path / "m-metal.h").read_text().split("\n{\n", 1)[1].split("float3 result")[0]  # the half part
    assert re.search(r"\d\.\d+h\b", metal_body) and not re.search(r"\d\.\d+(e-?\d+)?f\b", metal_body)


@pytest.mark.parametrize("lang", ["glsl", "glsl-es", "hlsl", "metal"])
@pytest.mark.parametrize("precision", ["high", "medium"])
@pytest.mark.parametrize("form", FORMS)
def test_every_variant_validates(tmp_path, lang, precision, form) -> None:
    output = tmp_path / "v.h"
    assert (
        run_cli(
            "emit",
            FOREST,
            "--order",
            4,
            "--lang",
            lang,
            "--form",
            form,
            "--precision",
            precision,
            "-o",
            output,
        ).code
        == 0
    )
    result = run_cli("validate", output)
    assert result.code == 0, result.stdout


def test_packed_constants_file_is_what_validate_uploads(tmp_path) -> None:
    snippet, constants = tmp_path / "p.glsl", tmp_path / "p.json"
    assert (
        run_cli("emit", FOREST, "--lang", "glsl", "--form", "packed", "--constants", constants, "-o", snippet).code == 0
    )
    document = json.loads(constants.read_text())
    assert [v["multiplies"] for v in document["vectors"]] == [
        "r: x y z 1",
        "g: x y z 1",
        "b: x y z 1",
        "r: xy yz z2 xz",
        "g: xy yz z2 xz",
        "b: xy yz z2 xz",
        "rgb: x2-y2",
    ]
    assert run_cli("validate", snippet).code == 0
    document["vectors"][0]["value"][3] *= 1.01  # a wrong constant term for red
    constants.write_text(json.dumps(document))
    assert run_cli("validate", snippet).code == 1


def test_prune_drops_small_terms_and_says_so(forest16, tmp_path) -> None:
    output = tmp_path / "p.glsl"
    assert run_cli("emit", FOREST, "--order", 7, "--prune", "0.01", "--lang", "glsl", "-o", output).code == 0
    text = output.read_text()
    assert "Pruned " in text and "below 0.01 of the maximum" in text
    prepared = prepare(forest16[:49], "radiance", 0.01)
    assert prepared.dropped and prepared.pruning_error < 0.01 * len(prepared.dropped)
    kept = forest16[:49].copy()
    kept[list(prepared.dropped)] = 0.0
    normals = check_normals(1024)
    gpu = run_snippet("glsl", text, "shRadiance", normals)
    reference = evaluate(kept, normals, "radiance")
    assert np.abs(gpu - reference).max() <= 1e-5 * np.abs(reference).max()


def test_tradeoff_table_json_and_plot(tmp_path) -> None:
    report, picture = tmp_path / "t.json", tmp_path / "t.png"
    targets = ("mali-g57", "adreno-630", "spirv")
    result = run_cli(
        "tradeoff", FOREST, "--orders", "1-3", "--gpu", ",".join(targets), "--json", report, "--plot", picture
    )
    assert result.code == 0, result.stderr
    assert "n/a" in result.stdout and "Pareto" in result.stdout
    assert "G57 cycles" in result.stdout and "A630 instr" in result.stdout and "ops" in result.stdout
    document = json.loads(report.read_text())
    assert document["targets"] == list(targets) and set(document["cost_rules"]) == set(targets)
    variants = document["variants"]
    # four forms at three orders, ZH3 at order 3 and its estimate at order 2, and the three fitted
    # forms fitted to order 3, each at both precisions
    assert len(variants) == 3 * 4 * 2 + 2 * 2 + 3 * 2
    for key in ("order", "form", "precision", "max_error", "rms_error", *targets):
        assert all(key in v for v in variants)
    assert all("scalar_ops" in v["spirv"] and "cycles" in v["mali-g57"] for v in variants)
    assert all("instructions" in v["adreno-630"] and "full_registers" in v["adreno-630"] for v in variants)
    ranked = [(v["mali-g57"]["cycles"], v["mali-g57"]["instructions"]) for v in variants]
    assert ranked == sorted(ranked)  # the first target orders the table
    # Each target's own front: cost is its first ranking figure.
    for target, metric in (("mali-g57", "cycles"), ("adreno-630", "instructions"), ("spirv", "scalar_ops")):
        for v in variants:
            dominated = any(
                (w[target][metric] <= v[target][metric] and w["max_error"] < v["max_error"])
                or (w[target][metric] < v[target][metric] and w["max_error"] <= v["max_error"])
                for w in variants
            )
            assert v[target]["pareto"] == (not dominated), (target, v["order"], v["form"])
    assert all(v["gpu_ms_per_million_normals"] is None for v in variants)  # llvmpipe: no invented figure
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # Each order's reported error against the reference's own projection and brute-force
    # integration, at the normals the measurement names (axes, diagonals, 1024 Fibonacci): 2%.
    pixels = reference.read_image(FOREST)
    normals = reference.check_normals(1024)
    truth = reference.brute_force_irradiance(pixels, normals) / math.pi
    coefficients = reference.project(pixels, 3)
    for v in (v for v in variants if v["form"] == "folded" and v["precision"] == "high"):
        approximation = reference.evaluate(coefficients[: v["order"] ** 2], normals, "radiance")
        expected = np.abs(approximation - truth).max() / np.abs(truth).max()
        assert v["max_error"] == pytest.approx(expected, rel=0.02), v["order"]


def test_max_error_picks_the_cheapest_good_enough_variant(tmp_path) -> None:
    output = tmp_path / "m.glsl"
    result = run_cli("emit", FOREST, "--lang", "glsl", "--max-error", "0.05", "-o", output)
    assert result.code == 0, result.stderr
    assert "chose --max-error 0.05: order 3, folded, high precision" in result.stderr
    assert "Chosen by: --max-error 0.05" in output.read_text()
    assert run_cli("validate", output).code == 0
    refused = run_cli("emit", FOREST, "--lang", "glsl", "--max-error", "1e-6", "-o", tmp_path / "x.glsl")
    assert refused.code == 2 and "the best measured is" in refused.stderr
    assert not (tmp_path / "x.glsl").exists()
    assert math.isfinite(float(refused.stderr.split("the best measured is ")[1].split()[0]))
