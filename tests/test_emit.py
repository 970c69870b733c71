"""The emitted text: golden files, literal format, determinism, zero terms, precision."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT

from shgen.expr import interpret
from shgen.forms import FORMS, build_function, prepare
from shgen.literals import float_literal
from shgen.polynomial import expand
from shgen.projection import evaluate
from shgen.sphere import check_normals

HANDMADE = ROOT / "tests" / "data" / "handmade.json"
CASES = [
    ("glsl", "radiance", 3, "handmade_radiance3.glsl"),
    ("glsl-es", "irradiance", 4, "handmade_irradiance4_es.glsl"),
    ("hlsl", "radiance", 3, "handmade_radiance3.hlsl"),
    ("metal", "sky", 2, "handmade_sky2.metal"),
]
# Every form, precision and --normalize in some language, and a grey map (one channel times a
# colour): the text of each is pinned, so a changed name, label or arrangement shows as a diff.
OPTION_CASES = [
    ("glsl", "handmade.json", ["--quantity", "sky", "--form", "packed"], "handmade_sky4_packed.glsl"),
    (
        "hlsl",
        "handmade.json",
        ["--form", "packed", "--precision", "medium", "--normalize"],
        "handmade_packed_medium.hlsl",
    ),
    ("metal", "handmade.json", ["--quantity", "irradiance", "--form", "packed"], "handmade_irradiance_packed.metal"),
    (
        "glsl-es",
        "handmade.json",
        ["--quantity", "sky", "--form", "recurrence", "--precision", "medium", "--normalize"],
        "handmade_sky4_recurrence_medium_es.glsl",
    ),
    (
        "metal",
        "handmade.json",
        ["--quantity", "sky", "--form", "recurrence", "--precision", "medium"],
        "handmade_sky4_recurrence_medium.metal",
    ),
    ("hlsl", "handmade.json", ["--quantity", "sky", "--form", "recurrence"], "handmade_sky4_recurrence.hlsl"),
    ("glsl", "handmade_grey.json", ["--form", "packed", "--quantity", "sky"], "handmade_grey_packed.glsl"),
    ("metal", "handmade_grey.json", ["--form", "recurrence", "--quantity", "sky"], "handmade_grey_recurrence.metal"),
    ("hlsl", "handmade_grey.json", ["--quantity", "sky", "--precision", "medium"], "handmade_grey_medium.hlsl"),
    ("glsl", "handmade.json", ["--quantity", "sky", "--window", "auto", "--prune", "0.02"], "handmade_sky4_auto.glsl"),
    ("metal", "handmade.json", ["--quantity", "irradiance", "--window", "hann"], "handmade_irradiance4_hann.metal"),
    (
        "glsl-es",
        "handmade.json",
        ["--form", "folded-uniform", "--precision", "medium"],
        "handmade_folded_uniform_medium_es.glsl",
    ),
    ("wgsl", "handmade_grey.json", ["--form", "folded-uniform"], "handmade_grey_folded_uniform.wgsl"),
]


@pytest.fixture
def workdir(tmp_path, monkeypatch) -> Path:
    shutil.copy(HANDMADE, tmp_path / "handmade.json")
    shutil.copy(HANDMADE.with_name("handmade_grey.json"), tmp_path / "handmade_grey.json")
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize(("lang", "quantity", "order", "golden_name"), CASES)
def test_golden_snippets(workdir, cli, golden, lang, quantity, order, golden_name) -> None:
    result = cli("emit", "handmade.json", "--lang", lang, "--quantity", quantity, "--order", order, "-o", golden_name)
    assert result.code == 0, result.stderr
    golden(golden_name, (workdir / golden_name).read_text())


@pytest.mark.parametrize(("lang", "source", "options", "golden_name"), OPTION_CASES)
def test_golden_variants(workdir, cli, golden, lang, source, options, golden_name) -> None:
    result = cli("emit", source, "--lang", lang, *options, "-o", golden_name)
    assert result.code == 0, result.stderr
    text = (workdir / golden_name).read_text()
    constants = workdir / (golden_name + ".json")
    if constants.exists():
        text += "\n// constants file:\n" + constants.read_text()
    golden(golden_name, text)


def test_identical_input_gives_identical_bytes(workdir, cli) -> None:
    for output in ("a.glsl", "b.glsl"):
        assert cli("emit", "handmade.json", "--lang", "glsl", "-o", "same.glsl").code == 0
        Path("same.glsl").rename(output)
    assert Path("a.glsl").read_bytes() == Path("b.glsl").read_bytes()


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (1.0, "1.0"),
        (-2.0, "-2.0"),
        (0.0, "0.0"),
        (-0.0, "0.0"),
        (0.5, "0.5"),
        (1e-5, "9.99999975e-6"),
        (3e20, "3.00000006e20"),
        (0.28209479177387814, "0.282094806"),
        (123456789.0, "123456792.0"),
    ],
)
def test_literal_format(value: float, text: str) -> None:
    assert float_literal(value) == text
    assert np.float32(float(text)) == np.float32(value)  # reads back as the same float32


@pytest.mark.parametrize("lang", ["glsl", "glsl-es", "hlsl", "metal"])
def test_no_bare_integers_loops_or_trig(workdir, cli, lang) -> None:
    assert cli("emit", "handmade.json", "--lang", lang, "--order", "4", "-o", "s.h").code == 0
    body = "\n".join(line for line in Path("s.h").read_text().splitlines() if not line.startswith(("//", "#")))
    numbers = re.findall(r"(?<![\w.])(\d+(?:\.\d*)?(?:e-?\d+)?)[fh]?(?![\w.])", body)
    assert numbers, "the snippet has literals"
    assert all("." in n or "e" in n for n in numbers), [n for n in numbers if "." not in n and "e" not in n]
    for word in ("for", "while", "if", "sin", "cos", "pow", "atan", "acos", "["):
        assert not re.search(rf"(?<!\w){re.escape(word)}(?!\w)" if word.isalpha() else re.escape(word), body), word


def test_glsl_es_states_every_precision(workdir, cli) -> None:
    assert cli("emit", "handmade.json", "--lang", "glsl-es", "-o", "es.glsl").code == 0
    text = Path("es.glsl").read_text()
    assert "highp vec3 shRadiance(highp vec3 n)" in text
    declarations = re.findall(r"^\s+(\w+ )?(float|vec3) \w+ =", text, flags=re.M)
    assert declarations and all(qualifier == "highp " for qualifier, _ in declarations)
    code = "\n".join(line for line in text.splitlines() if not line.startswith("//"))
    assert "#version" not in code and "main" not in code and "precision " not in code


def test_irradiance_has_no_odd_terms_above_band_one() -> None:
    rng = np.random.default_rng(5)
    coefficients = rng.normal(size=(49, 3))
    irradiance = expand(prepare(coefficients, "irradiance").values)
    assert {sum(monomial) for monomial in irradiance} == {0, 1, 2, 4, 6}
    sky = expand(prepare(coefficients, "sky").values)
    assert {sum(monomial) for monomial in sky} == set(range(7))


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("quantity", ["radiance", "irradiance", "sky"])
@pytest.mark.parametrize("order", [1, 2, 3, 5, 9])
def test_every_form_equals_the_sh_sum(form: str, quantity: str, order: int) -> None:
    coefficients = np.random.default_rng(order).normal(size=(order * order, 3))
    normals = check_normals(500)
    function = build_function(prepare(coefficients, quantity), form)
    reference = evaluate(coefficients, normals, quantity)
    scale = np.abs(reference).max()
    exact = interpret(function, normals)
    # Expanded monomials lose digits to cancellation as the order grows (measured, reported).
    assert np.abs(exact - reference).max() < (1e-6 if order <= 5 or form == "recurrence" else 1e-5) * scale
    assert np.abs(interpret(function, normals, np.float32) - exact).max() < 1e-5 * scale


@pytest.mark.parametrize("lang", ["glsl", "glsl-es", "hlsl", "metal"])
def test_packed_constants_name_a_uniform_the_snippet_declares(workdir, cli, lang) -> None:
    assert cli("emit", "handmade.json", "--lang", lang, "--form", "packed", "--name", "probe", "-o", "p.h").code == 0
    uniform = json.loads(Path("p.h.json").read_text())["uniform"]
    snippet = Path("p.h").read_text()
    container, _, member = uniform.rpartition(".")
    if container:  # a struct member: the struct is declared and holds the array
        assert re.search(rf"struct {container}\s*\{{\s*float4 {member}\[\d+\];", snippet), uniform
    else:
        assert re.search(rf"(uniform (highp )?vec4|float4) {member}\[\d+\];", snippet), uniform


@pytest.mark.parametrize("precision", ["high", "medium"])
@pytest.mark.parametrize("lights", [0, 2])
def test_folded_uniform_is_the_folded_arithmetic_with_uniforms(precision: str, lights: int) -> None:
    """The same operations in the same order, each vec3 literal read from a uniform instead: the
    same value bit for bit in float64, float32 and float16, no vec3 literal left in the body,
    and one vec4 per distinct literal (the medium band-0 offset stays a full-precision literal)."""
    from dataclasses import replace

    from shgen.forms.prepare import LightTerm
    from shgen.model import make_function

    coefficients = np.random.default_rng(5).normal(size=(25, 3))
    terms = tuple(LightTerm((0.0, 0.6, 0.8), (2.0, 1.5, 1.0 + k)) for k in range(lights))
    prepared = replace(prepare(coefficients, "radiance"), lights=terms)
    folded = make_function(prepared, "folded", precision).function
    lifted = make_function(prepared, "folded-uniform", precision).function
    normals = check_normals(500)
    for dtype in (np.float64, np.float32, np.float16):
        assert np.array_equal(interpret(folded, normals, dtype), interpret(lifted, normals, dtype))
    literals = [values for node in _nodes(folded) for values in _vector_literal(node)]
    left = [values for node in _nodes(lifted) for values in _vector_literal(node)]
    assert len(left) == (1 if precision == "medium" else 0)  # the offset; each light's two are uniforms
    assert len(lifted.uniforms) == len(literals) - len(left) > 0  # one vec4 each, equal or not
    assert all(row[3] == 0.0 for row in lifted.uniforms)
    body_count = len(lifted.uniforms) - 2 * lights
    assert lifted.uniform_labels[body_count:] == tuple(
        f"light {k}: {part}" for k in range(1, lights + 1) for part in ("direction x y z -", "colour r g b -")
    )


def _nodes(function):
    from shgen.expr import children

    def walk(node):
        yield node
        for child in children(node):
            yield from walk(child)

    for let in function.lets:
        yield from walk(let.value)
    yield from walk(function.result)


def _vector_literal(node) -> list[tuple[float, ...]]:
    from shgen.expr import Const

    return [node.values] if isinstance(node, Const) and len(node.values) == 3 else []


@pytest.mark.parametrize("lang", ["glsl", "glsl-es", "hlsl", "metal", "wgsl"])
def test_folded_uniform_runs_in_every_language(workdir, cli, lang) -> None:
    """Emitted, then run by validate on its driver with its constants file: the SH sum."""
    suffix = {"metal": "metal", "wgsl": "wgsl", "hlsl": "hlsl"}.get(lang, "glsl")
    for precision in ("high", "medium"):
        output = f"u_{precision}.{suffix}"
        arguments = ("--form", "folded-uniform", "--precision", precision, "--order", 4)
        assert cli("emit", "handmade.json", "--lang", lang, *arguments, "-o", output).code == 0
        assert Path(f"{output}.json").is_file()
        validated = cli("validate", output)
        assert validated.code == 0 and " ok" in validated.stdout, validated.stdout + validated.stderr
