"""The parts of shgen.cmgen_window around Sloan's bound, against what cmgen's source states
(Filament libs/ibl CubemapSH): its sinc^4 window per band, the rotation that brings band 1 to
+z (rows: x from the cross product of the reversed band-1 direction with +y, then y, then the
direction), and the exact power-of-two scaling, written out here in float64 with the tests'
own SH basis (tests/reference.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from reference import fibonacci, real_sh

from shgen.cmgen_window import _power_of_two_scaled, aligned, factors, sinc4


def _sinc4(band: int, cutoff: float) -> float:
    if band == 0:
        return 1.0
    if band >= cutoff:
        return 0.0
    x = math.pi * band / cutoff
    return (math.sin(x) / x) ** 4


@pytest.mark.parametrize("cutoff", [1.0, 1.5, 2.0, 2.25, 3.0, 3.7, 5.5, 8.125, 12.9, 13.0])
def test_each_bands_factor_is_sinc_to_the_fourth(cutoff: float) -> None:
    for band in range(3):
        value = sinc4(band, cutoff)
        assert type(value) is np.float32
        expected = _sinc4(band, cutoff)
        if expected in (0.0, 1.0):
            assert value == expected, (band, cutoff)  # exactly: cmgen's branches, not the formula
        else:
            assert value == pytest.approx(expected, rel=4e-6), (band, cutoff)
    row = factors(cutoff)
    assert row.dtype == np.float32 and row.shape == (9,)
    assert list(row) == [sinc4(0, cutoff)] + [sinc4(1, cutoff)] * 3 + [sinc4(2, cutoff)] * 5


def _turn(direction: np.ndarray) -> np.ndarray:
    d = direction / np.linalg.norm(direction)
    x = np.cross(-d, [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    return np.array([x, np.cross(x, -d), d])


def _turned_by_fit(channel: np.ndarray, turn: np.ndarray) -> np.ndarray:
    """g(n) = f(turn^T n), so that g is largest along turn d = +z: fitted on 4000 directions."""
    directions = fibonacci(4000)
    values = real_sh(3, directions @ turn) @ channel  # rows: (turn^T n)^T = n^T turn
    fitted, *_ = np.linalg.lstsq(real_sh(3, directions), values, rcond=None)
    return fitted


def test_band_one_is_turned_onto_plus_z_as_cmgen_turns_it() -> None:
    rng = np.random.default_rng(23)
    for _ in range(40):
        channel = rng.normal(size=9)
        result = aligned(channel)
        assert result is not None and result.dtype == np.float64
        band_one = math.sqrt(channel[1] ** 2 + channel[2] ** 2 + channel[3] ** 2)
        np.testing.assert_allclose(result[[1, 3]], 0.0, atol=1e-12)
        assert result[2] == pytest.approx(band_one, rel=1e-12) and result[0] == pytest.approx(channel[0], rel=1e-14)
        direction = np.array([channel[3], channel[1], channel[2]])
        np.testing.assert_allclose(result, _turned_by_fit(channel, _turn(direction)), atol=1e-10)


@pytest.mark.parametrize(
    "band_one",
    [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (-0.5, 0.0, 0.0)],  # (y, z, x): none, along +y, along -y
)
def test_no_turn_where_cmgen_would_divide_by_zero(band_one: tuple[float, float, float]) -> None:
    channel = np.array([1.0, *band_one, 0.3, -0.2, 0.1, 0.4, 0.5])
    assert aligned(channel) is None


def test_a_band_one_just_off_y_is_turned() -> None:
    channel = np.array([1.0, 2.0, 0.0, 1e-9, 0.3, -0.2, 0.1, 0.4, 0.5])
    result = aligned(channel)
    assert result is not None and result[2] == pytest.approx(math.hypot(2.0, 1e-9), rel=1e-12)


@pytest.mark.parametrize("largest", [3.0e-30, 0.7, 1.0, 6.5, 2.0**40 + 1.0, 3.0e38, 1.0e300])
def test_the_scaling_is_an_exact_power_of_two_to_just_below_one(largest: float) -> None:
    channel = np.array([largest, -0.25 * largest, 0.5, 0.0, -largest, 1e-3 * largest, 0.0, 0.0, 0.0])
    scaled = _power_of_two_scaled(channel)
    peak = float(np.abs(scaled).max())
    assert 0.5 <= peak < 1.0
    ratio = channel[0] / scaled[0]
    assert math.frexp(ratio)[0] == 0.5  # a power of two: every element scaled exactly
    np.testing.assert_array_equal(scaled * ratio, channel)


@pytest.mark.parametrize("value", [0.0, math.inf, -math.inf, math.nan])
def test_a_channel_with_no_finite_scale_is_left_as_it_is(value: float) -> None:
    channel = np.array([value, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert _power_of_two_scaled(channel) is channel


def test_a_float32_channel_is_turned_as_its_float64_value_is() -> None:
    rng = np.random.default_rng(29)
    for _ in range(20):
        single = rng.normal(size=9).astype(np.float32)
        assert np.array_equal(aligned(single), aligned(single.astype(np.float64)))


def _bisection(never_negative: bool, high: float = 13.0) -> tuple[float, int]:
    """cmgen's search over [3, high] when every cut-off is (or none is) free of negativity, in
    float64: halve until the interval is under 0.1 band, at most 16 times."""
    low, steps = 3.0, 0
    while steps < 16 and low + 0.1 < high:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if never_negative else (low, middle)
        steps += 1
    return low, steps


def test_the_search_stops_once_the_interval_is_under_a_tenth_of_a_band() -> None:
    from shgen.cmgen_window import cutoff

    low, steps = _bisection(True)
    assert steps == 7  # 10 / 2^7 < 0.1 <= 10 / 2^6
    for _ in range(2):  # each channel searches below the last one's cut-off, as cmgen does
        low, _ = _bisection(True, low)
    positive = np.zeros((9, 3))
    positive[0] = 1.0  # a constant: never negative, whatever the window
    assert cutoff(positive) == pytest.approx(low, abs=1e-5)
    ringing = np.zeros((9, 3))
    ringing[0], ringing[2], ringing[6] = 0.05, 1.0, 1.0  # negative under any window of the range
    assert cutoff(ringing) == pytest.approx(_bisection(False)[0], abs=1e-6) == 3.0


def _search(channels: list[np.ndarray]) -> float:
    """cmgen's search written out in float32 step by step, on shgen's bound: a cut-off is
    negative when the windowed channel's bound is below 0 (cmgen's `shmin(...) < 0`)."""
    from shgen.cmgen_window import _power_of_two_scaled, sloan_minimum

    f32 = np.float32
    found = f32(13.0)
    for channel in channels:
        turned = aligned(_power_of_two_scaled(channel))
        low, high = f32(3.0), found
        for _ in range(16):
            if not low + f32(0.1) < high:
                break
            middle = f32(f32(0.5) * (low + high))
            if turned is not None and sloan_minimum(turned * factors(float(middle))) < 0:
                high = middle
            else:
                low = middle
        found = min(found, low)
    return float(found)


def test_a_bound_of_exactly_zero_is_not_negative() -> None:
    from shgen.cmgen_window import _power_of_two_scaled, cutoff, sloan_minimum

    # found by a search over float32 neighbours: at the first cut-off tried, 8, this channel's
    # bound is exactly 0 in float32, which cmgen's `< 0` does not count as negative
    channel = np.zeros(9)
    channel[0], channel[2] = 0.7809978723526003, 0.50000003
    assert sloan_minimum(aligned(_power_of_two_scaled(channel)) * factors(8.0)) == 0.0
    irradiance = np.tile(channel[:, None], (1, 3))
    assert cutoff(irradiance) == _search([channel] * 3)
