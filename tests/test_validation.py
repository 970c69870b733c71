"""Every language, compiled and executed: glslang + moderngl (GLSL, GLSL ES), glslang HLSL +
spirv-cross + moderngl (HLSL), g++ against the metal_stdlib stand-in (Metal). Each result is
compared with the numpy float64 reference and, for real maps, with brute-force irradiance."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import SAMPLE_MAPS, SAMPLES, run_cli, run_snippet, write_exr
from reference import brute_force_irradiance, cap_map, read_image

from shgen import sphere
from shgen.inputs import ImageOptions, load_coefficients, load_environment
from shgen.projection import basis_matrix, evaluate, project
from shgen.sphere import check_normals, fibonacci_directions

LANGUAGES = {"glsl": ".glsl", "glsl-es": ".glsl", "hlsl": ".hlsl", "metal": ".metal"}
TOLERANCE = 1e-5


def _coefficient_file(path: Path, rows: list[list[float]]) -> Path:
    path.write_text(json.dumps({"order": math.isqrt(len(rows)), "coefficients": rows}))
    return path


@pytest.fixture(scope="module")
def inputs(tmp_path_factory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("inputs")
    constant = [[math.sqrt(4 * math.pi)] * 3] + [[0.0] * 3] * 8
    single = [[0.0] * 3 for _ in range(9)]
    single[7] = [1.0, 0.5, 0.25]  # Y_21 = 1.092548 xz, with a colour
    basis_values = basis_matrix(4, sphere.equirect_directions(256, 512).reshape(-1, 3))[:, 13].reshape(256, 512, 1)
    disc_centre = np.array([0.2, 0.9, 0.3]) / np.linalg.norm([0.2, 0.9, 0.3])
    found = {
        "constant": _coefficient_file(folder / "constant.json", constant),
        "basis21": _coefficient_file(folder / "basis21.json", single),
        "basis-image": write_exr(folder / "basis31.exr", np.repeat(basis_values, 3, axis=2)),
        "disc": write_exr(folder / "disc.exr", cap_map(256, disc_centre, math.cos(math.radians(6)), 200.0)),
    }
    for name in SAMPLE_MAPS:
        found[name] = Path(shutil.copy(SAMPLES / f"{name}.exr", folder / f"{name}.exr"))
    return found


@pytest.fixture(scope="module")
def snippets(inputs, tmp_path_factory) -> dict[tuple[str, str], Path]:
    folder = tmp_path_factory.mktemp("snippets")
    made = {}
    for input_name, path in inputs.items():
        for lang, suffix in LANGUAGES.items():
            output = folder / f"{input_name}-{lang}{suffix}"
            result = run_cli("emit", path, "--lang", lang, "-o", output)
            assert result.code == 0, result.stderr
            made[input_name, lang] = output
    return made


INPUT_NAMES = ["constant", "basis21", "basis-image", "disc", *SAMPLE_MAPS]


@pytest.mark.parametrize("lang", LANGUAGES)
@pytest.mark.parametrize("input_name", INPUT_NAMES)
def test_snippet_runs_and_matches_numpy(inputs, snippets, input_name: str, lang: str) -> None:
    normals = check_normals()
    coefficients = load_coefficients([str(inputs[input_name])], None, ImageOptions())
    reference = evaluate(coefficients.values, normals, "radiance")
    result = run_snippet(lang, snippets[input_name, lang].read_text(), "shRadiance", normals)
    assert np.all(np.isfinite(result))
    assert np.abs(result - reference).max() <= TOLERANCE * np.abs(reference).max()


@pytest.mark.parametrize("lang", LANGUAGES)
def test_constant_sky_gives_exactly_one(snippets, lang: str) -> None:
    # E = pi for a sky of radiance 1, so the default quantity, E / pi, is 1 everywhere.
    result = run_snippet(lang, snippets["constant", lang].read_text(), "shRadiance", check_normals())
    np.testing.assert_allclose(result, 1.0, rtol=0, atol=2e-7)


@pytest.mark.parametrize("lang", LANGUAGES)
def test_single_basis_function_is_its_lambert_lobe(snippets, lang: str) -> None:
    normals = check_normals()
    result = run_snippet(lang, snippets["basis21", lang].read_text(), "shRadiance", normals)
    expected = (0.25 * 1.0925484305920792 * normals[:, 0] * normals[:, 2])[:, None] * np.array([1.0, 0.5, 0.25])
    np.testing.assert_allclose(result, expected, rtol=0, atol=1e-7)


@pytest.mark.parametrize("name", SAMPLE_MAPS)
def test_glsl_against_brute_force_irradiance(inputs, snippets, name: str) -> None:
    """The GPU's error against the texels is the order-3 truncation error and nothing else."""
    environment, _ = load_environment([str(inputs[name])], ImageOptions())
    normals = fibonacci_directions(256)
    truth = brute_force_irradiance(read_image(inputs[name]), normals) / math.pi
    high = project(environment, 64)
    truncation = evaluate(high, normals, "radiance") - evaluate(high[:9], normals, "radiance")
    result = run_snippet("glsl", snippets[name, "glsl"].read_text(), "shRadiance", normals)
    assert np.abs((truth - result) - truncation).max() < 1e-3 * truth.max()


