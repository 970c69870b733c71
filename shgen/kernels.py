"""Zonal kernels applied per band: the clamped cosine (Lambert) and the emitted quantities."""

from __future__ import annotations

import math

QUANTITIES = ("radiance", "irradiance", "sky")


def lambert_band_factor(l: int) -> float:
    """A_l of docs/conventions.md: pi, 2 pi / 3, 0 for odd l > 1, and for even l >= 2
    A_l = 2 pi (-1)^(l/2 - 1) / ((l + 2)(l - 1)) * C(l, l/2) / 2^l,
    with C(l, l/2) / 2^l formed as a product of ratios so that nothing overflows at any l.
    """
    if l < 0:
        raise ValueError("band index must be non-negative")
    if l == 0:
        return math.pi
    if l == 1:
        return 2.0 * math.pi / 3.0
    if l % 2:
        return 0.0
    central = 1.0
    for k in range(1, l // 2 + 1):
        central *= (2 * k - 1) / (2 * k)
    sign = -1.0 if (l // 2 - 1) % 2 else 1.0
    return 2.0 * math.pi * sign / ((l + 2) * (l - 1)) * central


def quantity_band_factor(quantity: str, l: int) -> float:
    """What band l of the radiance coefficients is multiplied by for each emitted quantity."""
    if quantity == "irradiance":
        return lambert_band_factor(l)
    if quantity == "radiance":
        return lambert_band_factor(l) / math.pi
    if quantity == "sky":
        return 1.0
    raise ValueError(f"unknown quantity {quantity!r}; expected one of {', '.join(QUANTITIES)}")


def compact_light_factor(quantity: str) -> float:
    """What a compact light's irradiance at normal incidence is multiplied by for each emitted
    quantity: the lights light surfaces, but are not part of the sky field's SH sum."""
    factors = {"irradiance": 1.0, "radiance": 1.0 / math.pi, "sky": 0.0}
    if quantity not in factors:
        raise ValueError(f"unknown quantity {quantity!r}; expected one of {', '.join(QUANTITIES)}")
    return factors[quantity]
