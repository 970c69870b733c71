"""The auto window at its limits, against closed forms (zonal functions f(t) = sum g_l P_l(t),
as in test_windows.py), and the windows' profiles against NumPy's own sinc: no arithmetic that
warns. Written for the mutants the second reading of the record found not equivalent
(docs/mutation-review.md: choose_window_27, _29, _53, _55, _58 and _profile_38)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from values.test_windows import AXES, zonal

from shgen import windows

ORDER = 2


def _channels(g: list[float]) -> np.ndarray:
    return np.stack([zonal(g, AXES[k], len(g)) for k in range(3)], axis=1)


def _closed_form_width(slope: float) -> float:
    """f = 1 + a t under a Hann window of width h keeps band 1 times w = (1 + cos(pi / h)) / 2;
    its minimum 1 - a w stays above -T times its peak 1 + a w while w <= (1 + T) / (a (1 - T))."""
    target = windows.AUTO_TARGET
    widest = (1 + target) / (slope * (1 - target))
    return math.pi / math.acos(2 * widest - 1)


def test_a_function_that_is_zero_everywhere_needs_no_window() -> None:
    assert windows.choose_window("auto", np.zeros((ORDER * ORDER, 3))).name == "none"


def test_a_function_that_touches_zero_needs_no_window() -> None:
    """1 + t is 0 at t = -1 and nowhere below."""
    assert windows.choose_window("auto", _channels([1.0, 1.0])).name == "none"


@pytest.mark.parametrize("excess", [3e-4, 1e-3, 1e-2])
def test_a_slightly_negative_function_gets_the_closed_form_width(excess: float) -> None:
    choice = windows.choose_window("auto", _channels([1.0, 1.0 + excess]))
    assert choice.name == "hann" and choice.width == pytest.approx(_closed_form_width(1.0 + excess), rel=1e-7)


def test_the_widest_window_searched_is_64_times_the_order() -> None:
    """1 + 1.0001 t needs a width of 157 bands, past the search's bound of 64 times the order
    (128): the bound is what it gets, to the bisection's 2^-24 of the last bracket [64, 128]."""
    assert _closed_form_width(1.0001) > 64 * ORDER
    choice = windows.choose_window("auto", _channels([1.0, 1.0001]))
    assert choice.name == "hann" and choice.width == 64.0 * ORDER - 32.0 * ORDER * 2.0**-24


@pytest.mark.parametrize("name", ["lanczos", "sinc4"])
@pytest.mark.parametrize("order", [1, 5, 9])
def test_the_sinc_windows_are_numpys_sinc_and_warn_of_nothing(name: str, order: int) -> None:
    expected = np.sinc(np.arange(order) / order) ** (4 if name == "sinc4" else 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # sin(0) / 0 at band 0 once warned before being masked
        factors = windows.band_window(name, order)
    np.testing.assert_allclose(factors, expected, rtol=1e-15, atol=0)


def test_the_minimum_search_warns_of_nothing_and_finds_the_closed_form() -> None:
    """1 + 1.5 t has its minimum -0.5 at t = -1 (minus the axis); the search refines it with
    every warning an error (NumPy deprecates finfo(None): minimum_48 in the review)."""
    values = _channels([1.0, 1.5])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        found = windows.minimum(values)
    assert found.value == pytest.approx(-0.5, abs=1e-9)
    assert np.dot(found.direction, AXES[found.channel]) == pytest.approx(-1.0, abs=1e-9)
