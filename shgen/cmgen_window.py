"""Filament cmgen's automatic SH window (`--sh-window auto`, its default), as its source does it.

cmgen (google/filament, libs/ibl CubemapSH::windowSH with cutoff 0) windows the three bands
of the irradiance it computes with a sinc^4 window, w(l) = (sin(pi l / W) / (pi l / W))^4 for
l < W and 0 beyond, whose cut-off W it searches per channel: bisection over [numBands,
4 numBands + 1] (at most 16 steps, until the interval is under 0.1 band), keeping the widest
cut-off at which the windowed channel's minimum over the sphere, by P.-P. Sloan's bound
("Deringing Spherical Harmonics", SIGGRAPH Asia 2017), is not negative; the smallest cut-off of
the three channels then windows all three. cmgen does it in float32, and so does this, step
for step; only the rotation that aligns band 1 with +z is computed in float64 (with shgen's
exact SH rotation, where cmgen rotates in float32), which moves the minimum by rounding only.
"""

from __future__ import annotations

import math

import numpy as np

from shgen.projection import orthogonal_transform_matrix

BANDS = 3  # cmgen's automatic window works for 1 to 3 bands; Filament's irradiance has 3
SEARCH_STEPS = 16
NEWTON_MOST = 64  # cmgen's loop has no bound; a float32 Newton iteration that cycles ends here
f32 = np.float32
# cmgen's constants, as float literals (Sloan's polynomial factors of the basis, no sign:
# only |m| = 0 factors and magnitudes enter the bound).
_SQRT_PI, _SQRT_3, _SQRT_5, _SQRT_15 = f32(1.7724538509), f32(1.7320508076), f32(2.2360679775), f32(3.8729833462)
A0 = f32(1.0) / (f32(2.0) * _SQRT_PI)
A2 = _SQRT_3 / (f32(2.0) * _SQRT_PI)
A4 = _SQRT_15 / (f32(2.0) * _SQRT_PI)
A6 = _SQRT_5 / (f32(4.0) * _SQRT_PI)
A8 = _SQRT_15 / (f32(4.0) * _SQRT_PI)


def sinc4(band: int, cutoff: float) -> np.float32:
    """cmgen's sincWindow(l, w): 1 for band 0, 0 from the cut-off on, else sinc^4."""
    if band == 0:
        return f32(1.0)
    if band >= cutoff:
        return f32(0.0)
    x = (f32(math.pi) * f32(band)) / f32(cutoff)
    x = f32(np.sin(x)) / x
    return f32(x**4)


def factors(cutoff: float) -> np.ndarray:
    """The window's factor for each of the nine coefficients."""
    return np.array([sinc4(math.isqrt(i), cutoff) for i in range(BANDS * BANDS)], dtype=np.float32)


def aligned(channel: np.ndarray) -> np.ndarray | None:
    """One channel's nine coefficients (shgen's basis) turned so that its band-1 part points
    along +z, by the rotation cmgen builds (rows x, y and the band-1 direction, x from the cross
    product with +y); None where cmgen's normalize would divide by zero (no band 1, or band 1
    along y), which cmgen's comparisons then take as not negative."""
    direction = np.array([channel[3], channel[1], channel[2]], dtype=np.float64)  # x, y, z
    length = float(np.linalg.norm(direction))
    if length == 0.0:
        return None
    direction /= length
    x_axis = np.cross(-direction, [0.0, 1.0, 0.0])
    if float(np.linalg.norm(x_axis)) == 0.0:
        return None
    x_axis /= np.linalg.norm(x_axis)
    y_axis = np.cross(x_axis, -direction)
    turn = np.array([x_axis, y_axis, direction])
    key = tuple(tuple(float(v) for v in row) for row in turn)
    return orthogonal_transform_matrix(BANDS, key) @ np.asarray(channel, dtype=np.float64)


def sloan_minimum(f: np.ndarray) -> np.float32:
    """cmgen's shmin of a channel already aligned (band 1 along +z), in float32."""
    f = np.asarray(f, dtype=np.float32)
    m2max = A8 * f32(np.sqrt(f[8] * f[8] + f[4] * f[4]))
    a = f32(3) * A6 * f[6] + m2max
    b = A2 * f[2]
    c = A0 * f[0] - A6 * f[6] - m2max
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        zmin = -b / (f32(2.0) * a)
        m0min_z = a * zmin * zmin + b * zmin + c
    m0min_b = min(a + b + c, a - b + c)
    m0min = m0min_z if (a > 0 and -1 <= zmin <= 1) else m0min_b
    d = A4 * f32(np.sqrt(f[5] * f[5] + f[7] * f[7]))
    minimum = f32(m0min - f32(0.5) * d)
    if not minimum < 0:
        return minimum

    def func(x: np.float32) -> np.float32:
        return f32((a * x * x + b * x + c) + (d * x * f32(np.sqrt(f32(1) - x * x))))

    def increment(x: np.float32) -> np.float32:
        root = f32(np.sqrt(f32(1) - x * x))
        top = (x * x - f32(1)) * (d - f32(2) * d * x * x + (b + f32(2) * a * x) * root)
        bottom = f32(3) * d * x - f32(2) * d * x * x * x - f32(2) * a * f32((f32(1) - x * x) ** f32(1.5))
        return f32(top / bottom)

    z = f32(-math.sqrt(0.5))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(NEWTON_MOST):
            minimum = func(z)
            dz = increment(z)
            z = f32(z - dz)
            if not (abs(z) <= 1 and abs(dz) > f32(1e-5)):
                break
        if abs(z) > 1:
            minimum = min(func(f32(1)), func(f32(-1)))
    return f32(minimum)


def _power_of_two_scaled(channel: np.ndarray) -> np.ndarray:
    """The channel times the power of two that brings its largest coefficient near 1: exact in
    binary, so every float32 step rounds as it would unscaled, while a map brighter than float32
    (which cmgen could not hold either) stays finite; the search decides on signs alone."""
    largest = float(np.abs(channel).max())
    if largest == 0.0 or not math.isfinite(largest):
        return channel
    return channel * 2.0 ** -math.frexp(largest)[1]


def cutoff(irradiance: np.ndarray) -> float:
    """cmgen's cut-off for (9, 3) irradiance coefficients (E, or E / pi: only signs decide)."""
    values = np.asarray(irradiance, dtype=np.float64)
    found = f32(BANDS * 4 + 1)
    for channel in range(values.shape[1]):
        turned = aligned(_power_of_two_scaled(values[:, channel]))
        low, high = f32(BANDS), found
        for _ in range(SEARCH_STEPS):
            if not low + f32(0.1) < high:
                break
            middle = f32(f32(0.5) * (low + high))
            negative = turned is not None and sloan_minimum(turned * factors(float(middle))) < 0
            if negative:
                high = middle
            else:
                low = middle
        found = min(found, low)
    return float(found)
