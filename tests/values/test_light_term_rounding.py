"""The interpreter's light term max(0, n . d) c at half and single precision: every operation
rounds to the body's type, the dot product's products and then each partial sum in order, as
a GPU evaluating it at that precision does (the measured error of a medium variant with lights
is this evaluation's)."""

from __future__ import annotations

import numpy as np
import pytest
import reference

from shgen.expr import Const, Construct, Dot, Function, Input, Max, Mul, Normal, Sub, Uniform, interpret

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


def _rounded_dot(left: np.ndarray, right: np.ndarray, kind: type) -> np.ndarray:
    """Products rounded to the kind, then each partial sum, in order."""
    products = (left * right).astype(kind)
    total = products[:, :1]
    for k in range(1, products.shape[1]):
        total = (total + products[:, k : k + 1]).astype(kind)
    return total


@pytest.mark.parametrize("kind", [np.float16, np.float32])
def test_a_packed_dot_product_rounds_its_run_time_constants_to_the_bodys_type(kind: type) -> None:
    # dot(constants[0], vec4(x, y, z, 1)) per channel: the packed form's arrangement
    uniforms = ((0.1234567, -0.7654321, 0.3333333, 0.0987654),)
    monomials = Construct((Input(0), Input(1), Input(2), Const((1.0,))))
    function = Function((), Mul(Const((1.0, 0.5, 0.25)), Dot(Uniform(0), monomials)), uniforms=uniforms)
    normals = reference.fibonacci(3000)
    found = interpret(function, normals, kind)
    n = normals.astype(kind)
    inputs = np.concatenate([n, np.ones((len(n), 1), kind)], axis=1)
    constants = np.asarray(uniforms, np.float32).astype(kind)
    total = _rounded_dot(constants, inputs, kind)
    colour = np.array([np.float32(c) for c in (1.0, 0.5, 0.25)]).astype(kind)[None, :]
    np.testing.assert_array_equal(found, (colour * total).astype(kind).astype(np.float64))


def test_a_difference_rounds_before_it_is_multiplied() -> None:
    # (x - y) z at half precision: the difference rounded to half first, as the recurrence's
    # z Q_(l-1) - b Q_(l-2) is before its factor multiplies it
    function = Function((), Mul(Const((3.0, 3.0, 3.0)), Mul(Sub(Input(0), Mul(Input(1), Const((0.7,)))), Input(2))))
    normals = reference.fibonacci(3000)
    found = interpret(function, normals, np.float16)
    n = normals.astype(np.float16)
    h = np.float16
    scaled = (n[:, 1] * np.array(np.float32(0.7)).astype(h)).astype(h)
    difference = (n[:, 0] - scaled).astype(h)
    product = (difference * n[:, 2]).astype(h)
    expected = (np.array(np.float32(3.0)).astype(h) * product).astype(h).astype(np.float64)
    np.testing.assert_array_equal(found, np.repeat(expected[:, None], 3, axis=1))
