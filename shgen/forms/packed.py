"""The packed form: coefficients as run-time vec4 constants, evaluated by dot products.

Monomials go four to a vec4; each full group costs one dot product per channel against that
channel's vec4 of coefficients. The few monomials left over get one vec4 each, holding the RGB
coefficients, and cost one multiply-add. At order 3 this is exactly the seven-vec4 layout
engines use: (x, y, z, 1) and (xy, yz, zz, zx) per channel, then x^2 - y^2 for RGB.
"""

from __future__ import annotations

import numpy as np

from shgen.expr import (
    Const,
    Construct,
    Dot,
    Function,
    Let,
    Mul,
    Node,
    Ref,
    Sub,
    Swizzle,
    Uniform,
    sum_of,
)
from shgen.forms.colour import apply_colour
from shgen.forms.monomials import MonomialBuilder, emission_order, monomial_name
from shgen.forms.prepare import Prepared
from shgen.polynomial import RELIES_ON_UNIT_NORMAL, Monomial, expand, reduce_on_sphere

# Order 3 as engines lay it out; "x2-y2" is the one merged monomial.
ENGINE_GROUPS = (((1, 0, 0), (0, 1, 0), (0, 0, 1), (0, 0, 0)), ((1, 1, 0), (0, 1, 1), (0, 0, 2), (1, 0, 1)))
X2_MINUS_Y2 = "x2-y2"


def _monomial_list(prepared: Prepared) -> tuple[list[tuple[Monomial | str, np.ndarray]], tuple[str, ...]]:
    terms = expand(prepared.values)
    if prepared.order == 3:
        # The non-reduced expansion: x^2 and y^2 only come from Y22, with opposite signs.
        x2 = terms.pop((2, 0, 0), None)
        terms.pop((0, 2, 0), None)
        listed: list[tuple[Monomial | str, np.ndarray]] = []
        for monomial in (m for group in ENGINE_GROUPS for m in group):
            listed.append((monomial, terms.pop(monomial, np.zeros(prepared.channels))))
        if x2 is not None:
            listed.append((X2_MINUS_Y2, x2))
        return listed, ()
    reduced = reduce_on_sphere(terms)
    ordered = sorted(reduced, key=emission_order)
    ordered = ordered[1:] + ordered[:1] if ordered and ordered[0] == (0, 0, 0) else ordered
    return [(m, reduced[m]) for m in ordered], (RELIES_ON_UNIT_NORMAL,)


def packed_function(prepared: Prepared) -> Function:
    listed, notes = _monomial_list(prepared)
    builder = MonomialBuilder()

    def monomial_node(monomial: Monomial | str) -> Node:
        if monomial == X2_MINUS_Y2:
            return Sub(builder.node((2, 0, 0)), builder.node((0, 2, 0)))
        if monomial == (0, 0, 0):
            return Const((1.0,))
        return builder.node(monomial)  # type: ignore[arg-type]

    uniforms: list[tuple[float, float, float, float]] = []
    labels: list[str] = []
    channels = prepared.channels
    full = len(listed) // 4
    channel_sums: list[list[Node]] = [[] for _ in range(channels)]
    for group in range(full):
        members = listed[4 * group : 4 * group + 4]
        vector = Construct(tuple(monomial_node(m) for m, _ in members))
        name = f"m{group}"
        builder.lets.append(Let(name, vector))
        for channel in range(channels):
            uniforms.append(tuple(float(value[channel]) for _, value in members))  # type: ignore[arg-type]
            labels.append(f"{'rgb'[channel] if channels == 3 else 'grey'}: " + " ".join(_label(m) for m, _ in members))
            channel_sums[channel].append(Dot(Uniform(len(uniforms) - 1), Ref(name, 4)))
    terms: list[Node] = []
    if full:
        names = ("red", "green", "blue") if channels == 3 else ("luma",)
        for name, sums in zip(names, channel_sums, strict=True):
            builder.lets.append(Let(name, sum_of(sums)))
        refs = tuple(Ref(name, 1) for name in names)
        terms.append(Construct(refs) if channels == 3 else refs[0])
    for monomial, value in listed[4 * full :]:
        rgb = [float(v) for v in value] + [0.0] * (3 - channels)
        uniforms.append((rgb[0], rgb[1], rgb[2], 0.0))
        labels.append(f"{'rgb' if channels == 3 else 'grey'}: {_label(monomial)}")
        column: Node = Swizzle(Uniform(len(uniforms) - 1), "xyz" if channels == 3 else "x")
        terms.append(column if monomial == (0, 0, 0) else Mul(column, monomial_node(monomial)))  # no x * 1
    result = sum_of(terms) if terms else Const((0.0,) * 3)
    result = apply_colour(prepared, builder.lets, result)
    return Function(tuple(builder.lets), result, tuple(uniforms), tuple(labels), notes)


def _label(monomial: Monomial | str) -> str:
    if isinstance(monomial, str):
        return monomial
    return monomial_name(monomial) or "1"
