"""The recurrence form: Q_lm(z) by the normalized three-term recurrence and (x + iy)^m by
complex multiplication, as in basis.py, with the coefficients folded into the sums.

No power is expanded, so nothing cancels: this stays accurate at orders where the monomial
polynomial of the folded form loses its digits.
"""

from __future__ import annotations

import math

import numpy as np

from shgen.basis import SQRT2, flat_index, recurrence_constants, sectoral_constant
from shgen.expr import Add, Const, Function, Input, Let, Mul, Node, Ref, Sub, constant, sum_of
from shgen.forms.colour import apply_colour
from shgen.forms.prepare import Prepared

X, Y, Z = Input(0), Input(1), Input(2)


def recurrence_function(prepared: Prepared) -> Function:
    order, values, channels = prepared.order, prepared.values, prepared.channels
    lets: list[Let] = []

    def bind(name: str, node: Node, node_width: int = 1) -> Ref:
        lets.append(Let(name, node))
        return Ref(name, node_width)

    def last_band(m: int) -> int:
        used = [l for l in range(m, order) if np.any(values[flat_index(l, m)]) or np.any(values[flat_index(l, -m)])]
        return max(used, default=-1)

    powers: dict[int, tuple[Node, Node]] = {1: (X, Y)}
    top_m = max((m for m in range(order) if last_band(m) >= 0), default=0)
    for m in range(2, top_m + 1):
        cosine, sine = powers[m - 1]
        powers[m] = (
            bind(f"c{m}", Sub(Mul(cosine, X), Mul(sine, Y))),
            bind(f"s{m}", Add(Mul(cosine, Y), Mul(sine, X))),
        )

    terms: list[Node] = []
    for m in range(top_m + 1):
        top = last_band(m)
        if top < 0:
            continue
        # R_l = Q_lm / Q_mm: R_m = 1, R_(m+1) = sqrt(2m+3) z, then the three-term recurrence.
        scale = sectoral_constant(m) * (SQRT2 if m else 1.0)
        ratios: dict[int, Node] = {m: Const((1.0,))}
        for l in range(m + 1, top + 1):
            if l == m + 1:
                ratio: Node = Mul(Const((math.sqrt(2 * m + 3),)), Z)
            else:
                a, b = recurrence_constants(l, m)
                step = Mul(Const((a,)), Mul(Z, ratios[l - 1]))
                ratio = Sub(step, Const((a * b,)) if l == m + 2 else Mul(Const((a * b,)), ratios[l - 2]))
            ratios[l] = bind(f"q{l}m{m}", ratio)
        for sign, label in ((1, "a"), (-1, "b")) if m else ((1, "a"),):
            sums: list[Node] = []
            for l in range(m, top + 1):
                coefficient = values[flat_index(l, sign * m)] * scale
                if np.any(coefficient):
                    sums.append(constant(coefficient) if l == m else Mul(constant(coefficient), ratios[l]))
            if not sums:
                continue
            total = sum_of(sums)
            partial = bind(f"{label}{m}", total, channels) if len(sums) > 1 else total
            terms.append(partial if m == 0 else Mul(partial, powers[m][0 if sign > 0 else 1]))
    if not terms:
        return Function((), Const((0.0, 0.0, 0.0)))
    result = apply_colour(prepared, lets, sum_of(terms))
    return Function(tuple(lets), result)