def test_validate_command_passes_every_snippet(snippets, capsys) -> None:
    files = [snippets[name, lang] for name in ("constant", "forest", "disc") for lang in LANGUAGES]
    result = run_cli("validate", *files)
    assert result.code == 0, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].split()[:3] == ["snippet", "lang", "order"]
    assert sum(line.endswith("  ok") for line in lines) == len(files)


@pytest.mark.parametrize("lang", LANGUAGES)
def test_validate_catches_an_edited_constant(snippets, tmp_path, lang: str) -> None:
    original = snippets["forest", lang]
    edited = tmp_path / original.name
    text = original.read_text()
    body = text.split("\n{\n", 1)[1]
    first_literal = body.split("(", 1)[1].split(",", 1)[0]  # the first component of the first vector
    nudged = str(float(first_literal.rstrip("f")) * 1.001) + ("f" if lang == "metal" else "")
    edited.write_text(text.replace(first_literal, nudged, 1))  # the banner still names the input
    result = run_cli("validate", edited)
    assert result.code == 1
    assert "FAIL" in result.stdout


def test_validate_reports_a_compile_error(snippets, tmp_path) -> None:
    # A literal with a suffix GLSL does not have: shgen's own text but for a constant, so it
    # reaches the compiler, which rejects it.
    text = snippets["forest", "glsl"].read_text()
    first_literal = text.split("\n{\n", 1)[1].split("(", 1)[1].split(",", 1)[0]
    broken = tmp_path / "broken.glsl"
    broken.write_text(text.replace(first_literal, first_literal + "h", 1))
    result = run_cli("validate", broken)
    assert result.code == 1
    assert "glslangValidator failed" in result.stdout


def test_validate_refuses_code_shgen_does_not_write_before_compiling(snippets, tmp_path) -> None:
    broken = tmp_path / "broken.glsl"
    broken.write_text(snippets["forest", "glsl"].read_text().replace("return", "retrun", 1))
    result = run_cli("validate", broken)
    assert result.code == 1
    assert "not what shgen writes for this banner's options" in result.stdout and "not compiled" in result.stdout
    assert "glslangValidator" not in result.stdout


def test_validate_refuses_a_file_that_is_not_a_snippet(tmp_path) -> None:
    stranger = tmp_path / "plain.glsl"
    stranger.write_text("vec3 f(vec3 n) { return n; }\n")
    result = run_cli("validate", stranger)
    assert result.code == 2
    assert result.stderr.count("\n") == 1 and "not a shgen snippet" in result.stderr


def test_cube_inputs_emit_and_validate(tmp_path) -> None:
    rng = np.random.default_rng(8)
    faces = [write_exr(tmp_path / f"face{k}.exr", rng.uniform(0.0, 3.0, (16, 16, 3))) for k in range(6)]
    cross = np.zeros((48, 64, 3), np.float32)
    cross[16:32] = rng.uniform(0.0, 3.0, (16, 64, 3))
    cross[0:16, 16:32] = rng.uniform(0.0, 3.0, (16, 16, 3))
    cross[32:48, 16:32] = rng.uniform(0.0, 3.0, (16, 16, 3))
    crossed = write_exr(tmp_path / "cross.exr", cross)
    for inputs, lang in (([*faces], "hlsl"), ([crossed], "metal")):
        output = tmp_path / f"cube-{lang}.h"
        result = run_cli("emit", *inputs, "--lang", lang, "--order", 4, "-o", output)
        assert result.code == 0, result.stderr
        text = output.read_text()
        assert text.count("// Source: ") == len(inputs)
        validated = run_cli("validate", output)
        assert validated.code == 0, validated.stdout


def test_a_half_backend_is_held_to_two_half_steps(inputs, tmp_path) -> None:
    """The Metal stand-in evaluates a medium body in half and is compared with the float16
    emulation within 2^-9 of the maximum: a literal nudged so that the result moves by about 1%
    (five times that, and far inside a loose 2^-3) fails."""
    snippet = tmp_path / "forest-half.metal"
    result = run_cli("emit", inputs["forest"], "--lang", "metal", "--precision", "medium", "-o", snippet)
    assert result.code == 0, result.stderr
    text = snippet.read_text()
    assert run_cli("validate", snippet).code == 0
    literal = text.split("m.z * half3(", 1)[1].split(",", 1)[0]  # the first of z's factor
    nudged = f"{float(literal.rstrip('h')) * 1.04:.6f}h"
    edited = tmp_path / "edited.metal"
    edited.write_text(text.replace(literal, nudged, 1))
    (outcome,) = json.loads(run_cli("validate", edited, "--format", "json").stdout)["snippets"]
    assert outcome["compared_with"] == "float16" and outcome["tolerance"] == 2.0**-9
    assert 4 * 2.0**-9 < outcome["max_deviation"] < 2.0**-4, outcome
    assert not outcome["ok"]
