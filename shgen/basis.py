"""The real SH basis of docs/conventions.md by a normalized recursion (no factorials).

The recursion is written once over anything that supports +, - and * (numpy arrays for
evaluation, polynomials for code generation), so the emitted polynomials and the numpy
reference are the same mathematics.

With z the polar coordinate and s = sqrt(x^2 + y^2), the orthonormal basis is
    Y_l0 = Q_l0(z),  Y_l,+m = sqrt(2) Q_lm(z) Re((x + iy)^m),  Y_l,-m = sqrt(2) Q_lm(z) Im((x + iy)^m)
where Q_lm = K_lm P_l^m / s^m is a polynomial in z. Q obeys the usual normalized three-term
recurrence in l, started from the sectoral constants Q_mm, so no power of s is ever divided
out and the poles are exact.
"""

from __future__ import annotations

import math
from functools import cache
from typing import TypeVar

T = TypeVar("T")

# Q_lm(1) grows like sqrt((l+m)!/(l-m)!) / (2^m m!), still far from overflow here.
MAX_ORDER = 101
SQRT2 = math.sqrt(2.0)
Y00 = 1.0 / math.sqrt(4.0 * math.pi)  # Y_00, the constant
Y1 = math.sqrt(3.0 / (4.0 * math.pi))  # Y_1m = Y1 times y, z or x


def flat_index(l: int, m: int) -> int:
    return l * (l + 1) + m


def check_order(order: int) -> None:
    if order < 1:
        raise ValueError(f"order must be at least 1, got {order}")
    if order > MAX_ORDER:
        raise ValueError(f"order {order} is beyond the supported maximum of {MAX_ORDER} (degree {MAX_ORDER - 1})")


@cache
def sectoral_constant(m: int) -> float:
    """Q_mm = K_mm (2m-1)!!, from Q_00 = 1/sqrt(4 pi) and Q_mm = sqrt((2m+1)/(2m)) Q_(m-1)(m-1)."""
    value = 1.0 / math.sqrt(4.0 * math.pi)
    for k in range(1, m + 1):
        value *= math.sqrt((2 * k + 1) / (2 * k))
    return value


def recurrence_constants(l: int, m: int) -> tuple[float, float]:
    """(a, b) with Q_lm = a (z Q_(l-1)m - b Q_(l-2)m), for l >= m + 2."""
    a = math.sqrt((4 * l * l - 1) / (l * l - m * m))
    b = math.sqrt(((l - 1) ** 2 - m * m) / (4 * (l - 1) ** 2 - 1))
    return a, b


def legendre_q(order: int, z: T, one: T) -> dict[tuple[int, int], T]:
    """Q_lm(z) for 0 <= m <= l < order."""
    check_order(order)
    q: dict[tuple[int, int], T] = {}
    for m in range(order):
        q[m, m] = one * sectoral_constant(m)  # type: ignore[operator]
        if m + 1 < order:
            q[m + 1, m] = z * (math.sqrt(2 * m + 3) * sectoral_constant(m))  # type: ignore[operator]
        for l in range(m + 2, order):
            a, b = recurrence_constants(l, m)
            q[l, m] = (z * q[l - 1, m] - q[l - 2, m] * b) * a  # type: ignore[operator]
    return q


def azimuthal_powers(order: int, x: T, y: T, one: T) -> list[tuple[T, T]]:
    """(Re, Im) of (x + iy)^m for m < order, by repeated complex multiplication."""
    powers = [(one, one * 0.0)]  # type: ignore[operator]
    for _ in range(1, order):
        re, im = powers[-1]
        powers.append((re * x - im * y, re * y + im * x))  # type: ignore[operator]
    return powers


def combine(order: int, q: dict[tuple[int, int], T], powers: list[tuple[T, T]]) -> list[T]:
    """The L*L basis values in flat index order from the polar and azimuthal factors."""
    values: list[T | None] = [None] * (order * order)
    for l in range(order):
        values[flat_index(l, 0)] = q[l, 0]
        for m in range(1, l + 1):
            re, im = powers[m]
            scaled = q[l, m] * SQRT2  # type: ignore[operator]
            values[flat_index(l, m)] = scaled * re
            values[flat_index(l, -m)] = scaled * im
    return values  # type: ignore[return-value]


def real_sh(order: int, x: T, y: T, z: T, one: T) -> list[T]:
    """All L*L basis functions at (x, y, z), which must be a unit direction."""
    return combine(order, legendre_q(order, z, one), azimuthal_powers(order, x, y, one))


def band_of(index: int) -> int:
    return math.isqrt(index)


def order_of(count: int) -> int:
    """The order N of a set of N*N coefficients."""
    order = math.isqrt(count)
    if order * order != count or order < 1:
        raise ValueError(f"{count} coefficients is not a square number N*N")
    return order
