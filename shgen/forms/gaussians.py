"""The sg form: N spherical Gaussians (shgen.gaussians) with the sharpness folded into each
axis, in base 2, so each lobe is one dot product, one subtraction, one exp2 and one
multiply-add:

    exp(lambda (n . d - 1)) = exp2(n . (d lambda log2 e) - lambda log2 e)

The subtraction keeps every exp2 at most 1, so a half-precision body neither overflows nor
loses the lobe's colour to a subnormal."""

from __future__ import annotations

import math

import numpy as np

from shgen.expr import Const, Dot, Exp2, Function, Let, Mul, Node, Normal, Sub, constant, sum_of
from shgen.forms.colour import apply_colour
from shgen.forms.fits import DEFAULT_FIT, FitChoice, lobes_of
from shgen.forms.prepare import Prepared


def gaussians_function(prepared: Prepared, fit: FitChoice = DEFAULT_FIT) -> Function:
    fitted = lobes_of(prepared.values, fit)
    rate = fitted.sharpness / math.log(2.0)
    terms: list[Node] = []
    for axis, colour in zip(fitted.axes, fitted.colours, strict=True):
        if np.any(colour):
            lobe = Exp2(Sub(Dot(Normal(), constant(axis * rate)), Const((rate,))))
            terms.append(Mul(lobe, constant(colour)))
    lets: list[Let] = []
    result = apply_colour(prepared, lets, sum_of(terms) if terms else constant(np.zeros(prepared.channels)))
    return Function(tuple(lets), result)
