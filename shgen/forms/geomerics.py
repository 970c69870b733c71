"""The l1-geomerics form: Geomerics' reconstruction (shgen.geomerics) with every per-channel
constant folded in,

    q = max(n . (R1 / 2r) + 1/2, 0),   E = R0 a + R0 (1 - a)(p + 1) q^p

one dot product per channel, an add, a max (q reaches 0 only by rounding, and every target
leaves pow of a negative base undefined), a pow and a multiply-add."""

from __future__ import annotations

import numpy as np

from shgen.expr import Add, Const, Construct, Dot, Function, Let, Max, Mul, Node, Normal, Pow, Ref, constant
from shgen.forms.colour import apply_colour
from shgen.forms.fits import DEFAULT_FIT, FitChoice, reconstruction
from shgen.forms.prepare import Prepared


def geomerics_function(prepared: Prepared, fit: FitChoice = DEFAULT_FIT) -> Function:
    half_direction, power, constant_part, amplitude = reconstruction(prepared.values, fit).shape_constants()
    channels = prepared.channels
    lets: list[Let] = []
    if not np.any(amplitude):
        flat = apply_colour(prepared, lets, constant(constant_part))
        return Function(tuple(lets), flat)
    dots: list[Node] = [
        Dot(Normal(), constant(half_direction[:, c])) if amplitude[c] else Const((0.0,)) for c in range(channels)
    ]
    cosine = dots[0] if channels == 1 else Construct(tuple(dots))
    # The floor as wide as q: WGSL's max takes no scalar beside a vector.
    lets.append(Let("q", Max(Add(cosine, Const((0.5,))), Const((0.0,) * channels))))
    shaped: Node = Mul(Pow(Ref("q", channels), constant(power)), constant(amplitude))
    whole = Add(constant(constant_part), shaped) if np.any(constant_part) else shaped
    result = apply_colour(prepared, lets, whole)
    return Function(tuple(lets), result)
