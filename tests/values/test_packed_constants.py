"""The packed form's constants file against the published order-3 polynomials of the real SH
basis: 1/(2 sqrt(pi)); sqrt(3/(4 pi)) (y, z, x); sqrt(15/(4 pi)) (xy, yz, xz);
sqrt(5/(16 pi)) (3 z^2 - 1); sqrt(15/(16 pi)) (x^2 - y^2) (P.-P. Sloan, "Stupid Spherical
Harmonics Tricks", 2008, appendix; the same as Ramamoorthi and Hanrahan 2001). At order 3 the
file holds the seven-vec4 layout engines use; at other orders each leftover monomial gets a
vec4 of its own whose unused lanes are zero."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import reference

import shgen

DATA = Path(__file__).resolve().parent.parent / "data"
SQRT_PI = math.sqrt(math.pi)


def _order_three_monomials(c: np.ndarray) -> dict[str, np.ndarray]:
    """The coefficient of each engine monomial in sum c_i Y_i, z^2 kept (not 1 - x^2 - y^2)."""
    band1 = math.sqrt(3 / (4 * math.pi))
    mixed = math.sqrt(15 / (4 * math.pi))
    zonal = math.sqrt(5 / (16 * math.pi))
    return {
        "x": band1 * c[3],
        "y": band1 * c[1],
        "z": band1 * c[2],
        "1": c[0] / (2 * SQRT_PI) - zonal * c[6],
        "xy": mixed * c[4],
        "yz": mixed * c[5],
        "z2": 3 * zonal * c[6],
        "xz": mixed * c[7],
        "x2-y2": math.sqrt(15 / (16 * math.pi)) * c[8],
    }


def _constants(tmp_path: Path, source: str, **options: object) -> dict:
    output = tmp_path / "packed.glsl"
    shgen.emit(DATA / source, output=output, lang="glsl", form="packed", **options)
    return json.loads(output.with_name(output.name + ".json").read_text())


# The file holds the float32 values the shader gets: each is the float64 value rounded to the
# nearest float32, within half a unit in the last place (2^-24 relative).
FLOAT32_HALF_ULP = 2.0**-24


def _as_float32(values: list[float]) -> object:
    return pytest.approx([float(np.float32(v)) for v in values], rel=FLOAT32_HALF_ULP, abs=1e-38)


@pytest.mark.parametrize("quantity", ["sky", "irradiance"])
def test_order_three_is_the_engine_layout_with_the_published_constants(tmp_path, quantity: str) -> None:
    coefficients = np.array(json.loads((DATA / "handmade.json").read_text())["coefficients"])[:9]
    scaled = coefficients * reference.band_factors(3, quantity)[:, None]
    expected = _order_three_monomials(scaled)
    document = _constants(tmp_path, "handmade.json", order=3, quantity=quantity)
    vectors = document["vectors"]
    assert [v["multiplies"] for v in vectors] == [
        *(f"{c}: x y z 1" for c in "rgb"),
        *(f"{c}: xy yz z2 xz" for c in "rgb"),
        "rgb: x2-y2",
    ]
    for channel in range(3):
        for group, names in ((0, "x y z 1"), (1, "xy yz z2 xz")):
            wanted = [expected[name][channel] for name in names.split()]
            assert vectors[3 * group + channel]["value"] == _as_float32(wanted)
    assert vectors[6]["value"] == _as_float32([*expected["x2-y2"], 0.0])
    assert vectors[6]["value"][3] == 0.0


def test_a_grey_map_packs_one_channel_and_its_colour(tmp_path) -> None:
    coefficients = np.array(json.loads((DATA / "handmade_grey.json").read_text())["coefficients"])[:9]
    expected = _order_three_monomials(coefficients * reference.band_factors(3, "radiance")[:, None])
    document = _constants(tmp_path, "handmade_grey.json", order=3)
    colour = np.array(document["colour"])
    vectors = document["vectors"]
    assert [v["multiplies"] for v in vectors] == ["grey: x y z 1", "grey: xy yz z2 xz", "grey: x2-y2"]
    for vector, names in zip(vectors, ("x y z 1", "xy yz z2 xz", "x2-y2"), strict=True):
        wanted = np.array([expected[name] for name in names.split()])  # (lanes, rgb)
        grey = np.array(vector["value"][: len(wanted)])
        assert np.allclose(np.outer(grey, colour), wanted, rtol=3 * FLOAT32_HALF_ULP, atol=1e-15)
    assert vectors[2]["value"][1:] == [0.0, 0.0, 0.0]


def test_leftover_monomials_get_a_vec4_with_zero_padding(tmp_path) -> None:
    for source, labels in (("handmade.json", ("r:", "g:", "b:")), ("handmade_grey.json", ("grey:",))):
        document = _constants(tmp_path, source, order=4)
        words = [v["multiplies"].split() for v in document["vectors"]]
        leftovers = [v["value"] for v, w in zip(document["vectors"], words, strict=True) if len(w) == 2]
        groups = [w for w in words if len(w) == 5]
        assert leftovers and len(leftovers) + len(groups) == len(words)
        assert all(value[len(labels) :] == [0.0] * (4 - len(labels)) for value in leftovers)
        assert {w[0] for w in words if len(w) == 2} == {"rgb:" if len(labels) == 3 else "grey:"}
        assert [w[0] for w in groups] == list(labels) * (len(groups) // len(labels))
