"""Band windows against ringing, and the minimum of an SH function over the sphere.

A window multiplies band l by w(l / h): h = order gives the classic window, and a smaller h
narrows it. `auto` keeps the exact projection when it is non-negative and otherwise finds,
by bisection on h, the widest Hann window that makes it so: the mildest change that removes
the ringing (P.-P. Sloan, "Deringing Spherical Harmonics", SIGGRAPH Asia 2017, does the same).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from shgen.basis import order_of
from shgen.projection import basis_matrix, evaluate
from shgen.sphere import fibonacci_directions

WINDOWS = ("none", "hann", "lanczos", "sinc4", "auto")
NEGATIVE = 1e-9  # of the peak: below this a function counts as going negative
AUTO_TARGET = 0.5 * NEGATIVE  # of the windowed peak: auto leaves no minimum that would warn


DENSE_COUNT = 20000
# The largest angle from any direction to the nearest of the dense directions, with margin:
# the golden spiral's covering radius is about 0.6 of its mean spacing sqrt(4 pi / N).
DENSE_COVERING = 1.5 * float(np.sqrt(4.0 * np.pi / DENSE_COUNT))


@lru_cache(maxsize=1)
def _dense() -> np.ndarray:
    return fibonacci_directions(DENSE_COUNT)


@lru_cache(maxsize=8)
def _field(data: bytes, shape: tuple[int, int]) -> np.ndarray:
    field = evaluate(np.frombuffer(data, dtype=np.float64).reshape(shape), _dense(), "sky")
    field.setflags(write=False)
    return field


def dense_field(values: np.ndarray) -> np.ndarray:
    """sum_i values[i, c] Y_i at the dense directions (remembered: prepare asks twice)."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    return _field(values.tobytes(), values.shape)


def certainly_positive(values: np.ndarray) -> bool:
    """Whether every channel is positive over the whole sphere, proven from the dense samples."""
    return _lower_bound(values) > 0.0


def _lower_bound(values: np.ndarray) -> float:
    """A value below every channel over the whole sphere (-inf where none is proven).

    Along any great circle a band-limited function of degree n is a trigonometric polynomial
    of degree n, so Bernstein's inequality bounds its slope by n max|f|: no point is further
    than DENSE_COVERING from a sample, so f >= (sampled minimum) - n h max|f|, with
    max|f| <= (sampled max) / (1 - n h)."""
    reach = (order_of(len(values)) - 1) * DENSE_COVERING
    if reach >= 1.0:
        return -np.inf
    field = dense_field(values)
    lowest = np.inf
    for channel in range(field.shape[1]):  # a column at a time: numpy's axis-0 reductions are slow
        column = field[:, channel]
        bound = float(np.abs(column).max()) / (1.0 - reach)
        lowest = min(lowest, float(column.min()) - reach * bound)
    return lowest


def _profile(name: str, x: np.ndarray) -> np.ndarray:
    inside = x < 1.0
    if name == "hann":
        return np.where(inside, 0.5 * (1.0 + np.cos(np.pi * x)), 0.0)
    sinc = np.where(x > 0, np.sin(np.pi * x) / np.where(x > 0, np.pi * x, 1.0), 1.0)
    if name == "lanczos":
        return np.where(inside, sinc, 0.0)
    if name == "sinc4":
        return np.where(inside, sinc**4, 0.0)
    raise ValueError(f"unknown window {name!r}")


def band_window(name: str, order: int, width: float | None = None) -> np.ndarray:
    """(order,) factors for bands 0..order-1; `none` is all ones."""
    if name == "none":
        return np.ones(order)
    return _profile(name, np.arange(order) / float(width or order))


def per_coefficient(factors: np.ndarray) -> np.ndarray:
    return np.repeat(factors, [2 * l + 1 for l in range(len(factors))])


@dataclass(frozen=True)
class Extreme:
    value: float
    direction: tuple[float, float, float]
    channel: int


def minimum(values: np.ndarray) -> Extreme:
    """min over the sphere of sum_i values[i, c] Y_i: dense sampling, then local refinement of
    the lowest samples of each channel by a shrinking pattern search on the sphere, all
    candidates at once (remembered: each output of a probe asks for the same one)."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    return _minimum(values.tobytes(), values.shape, -np.inf)


def goes_below(values: np.ndarray, level: float) -> bool:
    """Whether minimum(values).value < level, deciding without the search where the dense
    samples already do: the search starts at the lowest sample and only descends, so a sample
    below the level decides yes, and Bernstein's bound (certainly_positive) above it no."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    field = dense_field(values)
    if float(field.min()) < level:
        return True
    if _lower_bound(values) >= level:
        return False
    return _minimum(values.tobytes(), values.shape, level).value < level


