"""What every form evaluates: the band-scaled SH sum, pruned and, where the map's chroma
allows, collapsed to one channel times a colour."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from shgen import windows
from shgen.basis import order_of
from shgen.kernels import compact_light_factor
from shgen.lights import Light
from shgen.projection import band_factors, basis_matrix, evaluate
from shgen.sphere import check_normals
from shgen.windows import NEGATIVE, Extreme, WindowChoice, choose_window, per_coefficient

# A rank-1 (grey times colour) fit this close to the RGB function is exact for float32.
EXACT_CHROMA = 1e-7
# Power steps for the colour of a rank-1 fit: a map within tolerance of rank 1 converges in a
# few, each step multiplying the error by the second singular value over the first, squared.
POWER_STEPS = 200


@dataclass(frozen=True)
class LightTerm:
    """One compact light as the function adds it: colour * max(0, n . direction), the colour
    in the function's quantity (irradiance, or irradiance / pi for radiance)."""

    direction: tuple[float, float, float]
    colour: tuple[float, float, float]


@dataclass(frozen=True)
class Prepared:
    """sum_i values[i] * Y_i(n), times `colour` when there is one channel."""

    order: int
    quantity: str
    values: np.ndarray  # (L*L, channels): band factor times coefficient; zeros are absent terms
    colour: tuple[float, float, float] | None
    dropped: tuple[int, ...] = ()
    pruning_error: float = 0.0  # max |pruned - full| / max |full| over the check normals
    window: WindowChoice | None = None
    peak_loss: float = 0.0  # 1 - windowed peak / unwindowed peak
    lowest: Extreme | None = None  # the minimum over the sphere of what is emitted
    peak: float = 0.0
    requested_window: str = "none"  # as asked: `auto` names the choice in `window`
    lights: tuple[LightTerm, ...] = ()  # added after the SH sum; none for the sky quantity

    @property
    def goes_negative(self) -> bool:
        return self.lowest is not None and self.lowest.value < -NEGATIVE * self.peak

    @property
    def channels(self) -> int:
        return self.values.shape[1]


def _largest_basis_values(order: int) -> np.ndarray:
    """max over the sphere of |Y_i|, from dense sampling (exact at the poles, where most peak)."""
    normals = check_normals(20000)
    return np.abs(basis_matrix(order, normals)).max(axis=0)


def prepare(
    coefficients: np.ndarray,
    quantity: str,
    prune: float = 0.0,
    window: str = "none",
    lights: tuple[Light, ...] = (),
) -> Prepared:
    """The SH sum of the residual (what is left after the lights) as the form evaluates it, and
    the lights' terms in the same quantity."""
    order = order_of(len(coefficients))
    scaled = np.asarray(coefficients, dtype=np.float64) * band_factors(order, quantity)[:, None]
    choice = choose_window(window, scaled)
    windowed_peak = unwindowed_peak = windows.peak(scaled)
    if choice.name != "none":
        scaled = scaled * per_coefficient(choice.factors)[:, None]
        windowed_peak = windows.peak(scaled)
    peak_loss = 1.0 - windowed_peak / unwindowed_peak if unwindowed_peak > 0 else 0.0
    normals = check_normals()
    full = evaluate(scaled, normals, "sky")
    # The largest |value| at the check normals: what pruning and the chroma collapse are relative
    # to (the record's `peak` is the window's peak over the whole sphere).
    largest_at_normals = max(float(np.abs(full).max()), np.finfo(float).tiny)
    dropped: tuple[int, ...] = ()
    pruning_error = 0.0
    if prune > 0.0:
        contribution = np.abs(scaled).max(axis=1) * _largest_basis_values(order)
        mask = (contribution < prune * largest_at_normals) & (contribution > 0.0)
        dropped = tuple(int(i) for i in np.flatnonzero(mask))
        scaled = scaled.copy()
        scaled[mask] = 0.0
        pruning_error = float(np.abs(evaluate(scaled, normals, "sky") - full).max() / largest_at_normals)
    colour, values = _collapse_chroma(scaled, normals, largest_at_normals, max(prune, EXACT_CHROMA))
    return Prepared(
        order=order,
        quantity=quantity,
        values=values,
        colour=colour,
        dropped=dropped,
        pruning_error=pruning_error,
        window=choice,
        peak_loss=peak_loss,
        lowest=windows.minimum(scaled),
        peak=windowed_peak,
        requested_window=window,
        lights=light_terms(lights, quantity),
    )


def scaled(prepared: Prepared, factor: float) -> Prepared:
    """The same function times `factor` (a power of two: exact)."""
    lights = tuple(LightTerm(t.direction, tuple(factor * c for c in t.colour)) for t in prepared.lights)  # type: ignore[misc]
    return replace(prepared, values=prepared.values * factor, lights=lights)


def light_terms(lights: tuple[Light, ...], quantity: str) -> tuple[LightTerm, ...]:
    factor = compact_light_factor(quantity)
    if factor == 0.0:
        return ()
    return tuple(LightTerm(light.direction, tuple(factor * c for c in light.irradiance)) for light in lights)  # type: ignore[misc]


def _collapse_chroma(
    scaled: np.ndarray, normals: np.ndarray, peak: float, tolerance: float
) -> tuple[tuple[float, float, float] | None, np.ndarray]:
    """One scalar SH sum times a colour, if that reproduces the RGB function within tolerance."""
    if not np.any(scaled):
        return None, scaled
    direction = dominant_direction(scaled.tolist())
    norm = math.fsum(d * d for d in direction)
    grey = np.array([math.fsum(v * d for v, d in zip(row, direction, strict=True)) / norm for row in scaled.tolist()])
    residual = scaled - np.outer(grey, direction)
    if np.abs(evaluate(residual, normals, "sky")).max() > tolerance * peak:
        return None, scaled
    colour = (direction[0], direction[1], direction[2])
    return colour, grey[:, None]


def dominant_direction(rows: list[list[float]]) -> list[float]:
    """The top right singular vector of a matrix, scaled so its largest component is 1, in
    plain IEEE arithmetic: exactly rounded sums and a power iteration on the Gram matrix give
    the same bits on every machine, where LAPACK's SVD differs in the last bits from one CPU's
    kernels to another's and would change the emitted constants."""
    # Scaled by a power of two (exact) so the largest entry is below 1: the products of entries
    # as large as a file may hold (coefficients.VALUE_MOST) would overflow, and the direction
    # does not change with the scale.
    largest = max((abs(v) for row in rows for v in row), default=0.0)
    shift = -math.frexp(largest)[1] if largest > 0.0 else 0
    columns = [[math.ldexp(v, shift) for v in column] for column in zip(*rows, strict=True)]
    gram = [[math.fsum(a * b for a, b in zip(p, q, strict=True)) for q in columns] for p in columns]
    start = max(range(len(gram)), key=lambda k: gram[k][k])  # the column with the most energy
    vector = _largest_one(gram[start])
    for _ in range(POWER_STEPS):
        step = _largest_one([math.fsum(g * v for g, v in zip(row, vector, strict=True)) for row in gram])
        if step == vector:
            break
        vector = step
    return vector


def _largest_one(vector: list[float]) -> list[float]:
    largest = max(vector, key=abs)
    return [v / largest for v in vector]
