"""The smallest orders in every form: order 1 (band 0 alone) in both precisions executes and
gives the average, and a packed order 2 without a band-0 term keeps its run-time constants in
x, y, z order. Written for the mutants the second reading of the record found not equivalent
(docs/mutation-review.md: recurrence_function_34, packed _monomial_list_36)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import run_snippet, unit_vectors

import shgen

AVERAGE = np.array([[1.0, 2.0, 3.0]])  # L_00 per channel


@pytest.mark.parametrize("precision", ["high", "medium"])
@pytest.mark.parametrize("form", ["folded", "folded-uniform", "packed", "recurrence"])
def test_order_one_is_the_average_in_every_form(tmp_path, form: str, precision: str) -> None:
    output = tmp_path / "f.glsl"
    text = shgen.emit(AVERAGE, lang="glsl", form=form, precision=precision, output=output)
    constants = None
    if form in ("packed", "folded-uniform"):
        document = json.loads(output.with_name("f.glsl.json").read_text())
        constants = np.array([vector["value"] for vector in document["vectors"]])
    normals = unit_vectors(16, seed=4)
    values = run_snippet("glsl", text, "shRadiance", normals, constants)
    # radiance = L_00 Y_00 A_0 / pi, with Y_00 = 1 / sqrt(4 pi) and A_0 = pi
    expected = np.repeat(AVERAGE / math.sqrt(4 * math.pi), len(normals), axis=0)
    np.testing.assert_allclose(values, expected, rtol=1e-6)


def test_packed_constants_without_a_constant_term_are_in_x_y_z_order(tmp_path) -> None:
    coefficients = np.zeros((4, 3))
    coefficients[1:] = [[0.5, 0.4, 0.3], [0.2, 0.1, 0.05], [-0.3, 0.2, 0.1]]  # L_1-1 (y), L_10 (z), L_11 (x)
    output = tmp_path / "p.glsl"
    shgen.emit(coefficients, lang="glsl", form="packed", output=output)
    vectors = json.loads(output.with_name("p.glsl.json").read_text())["vectors"]
    assert [vector["multiplies"] for vector in vectors] == ["rgb: x", "rgb: y", "rgb: z"]
    # each constant is the band-1 coefficient of its monomial times Y_1 = sqrt(3 / 4 pi) and A_1 / pi = 2/3
    scale = math.sqrt(3 / (4 * math.pi)) * 2.0 / 3.0
    expected = [coefficients[3] * scale, coefficients[1] * scale, coefficients[2] * scale]
    np.testing.assert_allclose([vector["value"][:3] for vector in vectors], expected, rtol=1e-6)
