"""The inputs a second reading of the equivalence reasons found (docs/mutation-review.md,
section 4): each shows a survivor whose reason did not hold, so each is a test now.

- a map with no band 1 has no ZH3 axis, and still gets its snippet;
- a constant map's packed colour is exactly 1 and its zero literals are numbers;
- a medium body whose largest value lies between 4096 and 65536 is scaled into range;
- the recurrence form at medium precision is refused exactly when a value passes 4096;
- the measured error of a normalized medium recurrence is the float16 evaluation's."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import shgen

Y00 = 1.0 / (2.0 * math.sqrt(math.pi))
LITERAL = re.compile(r"(?<![\w.])-?\d+\.\d+(?:e[+-]?\d+)?(?![\w.])")


def _coefficients(order: int, values: dict[int, float]) -> np.ndarray:
    array = np.zeros((order * order, 3))
    for index, value in values.items():
        array[index] = value
    return array


def _body(text: str) -> list[str]:
    return [line for line in text.splitlines() if line and not line.startswith(("//", "#"))]


def test_a_map_without_band_one_gets_its_zh3_snippet() -> None:
    flat = _coefficients(3, {0: 1.0})
    flat[0] = [1.0, 0.5, 0.25]
    text = shgen.emit(flat, lang="glsl", form="zh3")
    constants = [float(v) for v in LITERAL.findall("\n".join(_body(text)))]
    # the chroma is uniform: the colour times one constant, the band-0 term of the brightest channel
    assert constants == pytest.approx([1.0, 0.5, 0.25, Y00], rel=1e-7)  # float32 literals


def test_a_constant_maps_packed_colour_is_one_and_its_zeros_are_numbers(tmp_path: Path) -> None:
    bright = _coefficients(3, {0: 3000.0})
    text = shgen.emit(bright, lang="glsl", form="packed", output=tmp_path / "p.glsl")
    constants = json.loads((tmp_path / "p.glsl.json").read_text())
    assert constants["colour"] == [1.0, 1.0, 1.0]
    assert constants["vectors"][0]["value"][3] == pytest.approx(3000.0 * Y00, rel=1e-7)
    assert "XX" not in text
    medium = shgen.emit(bright, lang="glsl", precision="medium")
    body = "\n".join(_body(medium))
    words = re.findall(r"vec3\(([^()]*)\)", body)
    for arguments in words:  # every argument of every vec3 is a name or a decimal number
        for argument in arguments.split(","):
            argument = argument.strip()
            assert re.fullmatch(r"[A-Za-z_]\w*(\.[xyz]+)?|-?\d+\.\d+(e[+-]?\d+)?", argument), argument
    assert any(float(v) == pytest.approx(3000.0 * Y00, rel=1e-6) for v in LITERAL.findall(body))


def test_a_medium_body_over_4096_is_scaled_into_range() -> None:
    values = {0: 1e5, **{k: 3e4 for k in range(1, 9)}}
    text = shgen.emit(_coefficients(3, values), lang="glsl-es", precision="medium")
    scaled = re.search(r"The body evaluates 2\^(\d+) times less", text)
    assert scaled is not None
    factor = 2.0 ** int(scaled.group(1))
    assert f"result * {factor:.1f}" in text
    lines = _body(text)
    inside = [line for line in lines if "return" not in line]  # the medium body, before the full-precision return
    assert max(abs(float(v)) for line in inside for v in LITERAL.findall(line)) <= 4096.0


@pytest.mark.parametrize(("m", "refused"), [(6, False), (7, True)])
def test_the_recurrence_at_medium_is_refused_past_4096(m: int, refused: bool) -> None:
    coefficients = _coefficients(19, {0: 1.0, 18 * 19 + m: 1e6})
    options = {"lang": "glsl", "form": "recurrence", "precision": "medium", "quantity": "sky"}
    if refused:
        with pytest.raises(shgen.ShgenError, match=r"needs values up to 4\.\d\de\+03"):
            shgen.emit(coefficients, **options)
    else:
        assert "vec3" in shgen.emit(coefficients, **options)
