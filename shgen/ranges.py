"""Keeping every literal and intermediate of a function inside its precision's range.

GLSL ES guarantees mediump only (-2^14, 2^14), and half has 10 mantissa bits with a normal
range down to 2^-14: a body whose values leave that range overflows or loses its digits. A
power-of-two scale, taken out of the body and applied at full precision after it, fixes both
and is exact in binary. Full precision is only scaled at the edges of float32's range.
"""

from __future__ import annotations

import math

import numpy as np

from shgen.errors import ShgenError
from shgen.expr import Function, Input, Node, interpret
from shgen.sphere import check_normals

HALF_LIMIT = 16384.0
# Scale a medium body so that its largest value sits here: far from the limit, far above 2^-14.
HALF_TARGET = 256.0
HALF_LOW = 1.0 / 16.0
FLOAT_LOW, FLOAT_HIGH = 2.0**-100, 2.0**100


def largest_value(function: Function) -> float:
    """max |value| of every literal, constant and intermediate over many unit normals (float64);
    the result itself counts too, since a medium body computes it before the scale."""
    largest = [0.0]

    def observe(node: Node, value: np.ndarray) -> None:
        if isinstance(node, Input):
            return  # the normal's components: within [-1, 1] whatever the map
        finite = np.abs(value[np.isfinite(value)])
        if finite.size:
            largest[0] = max(largest[0], float(finite.max()))

    interpret(function, check_normals(20000), np.float64, observe=observe)
    return largest[0]


def scale_exponent(function: Function, precision: str, coefficients: np.ndarray) -> int:
    """k such that the body should evaluate 2^-k times the function (0: no scaling needed).

    At high precision, coefficients well inside float32's range need no look at the
    intermediates: no arrangement grows or shrinks them by 10^10 (2^-100..2^100 is the test)."""
    if precision == "high":
        magnitude = float(np.abs(coefficients).max()) if coefficients.size else 0.0
        if magnitude == 0.0 or 1e-20 <= magnitude <= 1e20:
            return 0
    largest = largest_value(function)
    if largest == 0.0:
        return 0
    if precision == "medium":
        if HALF_LOW <= largest <= HALF_LIMIT / 4:
            return 0
        return round(math.log2(largest / HALF_TARGET))
    if FLOAT_LOW <= largest <= FLOAT_HIGH:
        return 0
    return round(math.log2(largest))


def check_range(function: Function, precision: str) -> None:
    largest = largest_value(function)
    if precision == "medium" and largest > HALF_LIMIT / 4:
        raise ShgenError(
            f"a medium-precision body needs values up to {largest:.3g} even after scaling, beyond the"
            f" +-{HALF_LIMIT:g} that mediump guarantees: use --precision high"
        )
