"""The interpreter's --normalize entry and exit (expr.with_full_precision_parts) at single and
half precision, against the same steps written out here: len2 = n . n and u = n / sqrt(len2)
at full precision (float32), the body at its own precision on u, and the fallback where len2
is not above 1e-30 (a zero normal, a NaN one, and one exactly at the threshold)."""

from __future__ import annotations

import numpy as np
import pytest
import reference

from shgen.expr import Const, Function, Input, Mul, interpret, with_full_precision_parts

F32 = np.float32
WEIGHTS = (2.0, 3.0, -4.0)
FALLBACK = (0.25, 0.5, 0.75)
THRESHOLD = F32(1e-30)


def _at_threshold() -> np.ndarray:
    """A normal (x, 0, 0) whose float32 x * x is exactly the float32 threshold."""
    x = F32(np.sqrt(np.float64(THRESHOLD)))
    for _ in range(2000):
        if x * x == THRESHOLD:
            return np.array([[float(x), 0.0, 0.0]])
        x = np.nextafter(x, F32(np.inf)) if x * x < THRESHOLD else np.nextafter(x, F32(0))
    raise AssertionError("no float32 square is the threshold")


def _normals() -> np.ndarray:
    unit = reference.fibonacci(300)
    return np.concatenate([unit, unit[:20] * 1e-6, unit[:20] * 1e15, np.zeros((1, 3)), [[np.nan] * 3], _at_threshold()])


def _by_hand(normals: np.ndarray, body_kind: type) -> np.ndarray:
    n = normals.astype(F32)
    len2 = (n[:, 0] * n[:, 0]).astype(F32)
    for k in (1, 2):
        len2 = (len2 + (n[:, k] * n[:, k]).astype(F32)).astype(F32)
    with np.errstate(divide="ignore", invalid="ignore"):
        rsqrt = (F32(1.0) / np.sqrt(len2)).astype(F32)
        u = (n * rsqrt[:, None]).astype(F32)
    body_input = u.astype(body_kind)  # the medium body's own copy of the normal
    weights = np.array([F32(w) for w in WEIGHTS]).astype(body_kind)
    value = (weights[None, :] * body_input[:, :1]).astype(body_kind).astype(F32)
    return np.where((len2 > THRESHOLD)[:, None], value, np.array(FALLBACK, F32)[None, :]).astype(np.float64)


@pytest.mark.parametrize(("precision", "kind"), [("high", np.float32), ("medium", np.float16)])
def test_normalizing_rounds_as_written_and_falls_back_below_the_threshold(precision: str, kind: type) -> None:
    body = Function((), Mul(Const(WEIGHTS), Input(0)))
    function = with_full_precision_parts(body, precision, normalize=True, fallback=FALLBACK)
    normals = _normals()
    found = interpret(function, normals, kind)
    np.testing.assert_array_equal(found, _by_hand(normals, kind))
    assert np.array_equal(found[-3:], np.array([FALLBACK] * 3))  # zero, NaN, exactly at the threshold
