"""The auto window does not depend on how bright the map is, and finds a widest Hann window far
beyond the classic width when that is where the ringing starts (zonal functions, as in
test_windows.py, whose extremes are exact)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.polynomial import legendre
from values.test_windows import AXES, hann, lowest, zonal

from shgen import windows


def _widest(g: list[float], start: float) -> float:
    """The widest Hann width whose windowed sum stays above the target, by doubling from
    `start` and bisecting to 2^-60 of the bracket."""

    def negative(width: float) -> bool:
        windowed = [g[l] * hann(l, width) for l in range(len(g))]
        top = max(abs(float(legendre.legval(t, windowed))) for t in (-1, 1))
        return lowest(windowed)[0] < -windows.AUTO_TARGET * top

    inside, outside = start, 2 * start
    assert not negative(inside)
    while not negative(outside):
        inside, outside = outside, 2 * outside
    for _ in range(60):
        middle = 0.5 * (inside + outside)
        inside, outside = (inside, middle) if negative(middle) else (middle, outside)
    return inside


def _lights(g: list[float], scale: float) -> np.ndarray:
    order = len(g)
    channels = [zonal([0.05], AXES[0], order), zonal(g, AXES[1], order), zonal([0.1], AXES[2], order)]
    return scale * np.stack(channels, axis=1)


@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_the_choice_is_the_same_at_any_brightness(scale: float) -> None:
    point = [(2 * l + 1) / (4 * math.pi) for l in range(3)]  # a point light: width pi / acos(-1/3)
    target = windows.AUTO_TARGET
    width = math.pi / math.acos(2 * (1 + target) / (3 * (1 - target)) - 1)
    choice = windows.choose_window("auto", _lights(point, scale))
    assert (choice.name, choice.width) == ("hann", pytest.approx(width, rel=1e-6))


def test_a_widest_window_far_beyond_the_classic_width() -> None:
    g = [(2 * l + 1) / (4 * math.pi) * s for l, s in enumerate([1.0, 0.35, 0.36])]
    width = _widest(g, 3.0)
    assert 48 < width < 96  # beyond 16 times the order
    choice = windows.choose_window("auto", _lights(g, 1.0))
    assert (choice.name, choice.width) == ("hann", pytest.approx(width, rel=1e-6))
