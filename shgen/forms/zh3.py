"""The ZH3 form: bands 0 and 1 as a linear function of n, and band 2 as one zonal term
z Y_20(t) with t = n . a, for the order-3 values shgen.zh3 makes (whose band 2 is exactly
that zonal term, about the luminance's band-1 axis a):

    c + n.x bx + n.y by + n.z bz + t^2 q,   c = band 0 - z k,  q = 3 z k,  Y_20 = k (3 t^2 - 1)

one dot product, one square and four multiply-adds per channel, against the five quadratic
monomials of the order-3 forms."""

from __future__ import annotations

import math

import numpy as np

from shgen.basis import Y00, Y1
from shgen.expr import Add, Const, Dot, Function, Input, Let, Mul, Node, Normal, Ref, constant
from shgen.forms.colour import apply_colour
from shgen.forms.prepare import Prepared
from shgen.zh3 import band_one_vector, zonal_axis, zonal_coefficient

K20 = math.sqrt(5.0 / (16.0 * math.pi))  # Y_20(t) = K20 (3 t^2 - 1)


def zh3_function(prepared: Prepared) -> Function:
    values = prepared.values
    linear = band_one_vector(values) * Y1  # (3, channels): the x, y, z multipliers
    constant_part = values[0] * Y00
    lets: list[Let] = []
    terms: list[Node] = [constant(constant_part)]
    axis = zonal_axis(values)
    zonal = zonal_coefficient(values, axis) if axis is not None else np.zeros(prepared.channels)
    if np.any(zonal):
        assert axis is not None
        constant_part = constant_part - K20 * zonal
        terms = [constant(constant_part)]
        lets.append(Let("t", Dot(Normal(), Const(tuple(float(v) for v in axis)))))
    for component in range(3):
        if np.any(linear[component]):
            terms.append(Mul(Input(component), constant(linear[component])))
    if np.any(zonal):
        lets.append(Let("t2", Mul(Ref("t", 1), Ref("t", 1))))
        terms.append(Mul(Ref("t2", 1), constant(3.0 * K20 * zonal)))
    result: Node = terms[0]
    for term in terms[1:]:
        result = Add(result, term)
    result = apply_colour(prepared, lets, result)
    note = "relies on |n| = 1 (the zonal term is written 3 t^2 - 1 with t = n.a)"
    return Function(tuple(lets), result, notes=(note,))
