"""The ambient-cube form: Valve's six colours (shgen.ambient_cube) as a polynomial with no
selection, since x^2 C[sign of x] = x^2 (C+ + C-)/2 + x|x| (C+ - C-)/2:

    E = sum over x, y, z of  n_i^2 S_i + n_i |n_i| D_i,   S = (C+ + C-)/2,  D = (C+ - C-)/2

two vector products and six multiply-adds, no branch and no lookup."""

from __future__ import annotations

import numpy as np

from shgen.expr import Abs, Function, Let, Mul, Node, Normal, Ref, Swizzle, constant, sum_of
from shgen.forms.colour import apply_colour
from shgen.forms.fits import cube_colours
from shgen.forms.prepare import Prepared
from shgen.polynomial import AXES


def ambient_cube_function(prepared: Prepared, lobes: int = 0) -> Function:
    colours = cube_colours(prepared.values)
    even = (colours[0::2] + colours[1::2]) / 2.0  # (3, channels): S per axis
    odd = (colours[0::2] - colours[1::2]) / 2.0  # D per axis
    lets: list[Let] = []
    terms: list[Node] = []
    if np.any(even):
        lets.append(Let("n2", Mul(Normal(), Normal())))
        terms += [Mul(Swizzle(Ref("n2", 3), AXES[i]), constant(even[i])) for i in range(3) if np.any(even[i])]
    if np.any(odd):
        lets.append(Let("na", Mul(Normal(), Abs(Normal()))))
        terms += [Mul(Swizzle(Ref("na", 3), AXES[i]), constant(odd[i])) for i in range(3) if np.any(odd[i])]
    result = apply_colour(prepared, lets, sum_of(terms) if terms else constant(np.zeros(prepared.channels)))
    return Function(tuple(lets), result)
