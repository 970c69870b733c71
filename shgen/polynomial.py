"""Sparse polynomials in x, y, z, used to expand the SH basis into monomials for folding."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from shgen.basis import real_sh

Monomial = tuple[int, int, int]  # exponents of x, y, z
AXES = "xyz"
RELIES_ON_UNIT_NORMAL = "relies on |n| = 1 (z*z is replaced by 1 - x*x - y*y)"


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
            total[key] = total.get(key, np.zeros_like(weight, dtype=np.float64)) + value * weight
    return {key: value for key, value in total.items() if np.any(value)}


def reduce_on_sphere(terms: Mapping[Monomial, np.ndarray]) -> dict[Monomial, np.ndarray]:
    """The same function on the unit sphere with z^2 replaced by 1 - x^2 - y^2 until no
    monomial has z to a power above 1: the smallest monomial set for a given degree."""
    reduced: dict[Monomial, np.ndarray] = {}
    pending = dict(terms)
    while pending:
        (a, b, c), value = max(pending.items(), key=lambda item: item[0][2])
        del pending[a, b, c]
        if c < 2:
            reduced[a, b, c] = reduced.get((a, b, c), 0.0) + value
            continue
        for key, sign in (((a, b, c - 2), 1.0), ((a + 2, b, c - 2), -1.0), ((a, b + 2, c - 2), -1.0)):
            pending[key] = pending.get(key, 0.0) + sign * value
    return {key: value for key, value in reduced.items() if np.any(value)}


def expand(values: np.ndarray) -> dict[Monomial, np.ndarray]:
    """sum_i values[i] Y_i as monomials: values is (L*L, channels)."""
    order = int(np.sqrt(len(values)))
    return weighted_sum(basis_polynomials(order), values)
