"""The ambient-cube form: Valve's blend of six colours (shgen.ambient_cube) as Valve's shader
writes it, each axis's colour chosen by the sign of that component,

    E = x^2 (x > 0 ? C+x : C-x) + y^2 (y > 0 ? C+y : C-y) + z^2 (z > 0 ? C+z : C-z)

one vector product, three selections (a select instruction, no branch) and three
multiply-adds. Every term is a square times a non-negative colour, so the result is never
negative, in any precision, for any normal."""

from __future__ import annotations

import numpy as np

from shgen.expr import Const, Function, Greater, Input, Let, Mul, Node, Normal, Ref, Select, Swizzle, constant, sum_of
from shgen.forms.colour import apply_colour
from shgen.forms.fits import DEFAULT_FIT, FitChoice, cube_colours
from shgen.forms.prepare import Prepared
from shgen.polynomial import AXES


def ambient_cube_function(prepared: Prepared, fit: FitChoice = DEFAULT_FIT) -> Function:
    colours = cube_colours(prepared.values, fit)  # (6, channels): +x, -x, +y, -y, +z, -z
    lets: list[Let] = []
    terms: list[Node] = []
    for axis in range(3):
        positive, negative = colours[2 * axis], colours[2 * axis + 1]
        if not (np.any(positive) or np.any(negative)):
            continue
        face: Node = constant(positive)
        if not np.array_equal(positive, negative):
            face = Select(Greater(Input(axis), Const((0.0,))), constant(positive), constant(negative))
        terms.append(Mul(Swizzle(Ref("n2", 3), AXES[axis]), face))
    if terms:
        lets.append(Let("n2", Mul(Normal(), Normal())))
    result = apply_colour(prepared, lets, sum_of(terms) if terms else constant(np.zeros(prepared.channels)))
    return Function(tuple(lets), result)
