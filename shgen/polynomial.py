"""Sparse polynomials in x, y, z, used to expand the SH basis into monomials for folding."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from shgen.basis import real_sh

Monomial = tuple[int, int, int]  # exponents of x, y, z


class Polynomial:
    """A sparse polynomial: monomial exponents -> coefficient (a float or an RGB array)."""

    __slots__ = ("terms",)

    def __init__(self, terms: Mapping[Monomial, float] | None = None) -> None:
        self.terms: dict[Monomial, float] = {k: v for k, v in (terms or {}).items() if v != 0.0}

    @staticmethod
    def variable(index: int) -> Polynomial:
        exponents = [0, 0, 0]
        exponents[index] = 1
        return Polynomial({tuple(exponents): 1.0})  # type: ignore[dict-item]

    def __add__(self, other: Polynomial) -> Polynomial:
        terms = dict(self.terms)
        for key, value in other.terms.items():
            terms[key] = terms.get(key, 0.0) + value
        return Polynomial(terms)

    def __sub__(self, other: Polynomial) -> Polynomial:
        return self + other * -1.0

    def __mul__(self, other: Polynomial | float) -> Polynomial:
        if not isinstance(other, Polynomial):
            return Polynomial({k: v * other for k, v in self.terms.items()})
        terms: dict[Monomial, float] = {}
        for (a1, b1, c1), v1 in self.terms.items():
            for (a2, b2, c2), v2 in other.terms.items():
                key = (a1 + a2, b1 + b2, c1 + c2)
                terms[key] = terms.get(key, 0.0) + v1 * v2
        return Polynomial(terms)

    __rmul__ = __mul__


def basis_polynomials(order: int) -> list[Polynomial]:
    """Each basis function Y_i as a polynomial in x, y, z (exact on the unit sphere)."""
    x, y, z = (Polynomial.variable(i) for i in range(3))
    return real_sh(order, x, y, z, Polynomial({(0, 0, 0): 1.0}))


def weighted_sum(polynomials: Iterable[Polynomial], weights: np.ndarray) -> dict[Monomial, np.ndarray]:
    """sum_i weights[i] * polynomials[i], with RGB weights: monomial -> (3,) coefficients."""
    total: dict[Monomial, np.ndarray] = {}
    for polynomial, weight in zip(polynomials, weights, strict=True):
        if not np.any(weight):
            continue  # an exactly-zero coefficient contributes no term at all
        for key, value in polynomial.terms.items():
            total[key] = total.get(key, np.zeros(3)) + value * weight
    return {key: value for key, value in total.items() if np.any(value)}


def evaluate_monomials(terms: Mapping[Monomial, np.ndarray], points: np.ndarray) -> np.ndarray:
    out = np.zeros((len(points), 3))
    for (a, b, c), coefficient in terms.items():
        out += (points[:, 0] ** a * points[:, 1] ** b * points[:, 2] ** c)[:, None] * coefficient
    return out
