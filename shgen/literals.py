"""Every floating-point literal of every language is formatted here."""

from __future__ import annotations

import numpy as np


def _single(value: float) -> np.float32:
    """The float32 a shader holds for the value; ValueError where none does."""
    with np.errstate(over="ignore"):  # too large is the error below, not a warning
        single = np.float32(value)
    if not np.isfinite(single):
        raise ValueError(f"{value!r} does not fit a 32-bit float")
    return single


def float_literal(value: float) -> str:
    """9 significant digits of the float32 value (reads back exactly), always with a '.' or an
    exponent so that no language takes it for an integer."""
    single = _single(value)
    if single == 0.0:
        return "0.0"  # no negative zero either
    text = f"{float(single):.9g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        if "." not in mantissa:
            mantissa += ".0"
        return f"{mantissa}e{int(exponent)}"
    return text if "." in text else text + ".0"


def float32_number(value: float) -> float:
    """A value as a float32 reads it, for JSON: the double of the shortest decimal that reads
    back as the same float32, so the file carries what the shader gets (and not the last bits
    of a float64 sum, which differ between CPUs' BLAS kernels)."""
    single = _single(value)
    return float(np.format_float_scientific(single, unique=True)) if single != 0.0 else 0.0
