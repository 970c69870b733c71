"""Spherical Gaussians (as in The Order: 1886 and Call of Duty; Pettineo's "SG series", 2016):
N lobes on fixed, well-spread axes d_k (the golden-angle spiral of N points), one sharpness
lambda for all of them, each lobe's colour fitted:

    E(n) = sum_k a_k exp(lambda (n . d_k - 1))

The lobes are fitted to the function itself (the irradiance, E/pi or radiance), not to the
radiance and then convolved with an approximate cosine lobe: for a fixed lambda the colours
are the linear least-squares fit over the sphere, and lambda is the one of a fixed ladder, then
a golden-section refinement, whose fit has the least error while the lobes do not cancel (their
colours' sum stays within CANCELLATION_MOST of the function's peak, so float32 and half keep
the digits the fit needs)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shgen.fitting import least_squares, residual_rms
from shgen.sphere import fibonacci_directions

LOBES = tuple(range(4, 13))
DEFAULT_LOBES = 12
SHARPNESS_LADDER = tuple(float(v) for v in np.geomspace(0.25, 32.0, 22))
REFINE_STEPS = 24
CANCELLATION_MOST = 32.0


@dataclass(frozen=True)
class Gaussians:
    axes: np.ndarray  # (N, 3) unit axes
    sharpness: float
    colours: np.ndarray  # (N, channels)

    def values(self, normals: np.ndarray) -> np.ndarray:
        """E(n) at (K, 3) normals: (K, channels), in float64."""
        return lobe_values(normals, self.axes, self.sharpness) @ self.colours


def lobe_axes(count: int) -> np.ndarray:
    return fibonacci_directions(count)


def lobe_values(normals: np.ndarray, axes: np.ndarray, sharpness: float) -> np.ndarray:
    """(K, N): exp(lambda (n . d_k - 1)), each lobe 1 on its axis."""
    cosines = np.asarray(normals, dtype=np.float64) @ np.asarray(axes, dtype=np.float64).T
    return np.exp(sharpness * (cosines - 1.0))


def _fit_at(
    samples: np.ndarray, directions: np.ndarray, axes: np.ndarray, sharpness: float
) -> tuple[float, np.ndarray, bool]:
    """(rms residual, colours, whether the lobes stay within CANCELLATION_MOST) at one lambda."""
    design = lobe_values(directions, axes, sharpness)
    colours = least_squares(design, samples)
    peak = max(float(np.abs(samples).max()), np.finfo(float).tiny)
    keeps_digits = float(np.abs(colours).sum(axis=0).max()) <= CANCELLATION_MOST * peak
    return residual_rms(design, colours, samples), colours, keeps_digits


def fit(samples: np.ndarray, count: int, directions: np.ndarray) -> Gaussians:
    """N lobes closest to `samples` at (K, 3) `directions`."""
    if count not in LOBES:
        raise ValueError(f"spherical Gaussians take {LOBES[0]} to {LOBES[-1]} lobes, not {count}")
    axes = lobe_axes(count)
    trials = [(sharpness, *_fit_at(samples, directions, axes, sharpness)) for sharpness in SHARPNESS_LADDER]
    usable = [trial for trial in trials if trial[3]] or trials[-1:]
    best = min(range(len(usable)), key=lambda k: usable[k][1])
    sharpness, error, colours, _ = usable[best]
    # Golden-section search on log lambda between the best rung's neighbours.
    low = math.log(usable[max(best - 1, 0)][0])
    high = math.log(usable[min(best + 1, len(usable) - 1)][0])
    steps = REFINE_STEPS if high > low else 0
    if not steps:
        return Gaussians(axes, sharpness, colours)
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    left, right = high - ratio * (high - low), low + ratio * (high - low)
    left_fit, right_fit = (
        _fit_at(samples, directions, axes, math.exp(left)),
        _fit_at(samples, directions, axes, math.exp(right)),
    )
    for step in range(steps):
        # The better point stays inside the narrowed bracket, as the other interior point of the
        # next step (ratio^2 = 1 - ratio): each step fits at one new sharpness.
        if _better(left_fit, right_fit):
            candidate, at = left_fit, left
            high, right, right_fit = right, left, left_fit
            left = high - ratio * (high - low)
            if step + 1 < steps:
                left_fit = _fit_at(samples, directions, axes, math.exp(left))
        else:
            candidate, at = right_fit, right
            low, left, left_fit = left, right, right_fit
            right = low + ratio * (high - low)
            if step + 1 < steps:
                right_fit = _fit_at(samples, directions, axes, math.exp(right))
        if candidate[2] and candidate[0] < error:
            sharpness, error, colours = math.exp(at), candidate[0], candidate[1]
    return Gaussians(axes, sharpness, colours)


def _better(first: tuple[float, np.ndarray, bool], second: tuple[float, np.ndarray, bool]) -> bool:
    """The first fit is to be preferred: it keeps its digits and the second does not, or has less error."""
    if first[2] != second[2]:
        return first[2]
    return first[0] <= second[0]
