"""Monomials of the normal built once each, as products of monomials already built."""

from __future__ import annotations

from shgen.expr import Input, Let, Mul, Node, Ref
from shgen.polynomial import AXES, Monomial


def monomial_name(monomial: Monomial) -> str:
    return "".join(
        letter + (str(power) if power > 1 else "") for letter, power in zip(AXES, monomial, strict=True) if power
    )


def emission_order(monomial: Monomial) -> tuple[int, tuple[int, int, int]]:
    a, b, c = monomial
    return (a + b + c, (-a, -b, -c))


def _remainder(monomial: Monomial, divisor: Monomial) -> Monomial:
    return (monomial[0] - divisor[0], monomial[1] - divisor[1], monomial[2] - divisor[2])


class MonomialBuilder:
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
            for d in [*sorted(self.built, key=emission_order), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
            if all(a <= b for a, b in zip(d, monomial, strict=True))
        ]
        split = [d for d in divisors if self._available(_remainder(monomial, d))]
        factor = split[0] if split else max(divisors, key=sum)
        value = Mul(self.node(factor), self.node(_remainder(monomial, factor)))
        name = monomial_name(monomial)
        self.lets.append(Let(name, value))
        self.built[monomial] = Ref(name, 1)
        return self.built[monomial]