@lru_cache(maxsize=32)
def _minimum(data: bytes, shape: tuple[int, int], stop_below: float) -> Extreme:
    """The search of minimum(), stopping early once it is below stop_below (-inf: never)."""
    values = np.frombuffer(data, dtype=np.float64).reshape(shape)
    field = dense_field(values)
    if certainly_positive(values):  # no refinement needed: the sampled minimum stands for it
        k, channel = np.unravel_index(int(np.argmin(field)), field.shape)
        return Extreme(float(field[k, channel]), tuple(float(v) for v in _dense()[k]), int(channel))  # type: ignore[arg-type]
    starts = [(int(k), c) for c in range(values.shape[1]) for k in np.argsort(field[:, c])[:4]]
    index = np.arange(len(starts))
    points = _dense()[[k for k, _ in starts]]
    channels = np.array([c for _, c in starts])
    lows = field[[k for k, _ in starts], channels]
    steps = np.full(len(starts), 0.02)
    # Moving along a ring of equal minima improves by rounding noise alone: demand more than
    # that, and bound the walk.
    noise = 1e-13 * max(float(np.abs(field).max()), np.finfo(float).tiny)
    for _ in range(400):
        if steps.max() <= 1e-7 or lows.min() < stop_below:
            break
        tangent_a, tangent_b = _tangents(points)
        scaled_a, scaled_b = steps[:, None] * tangent_a, steps[:, None] * tangent_b
        moves = np.stack([points + scaled_a, points - scaled_a, points + scaled_b, points - scaled_b], axis=1)
        moves /= np.sqrt(np.sum(moves * moves, axis=2, keepdims=True))
        candidates = _basis_values(values, moves.reshape(-1, 3)).reshape(len(starts), 4, -1)[index, :, channels]
        best = np.argmin(candidates, axis=1)
        improved = candidates[index, best] < lows - noise
        points = np.where(improved[:, None], moves[index, best], points)
        lows = np.where(improved, candidates[index, best], lows)
        steps = np.where(improved, steps, 0.5 * steps)
    k = int(np.argmin(lows))
    return Extreme(float(lows[k]), tuple(float(v) for v in points[k]), int(channels[k]))  # type: ignore[arg-type]


def _tangents(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents at each point: a = p x e (e the x axis, or the y axis where p is
    within 0.9 of the x axis), b = p x a; written out, as numpy's cross costs more than the
    products themselves for a few dozen points."""
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    near_x = np.abs(x) >= 0.9
    zero = np.zeros_like(x)
    tangent_a = np.where(near_x[:, None], np.stack([-z, zero, x], axis=1), np.stack([zero, z, -y], axis=1))
    tangent_a /= np.sqrt(np.sum(tangent_a * tangent_a, axis=1, keepdims=True))
    a_x, a_y, a_z = tangent_a[:, 0], tangent_a[:, 1], tangent_a[:, 2]
    tangent_b = np.stack([y * a_z - z * a_y, z * a_x - x * a_z, x * a_y - y * a_x], axis=1)
    return tangent_a, tangent_b


def _basis_values(values: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """sum_i values[i, c] Y_i at a few directions (the search's, one table: no chunks)."""
    return basis_matrix(order_of(len(values)), directions) @ values


def peak(values: np.ndarray) -> float:
    return float(np.abs(dense_field(values)).max())


@dataclass(frozen=True)
class WindowChoice:
    name: str
    width: float | None  # None: the classic width (the order)
    factors: np.ndarray  # per band

    def describe(self) -> str:
        if self.name == "none":
            return "none (the exact projection)"
        width = f" of width {self.width:.6g} bands" if self.width is not None else ""
        return f"{self.name}{width}"


def choose_window(name: str, scaled: np.ndarray) -> WindowChoice:
    """The window for these band-scaled coefficients; `auto` is the mildest non-negative one."""
    order = order_of(len(scaled))
    if name != "auto":
        return WindowChoice(name, None, band_window(name, order))

    def negative(width: float) -> bool:
        windowed = scaled * per_coefficient(band_window("hann", order, width))[:, None]
        return goes_below(windowed, -AUTO_TARGET * peak(windowed))

    if not negative(float("inf")) or order == 1:
        return WindowChoice("none", None, np.ones(order))
    # Width 0 keeps band 0 alone: non-negative for a real map. A wider window is milder, so
    # the bracket [low, high] (non-negative at low, negative at high) grows to the right
    # only while the classic width is still non-negative; a compact light at a low order
    # rings even through the classic Hann window, and then [0, order] is the bracket.
    low, high = 0.0, float(order)
    while not negative(high) and high < 64.0 * order:
        low, high = high, high * 2.0
    for _ in range(24):  # the width to 2^-24 of its bracket
        middle = 0.5 * (low + high)
        if negative(middle):
            high = middle
        else:
            low = middle
    return WindowChoice("hann", low, band_window("hann", order, low))
