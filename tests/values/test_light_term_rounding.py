"""The interpreter's light term max(0, n . d) c at half and single precision: every operation
rounds to the body's type, the dot product's products and then each partial sum in order, as
a GPU evaluating it at that precision does (the measured error of a medium variant with lights
is this evaluation's)."""

from __future__ import annotations

import numpy as np
import pytest
import reference

from shgen.expr import Const, Dot, Function, Max, Mul, Normal, interpret

DIRECTION = (0.30151134, 0.90453403, -0.30151134)
COLOUR = (3.7, 1.9, 0.45)


def _by_hand(normals: np.ndarray, kind: type) -> np.ndarray:
    n = normals.astype(kind)
    d = np.array(DIRECTION, dtype=np.float64).astype(kind)
    total = (n[:, 0] * d[0]).astype(kind)
    for k in (1, 2):
        total = (total + (n[:, k] * d[k]).astype(kind)).astype(kind)
    lit = np.maximum(total, kind(0.0))
    return (np.array(COLOUR, dtype=np.float64).astype(kind)[None, :] * lit[:, None]).astype(kind).astype(np.float64)


@pytest.mark.parametrize("kind", [np.float16, np.float32])
def test_the_light_term_rounds_each_step_to_the_bodys_type(kind: type) -> None:
    normals = reference.fibonacci(4000)
    function = Function((), Mul(Const(COLOUR), Max(Dot(Normal(), Const(DIRECTION)), Const((0.0,)))))
    found = interpret(function, normals, kind)
    expected = _by_hand(normals, kind)
    np.testing.assert_array_equal(found, expected)
    # and the rounding shows: half precision is not the float64 value
    exact = np.maximum(normals @ np.array(DIRECTION), 0.0)[:, None] * np.array(COLOUR)[None, :]
    assert np.abs(found - exact).max() > (1e-4 if kind == np.float16 else 1e-8)
