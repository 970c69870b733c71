"""The light term as each language spells it: c * max(dot(n, d), 0), with the body's normal and
literals, and at medium precision the medium types (the executed checks are in
tests/test_lights_end_to_end.py)."""

from __future__ import annotations

import numpy as np
import pytest

from shgen.languages import LANGUAGES
from shgen.lights import Light
from shgen.model import Variant, build

LIGHT = Light((0.0, 0.6, 0.8), (2.0, 3.0, 4.0), 0.01)
COEFFICIENTS = np.array([[1.0, 1.0, 1.0]])  # order 1: the light term stands out

TERMS = {
    ("glsl", "high"): "vec3(2.0, 3.0, 4.0) * max(dot(n, vec3(0.0, 0.600000024, 0.800000012)), 0.0)",
    ("glsl", "medium"): "vec3(2.0, 3.0, 4.0) * max(dot(m, vec3(0.0, 0.600000024, 0.800000012)), 0.0)",
    ("hlsl", "high"): "float3(2.0, 3.0, 4.0) * max(dot(n, float3(0.0, 0.600000024, 0.800000012)), 0.0)",
    ("hlsl", "medium"): "min16float3(2.0, 3.0, 4.0) * max(dot(m, min16float3(0.0, 0.600000024, 0.800000012)),"
    " min16float(0.0))",
    ("metal", "high"): "float3(2.0f, 3.0f, 4.0f) * max(dot(n, float3(0.0f, 0.600000024f, 0.800000012f)), 0.0f)",
    ("metal", "medium"): "half3(2.0h, 3.0h, 4.0h) * max(dot(m, half3(0.0h, 0.600000024h, 0.800000012h)), 0.0h)",
}


@pytest.mark.parametrize(("lang", "precision"), sorted(TERMS))
def test_the_light_term_is_spelled_per_language(lang: str, precision: str) -> None:
    built = build(COEFFICIENTS, Variant("irradiance", "folded", precision), (LIGHT,))
    text = LANGUAGES[lang].printer("f").print_function(built.function)
    assert TERMS[lang, precision] in text


def test_the_packed_form_reads_the_light_from_its_constants() -> None:
    built = build(COEFFICIENTS, Variant("irradiance", "packed", "high"), (LIGHT,))
    text = LANGUAGES["glsl"].printer("f").print_function(built.function)
    assert "f_packed[2].xyz * max(dot(n, f_packed[1].xyz), 0.0)" in text
    assert built.function.uniforms[-2:] == ((0.0, 0.6, 0.8, 0.0), (2.0, 3.0, 4.0, 0.0))
