"""The ambient-cube form: Valve's six colours (shgen.ambient_cube) as a polynomial with no
selection, since x^2 C[sign of x] = x^2 (C+ + C-)/2 + x|x| (C+ - C-)/2, and with z^2 = 1 - x^2 - y^2
on a unit normal:

    E = S_z + x^2 (S_x - S_z) + y^2 (S_y - S_z) + sum over x, y, z of n_i |n_i| D_i,
    S = (C+ + C-)/2,  D = (C+ - C-)/2

two vector products and five multiply-adds, no branch and no lookup."""

from __future__ import annotations

import numpy as np

from shgen.expr import Abs, Function, Let, Mul, Node, Normal, Ref, Swizzle, constant, sum_of
from shgen.forms.colour import apply_colour
from shgen.forms.fits import cube_colours
from shgen.forms.prepare import Prepared
from shgen.polynomial import AXES

UNIT_NOTE = "relies on |n| = 1 (z^2 is written 1 - x^2 - y^2)"


def ambient_cube_function(prepared: Prepared, lobes: int = 0) -> Function:
    colours = cube_colours(prepared.values)
    even = (colours[0::2] + colours[1::2]) / 2.0  # (3, channels): S per axis
    odd = (colours[0::2] - colours[1::2]) / 2.0  # D per axis
    lets: list[Let] = []
    terms: list[Node] = [constant(even[2])] if np.any(even[2]) else []
    squared = [even[i] - even[2] for i in range(2)]
    if any(np.any(s) for s in squared):
        lets.append(Let("n2", Mul(Normal(), Normal())))
        terms += [Mul(Swizzle(Ref("n2", 3), AXES[i]), constant(squared[i])) for i in range(2) if np.any(squared[i])]
    if np.any(odd):
        lets.append(Let("na", Mul(Normal(), Abs(Normal()))))
        terms += [Mul(Swizzle(Ref("na", 3), AXES[i]), constant(odd[i])) for i in range(3) if np.any(odd[i])]
    result = apply_colour(prepared, lets, sum_of(terms) if terms else constant(np.zeros(prepared.channels)))
    notes = (UNIT_NOTE,) if any(np.any(s) for s in squared) else ()
    return Function(tuple(lets), result, notes=notes)
