"""The folded form: one polynomial in n.x, n.y, n.z with every constant multiplied in.

E(n) = sum_l f_l sum_m L_lm Y_lm(n) is expanded into monomials at generation time; the
basis normalization, the quantity's band factor (A_l, A_l / pi or 1) and the coefficients
become one RGB literal per monomial. Monomials of degree two and more are built once each
as products of lower ones; terms that are exactly zero never appear.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shgen.basis import order_of
from shgen.expr import Const, Function, Input, Let, Mul, Node, Ref, sum_of
from shgen.polynomial import Monomial, basis_polynomials, weighted_sum
from shgen.projection import band_factors

_LETTERS = "xyz"


@dataclass(frozen=True)
class FoldedPolynomial:
    order: int
    quantity: str
    terms: dict[Monomial, np.ndarray]  # monomial -> RGB coefficient, zeros removed


def fold(coefficients: np.ndarray, quantity: str) -> FoldedPolynomial:
    order = order_of(len(coefficients))
    scaled = np.asarray(coefficients, dtype=np.float64) * band_factors(order, quantity)[:, None]
    return FoldedPolynomial(order, quantity, weighted_sum(basis_polynomials(order), scaled))


def monomial_name(monomial: Monomial) -> str:
    return "".join(
        letter + (str(power) if power > 1 else "")
        for letter, power in zip(_LETTERS, monomial, strict=True)
        if power
    )


def _emission_order(monomial: Monomial) -> tuple[int, tuple[int, int, int]]:
    a, b, c = monomial
    return (a + b + c, (-a, -b, -c))


class _MonomialBuilder:
    """Builds each needed monomial once, as the product of two available ones where it can
    (x^4 = x^2 * x^2), else of the largest available one and a remainder built the same way."""

    def __init__(self) -> None:
        self.lets: list[Let] = []
        self.built: dict[Monomial, Node] = {}

    def _available(self, monomial: Monomial) -> bool:
        return sum(monomial) == 1 or monomial in self.built

    def node(self, monomial: Monomial) -> Node:
        if sum(monomial) == 1:
            return Input(monomial.index(1))
        if monomial in self.built:
            return self.built[monomial]
        divisors = [
            d
            for d in [*sorted(self.built, key=_emission_order), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
            if all(a <= b for a, b in zip(d, monomial, strict=True))
        ]
        split = [d for d in divisors if self._available(_remainder(monomial, d))]
        factor = split[0] if split else max(divisors, key=sum)
        value = Mul(self.node(factor), self.node(_remainder(monomial, factor)))
        name = monomial_name(monomial)
        self.lets.append(Let(name, value))
        self.built[monomial] = Ref(name, 1)
        return self.built[monomial]


def _remainder(monomial: Monomial, divisor: Monomial) -> Monomial:
    return (monomial[0] - divisor[0], monomial[1] - divisor[1], monomial[2] - divisor[2])


def folded_function(polynomial: FoldedPolynomial) -> Function:
    builder = _MonomialBuilder()
    terms: list[Node] = []
    for monomial in sorted(polynomial.terms, key=_emission_order):
        colour = Const(tuple(float(v) for v in polynomial.terms[monomial]))
        terms.append(colour if sum(monomial) == 0 else Mul(colour, builder.node(monomial)))
    if not terms:
        terms = [Const((0.0, 0.0, 0.0))]
    return Function(tuple(builder.lets), sum_of(terms))
