"""ZH3 (Roughton, Sloan, Silvennoinen, Iwanicki and Shirley, "ZH3: Quadratic Zonal Harmonics",
I3D 2024): bands 0 and 1 of the SH sum plus, per channel, one zonal quadratic term about the
axis of the luminance's band 1, in place of the five band-2 coefficients.

Both variants return order-3 coefficients whose band 2 is exactly that zonal term, so every
later step (band factors, windows, the check against the float64 sum) treats them as any SH
set: `zonal_projection` keeps the best zonal fit of the map's own band 2, `hallucinated`
estimates it from bands 0 and 1 alone, with the paper's fit z = L0 (0.08 r + 0.6 r^2), r the
channel's band 1 along the axis over its band 0.
"""

from __future__ import annotations

import math

import numpy as np

from shgen.projection import basis_matrix

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709 / sRGB primaries
# A zonal band-2 function z Y_20(a . n) has the coefficients z UNIT Y_2m(a): a unit vector.
UNIT = math.sqrt(4.0 * math.pi / 5.0)


def band_one_vector(values: np.ndarray) -> np.ndarray:
    """Band 1 of (L*L, channels) values as (x, y, z) vectors per channel: (3, channels)."""
    return np.asarray(values)[[3, 1, 2]]


def zonal_axis(values: np.ndarray) -> np.ndarray | None:
    """The unit axis of band 1 of the luminance (of the only channel, for one), or None."""
    vectors = band_one_vector(values)
    axis = vectors @ LUMINANCE if vectors.shape[1] == 3 else vectors[:, 0]
    length = float(np.linalg.norm(axis))
    return axis / length if length > 0.0 and math.isfinite(length) else None


def zonal_band_two(axis: np.ndarray, zonal: np.ndarray) -> np.ndarray:
    """The five band-2 coefficients of zonal[c] Y_20(axis . n), per channel: (5, channels)."""
    return UNIT * basis_matrix(3, axis[None, :])[0, 4:9, None] * zonal[None, :]


def zonal_coefficient(values: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The least-squares zonal coefficient of band 2 about the axis, per channel."""
    return UNIT * (basis_matrix(3, axis[None, :])[0, 4:9] @ np.asarray(values)[4:9])


def zonal_projection(coefficients: np.ndarray) -> np.ndarray:
    """Bands 0 and 1 as they are, band 2 replaced by its zonal part about the luminance axis."""
    values = np.array(coefficients[:9], dtype=np.float64)
    axis = zonal_axis(values)
    values[4:9] = 0.0 if axis is None else zonal_band_two(axis, zonal_coefficient(coefficients, axis))
    return values


def hallucinated(coefficients: np.ndarray) -> np.ndarray:
    """Bands 0 and 1 as they are, band 2 the zonal term the paper estimates from them."""
    values = np.zeros((9, np.asarray(coefficients).shape[1]))
    values[:4] = coefficients[:4]
    axis = zonal_axis(values)
    if axis is None:
        return values
    band_zero = values[0]
    along = np.abs(axis @ band_one_vector(values))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(band_zero > 0.0, along / band_zero, 0.0)
    values[4:9] = zonal_band_two(axis, band_zero * (0.08 * ratio + 0.6 * ratio * ratio))
    return values
