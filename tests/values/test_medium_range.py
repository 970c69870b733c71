"""Medium precision's range (shgen.ranges): a body whose values stay within a quarter of
mediump's 2^14 is emitted unscaled, up to and including 4096 itself; beyond, it is scaled by a
power of two, applied after the body at full precision."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import run_cli, write_exr

Y1 = math.sqrt(3.0 / (4.0 * math.pi))  # Y_11 = Y1 x


def _coefficient_for(value: float) -> float:
    """The L11 whose L11 * Y1 is exactly `value` in float64 (a few ulps from value / Y1)."""
    below = above = value / Y1
    for _ in range(64):
        for candidate in (below, above):
            if candidate * Y1 == value:
                return candidate
        below, above = float(np.nextafter(below, -np.inf)), float(np.nextafter(above, np.inf))
    raise AssertionError(f"no L11 gives exactly {value}")


def _emit(tmp_path, constants: list[float], precision: str = "medium", band_zero: float = 1.0) -> str:
    """Order 2 of band_zero + (constants) Y_11: the body's one literal is the x term's."""
    image = write_exr(tmp_path / "flat.exr", np.ones((8, 16, 3), np.float32))
    baked = tmp_path / "flat.json"
    assert run_cli("bake", image, "--order", "2", "-o", baked).code == 0
    document = json.loads(baked.read_text())
    x_term = [_coefficient_for(c) if c else 0.0 for c in constants]
    document["coefficients"] = [[band_zero] * 3, [0.0] * 3, [0.0] * 3, x_term]
    baked.write_text(json.dumps(document))
    snippet = tmp_path / "flat.glsl"
    result = run_cli(
        "emit", baked, "--lang", "glsl", "--order", "2", "--precision", precision, "--quantity", "sky", "-o", snippet
    )
    assert result.code == 0, result.stderr
    return snippet.read_text()


@pytest.mark.parametrize("largest", [4096.0, 4000.0, 3300.0])
def test_a_body_up_to_a_quarter_of_mediumps_range_is_not_scaled(tmp_path, largest: float) -> None:
    text = _emit(tmp_path, [largest, 1.0, 0.5])
    assert f"vec3 result = m.x * vec3({largest!r}, 1.0, 0.5);" in text and "result * " not in text


def test_a_body_beyond_it_is_scaled_by_a_power_of_two(tmp_path) -> None:
    text = _emit(tmp_path, [4100.0, 1.0, 0.5])  # 4100 = 2^4 x 256.25, the nearest to 256
    assert "vec3 result = m.x * vec3(256.25, 0.0625, 0.03125);" in text and "return result * 16.0 + " in text


def test_a_body_with_nothing_in_it_is_not_scaled(tmp_path) -> None:
    # a medium body leaves band 0 out: of a map with nothing else, it is all zero
    text = _emit(tmp_path, [0.0, 0.0, 0.0])
    assert "result * " not in text and "vec3 result = vec3(0.0, 0.0, 0.0);" in text


@pytest.mark.parametrize(("largest", "band_zero"), [(2.0**-100, 0.0), (1e25, 1e25)])
def test_high_precision_is_not_scaled_inside_two_to_the_hundred(tmp_path, largest: float, band_zero: float) -> None:
    # coefficients beyond 1e-20 .. 1e20 take the closer look at the body's values, which are
    # still inside 2^-100 .. 2^100 here: 2^-100 x at n = (1, 0, 0) is the low end itself
    text = _emit(tmp_path, [largest, largest, largest], precision="high", band_zero=band_zero)
    assert "result * " not in text and "* 1.2676506e+30" not in text, text
