"""The folded form: a Horner arrangement of the polynomial on the unit sphere.

The SH sum is expanded into monomials with every constant multiplied in, z^2 is replaced by
1 - x^2 - y^2 (so the arrangement relies on |n| = 1), and what is left, A(x, y) + z B(x, y), is
evaluated by Horner's rule in x, then y, then z: almost every term costs one multiply-add.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from shgen.expr import Add, Const, Function, Input, Let, Mul, Node, Ref, constant
from shgen.forms.colour import apply_colour
from shgen.forms.prepare import Prepared
from shgen.polynomial import AXES, RELIES_ON_UNIT_NORMAL, Monomial, expand, reduce_on_sphere


class _Horner:
    def __init__(self, channels: int) -> None:
        self.channels = channels
        self.lets: list[Let] = []

    def build(self, terms: dict[Monomial, np.ndarray], variable: int, prefix: str) -> Node:
        """terms only involve variables >= `variable`."""
        if variable == 3:
            return constant(terms[0, 0, 0])
        groups: dict[int, dict[Monomial, np.ndarray]] = defaultdict(dict)
        for monomial, value in terms.items():
            groups[monomial[variable]][monomial] = value
        parts = {power: self._part(group, variable, power, prefix) for power, group in groups.items()}
        top = max(parts)
        accumulator = parts[top]
        for power in range(top - 1, -1, -1):
            product = Mul(Input(variable), accumulator)
            accumulator = Add(parts[power], product) if power in parts else product
        return accumulator

    def _part(self, group: dict[Monomial, np.ndarray], variable: int, power: int, prefix: str) -> Node:
        """The coefficient polynomial of variable^power, named when it is a sum of several terms."""
        rest = {tuple(e if k != variable else 0 for k, e in enumerate(m)): v for m, v in group.items()}
        name = prefix + AXES[variable] + (str(power) if power != 1 else "")
        node = self.build(rest, variable + 1, name)  # type: ignore[arg-type]
        if len(group) < 3 or variable == 2:
            return node
        self.lets.append(Let(name, node))
        return Ref(name, self.channels)


def folded_function(prepared: Prepared) -> Function:
    terms = reduce_on_sphere(expand(prepared.values))
    if not terms:
        return Function((), Const((0.0, 0.0, 0.0)))
    horner = _Horner(prepared.channels)
    result = horner.build(terms, 0, "p")
    result = apply_colour(prepared, horner.lets, result)
    return Function(tuple(horner.lets), result, notes=(RELIES_ON_UNIT_NORMAL,))
