"""The SH sum's evaluation details the other tests take for granted: the default quantity, any
shape of directions, float32 directions, and the basis tables remembered for read-only
direction sets, which must never be handed to another set or outlive a change; and a field
that is zero everywhere is not positive."""

from __future__ import annotations

import numpy as np
import reference

from shgen.projection import evaluate
from shgen.windows import certainly_positive

COEFFICIENTS = np.random.default_rng(11).normal(size=(16, 3))


def _expected(directions: np.ndarray) -> np.ndarray:
    return reference.evaluate(COEFFICIENTS, np.asarray(directions, dtype=np.float64).reshape(-1, 3), "sky")


def test_the_default_quantity_is_the_field_itself() -> None:
    directions = reference.fibonacci(50)
    assert np.array_equal(evaluate(COEFFICIENTS, directions), evaluate(COEFFICIENTS, directions, "sky"))
    assert np.allclose(evaluate(COEFFICIENTS, directions), _expected(directions), rtol=0, atol=1e-12)


def test_directions_of_any_shape_give_values_of_that_shape() -> None:
    directions = reference.fibonacci(24).reshape(2, 12, 3)
    values = evaluate(COEFFICIENTS, directions, "sky")
    assert values.shape == (2, 12, 3)
    assert np.allclose(values.reshape(-1, 3), _expected(directions), rtol=0, atol=1e-12)


def test_float32_directions_are_evaluated_in_float64() -> None:
    directions = reference.fibonacci(40).astype(np.float32)
    assert np.array_equal(
        evaluate(COEFFICIENTS, directions, "sky"), evaluate(COEFFICIENTS, directions.astype(np.float64), "sky")
    )


def test_a_remembered_basis_belongs_to_its_own_directions() -> None:
    first = reference.fibonacci(30).copy()  # two read-only sets without a base
    second = reference.fibonacci(31)[:30].copy()
    for directions in (first, second):
        directions.setflags(write=False)  # read-only sets without a base are not remembered
        assert np.allclose(evaluate(COEFFICIENTS, directions, "sky"), _expected(directions), rtol=0, atol=1e-12)
    writable = reference.fibonacci(20)
    assert np.allclose(evaluate(COEFFICIENTS, writable, "sky"), _expected(writable), rtol=0, atol=1e-12)
    other = reference.fibonacci(21)[:20].copy()
    assert np.allclose(evaluate(COEFFICIENTS, other, "sky"), _expected(other), rtol=0, atol=1e-12)


def test_a_writable_view_is_evaluated_afresh_after_it_changes() -> None:
    storage = reference.fibonacci(64).copy()
    view = storage[:32]  # a view: it has a base, and it can change under the caller
    assert np.allclose(evaluate(COEFFICIENTS, view, "sky"), _expected(view), rtol=0, atol=1e-12)
    view[:] = reference.fibonacci(64)[32:]
    assert np.allclose(evaluate(COEFFICIENTS, view, "sky"), _expected(view), rtol=0, atol=1e-12)


def test_a_read_only_view_is_remembered_and_still_right() -> None:
    storage = reference.fibonacci(48)
    view = storage[:40]
    view.setflags(write=False)
    for _ in range(2):
        assert np.allclose(evaluate(COEFFICIENTS, view, "sky"), _expected(view), rtol=0, atol=1e-12)


def test_a_field_that_is_zero_everywhere_is_not_positive() -> None:
    assert certainly_positive(np.zeros((9, 3))) is False
    assert certainly_positive(np.array([[3.0, 3.0, 3.0]] + [[0.0, 0.0, 0.0]] * 8)) is True
