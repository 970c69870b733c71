"""Window choice, the sphere minimum and the positivity proof against closed forms.

Zonal functions f(d) = sum_l g_l P_l(d . n) about an axis n have coefficients
g_l 4 pi / (2 l + 1) Y_lm(n) (the addition theorem), so their extremes are those of a
polynomial in t = d . n on [-1, 1]: exact, from the roots of its derivative."""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference
from numpy.polynomial import legendre

from shgen import windows

AXES = [np.array(v) / np.linalg.norm(v) for v in ([0.3, -0.5, 0.81], [-0.7, 0.2, -0.1], [0.05, 0.9, 0.4])]
DENSE_COUNT = 20000  # the dense set of the conventions' Fibonacci spiral that the proof samples


def zonal(g: list[float], axis: np.ndarray, order: int = 4) -> np.ndarray:
    """(order^2,) coefficients of sum_l g_l P_l(d . axis), g padded with zeros to the order."""
    g = list(g) + [0.0] * (order - len(g))
    y = reference.real_sh(order, axis[None, :])[0]
    return np.concatenate([4 * np.pi / (2 * l + 1) * g[l] * y[l * l : (l + 1) ** 2] for l in range(len(g))])


def lowest(g: list[float]) -> tuple[float, float]:
    """(min over t in [-1, 1], the t where it is) of sum_l g_l P_l(t)."""
    roots = legendre.legroots(legendre.legder(g)) if len(g) > 2 else []
    ts = [-1.0, 1.0] + [float(r.real) for r in np.atleast_1d(roots) if abs(r.imag) < 1e-12 and -1 <= r.real <= 1]
    values = [float(legendre.legval(t, g)) for t in ts]
    k = int(np.argmin(values))
    return values[k], ts[k]


def hann(l: int, width: float) -> float:
    return reference.window_factors("hann", l + 1, width)[l]


@pytest.mark.parametrize("winner", [0, 2])
def test_the_minimum_is_the_exact_minimum_of_the_lowest_channel(winner: int) -> None:
    # an isolated minimum at -axis (t = -1) in each channel, the deepest in channel `winner`
    g = [0.2, 1.0, 0.0, 0.3]  # 0.2 + 0.55 t + 0.75 t^3: -1.1 at t = -1
    scale = [1.0, 0.5, 0.8] if winner == 0 else [0.8, 0.5, 1.0]
    values = np.stack([s * zonal(g, axis) for s, axis in zip(scale, AXES, strict=True)], axis=1)
    found = windows.minimum(values)
    assert found.channel == winner
    assert found.value == pytest.approx(-1.1, rel=1e-11)
    assert np.allclose(found.direction, -AXES[winner], atol=2e-6)


def test_a_minimum_on_a_ring_is_found_to_rounding() -> None:
    g = [1.0, 0.9, 2.5]  # -0.25 + 0.9 t + 3.75 t^2: lowest on the ring t = -0.12
    value, _ = lowest(g)
    assert value == pytest.approx(-0.25 - 0.9**2 / (4 * 3.75))
    values = np.stack([zonal(g, AXES[1]), zonal([1.0], AXES[0]), zonal([2.0, 0.1], AXES[2])], axis=1)
    found = windows.minimum(values)
    assert (found.channel, found.value) == (0, pytest.approx(value, rel=1e-11))


def test_goes_below_is_the_minimum_against_a_level_on_each_side_of_every_shortcut() -> None:
    # -1.1 at -axis (closed form): the dense samples stay above it by the curvature times the
    # squared distance to the nearest sample, so levels between decide only through the search
    g = [0.2, 1.0, 0.0, 0.3]
    values = np.stack([zonal(g, AXES[0]), zonal([2.0], AXES[1]), zonal([3.0, 0.5], AXES[2])], axis=1)
    sampled = float(reference.evaluate(values, reference.fibonacci(DENSE_COUNT), "sky").min())
    assert -1.1 + 1e-9 < sampled < -1.1 + 1e-3  # some levels lie strictly between
    between = [-1.1 + f * (sampled + 1.1) for f in (1e-6, 0.5, 0.999)]
    for level, below in [(sampled + 1e-6, True), *((b, True) for b in between), (-1.1 - 1e-9, False), (-50.0, False)]:
        assert windows.goes_below(values, level) is below, level
    # a certainly positive set: a level above its lowest sample is decided by the samples, one
    # below it by the Bernstein bound
    positive = np.stack([zonal([3.0, 1.0], axis) for axis in AXES], axis=1)
    low = float(reference.evaluate(positive, reference.fibonacci(DENSE_COUNT), "sky").min())
    assert windows.goes_below(positive, low * (1 + 1e-12)) is True
    assert windows.goes_below(positive, 0.0) is False


def test_goes_below_means_strictly_below_and_reads_any_float_type() -> None:
    # -t about a dense direction: its minimum -1 is (to rounding) a dense sample, which the
    # search cannot better by more than rounding: the lowest sample is the minimum
    axis = reference.fibonacci(DENSE_COUNT)[1234]
    values = np.stack([zonal([0.0, -1.0], axis), zonal([0.5, -0.5], axis), zonal([1.0], axis)], axis=1)
    lowest = float(windows.dense_field(values).min())
    assert lowest == pytest.approx(-1.0, abs=1e-12) and windows.minimum(values).value == lowest
    assert windows.goes_below(values, lowest) is False
    assert windows.goes_below(values, float(np.nextafter(lowest, np.inf))) is True
    # float32 coefficients: the answers of their float64 values
    g = [0.2, 1.0, 0.0, 0.3]
    narrow = np.stack([zonal(g, AXES[0]), zonal([2.0], AXES[1]), zonal([3.0, 0.5], AXES[2])], axis=1).astype(np.float32)
    wide = narrow.astype(np.float64)
    sampled, true = float(windows.dense_field(wide).min()), windows.minimum(wide).value
    for level in (sampled + 1e-6, 0.5 * (sampled + true), true - 1e-9):
        assert windows.goes_below(narrow, level) is (true < level), level


def test_a_certainly_positive_function_reports_its_lowest_dense_sample() -> None:
    dense = reference.fibonacci(DENSE_COUNT)
    values = np.stack([zonal([3.0, 1.0], AXES[0]), zonal([2.0, 1.0], AXES[1]), zonal([2.5], AXES[2])], axis=1)
    sampled = reference.evaluate(values, dense, "sky")
    k = int(np.argmin(sampled[:, 1]))
    found = windows.minimum(values)
    assert found.channel == 1
    assert found.value == pytest.approx(sampled[k, 1], rel=1e-12)
    assert np.allclose(found.direction, dense[k], atol=1e-12)


def test_positivity_is_proven_exactly_as_bernstein_bounds_it() -> None:
    # f = 1 + beta z at order 2: certain when min - n h max / (1 - n h) > 0 over the dense
    # samples, n = 1 and h = 1.5 sqrt(4 pi / N) the covering radius the help states
    reach = 1.5 * math.sqrt(4 * math.pi / DENSE_COUNT)
    z = reference.fibonacci(DENSE_COUNT)[:, 2]
    # min(1 + beta z) - reach max|1 + beta z| / (1 - reach) = 0, solved for beta
    zmin, zmax = float(z.min()), float(z.max())
    edge = (1 - reach / (1 - reach)) / (reach / (1 - reach) * zmax - zmin)
    for beta, certain in ((0.999 * edge, True), (1.001 * edge, False)):
        values = zonal([1.0, beta], np.array([0.0, 0.0, 1.0]), 2)[:, None] * np.ones((1, 3))
        assert windows.certainly_positive(values) is certain, beta


@pytest.mark.parametrize(("order", "certain"), [(14, True), (15, False), (28, False)])
def test_a_constant_is_proven_positive_only_while_the_degree_allows(order: int, certain: bool) -> None:
    # a constant c: certain when c - n h c / (1 - n h) > 0, that is n h < 1/2 (degree 13 at
    # most); from n h >= 1 (degree 27) no bound holds at all
    values = np.zeros((order * order, 3))
    values[0] = 0.01
    assert windows.certainly_positive(values) is certain


def test_dense_field_reads_any_float_type() -> None:
    values = np.stack([zonal([1.0, 0.5, 0.25], axis) for axis in AXES], axis=1)
    expected = reference.evaluate(values, reference.fibonacci(DENSE_COUNT), "sky")
    assert np.allclose(windows.dense_field(values.astype(np.float32)), expected, rtol=0, atol=1e-6)
    assert np.allclose(windows.dense_field(values), expected, rtol=0, atol=1e-12)


def _delta(order: int) -> np.ndarray:
    """A point light on AXES[1] in channel 1, a tenth of one on AXES[2] in channel 2, and a
    constant in channel 0: channel 1 rings deepest."""
    point = [(2 * l + 1) / (4 * math.pi) for l in range(order)]  # sum (2l+1)/(4 pi) P_l: a delta
    weak = [0.1 * a for a in point]
    return np.stack([zonal([0.05], AXES[0], order), zonal(point, AXES[1], order), zonal(weak, AXES[2], order)], axis=1)


@pytest.mark.parametrize("order", [2, 3, 4])
def test_auto_narrows_a_point_light_to_its_exact_widest_hann(order: int) -> None:
    # sum (2l+1)/(4 pi) w_l P_l(t) for a point light; with width < 2 only w_1 is left, and
    # 1 - 3 w_1 >= -AUTO_TARGET (1 + 3 w_1) (the windowed peak, at t = 1) gives the largest
    # w_1, and cos(pi / h) = 2 w_1 - 1 the width; the warning's threshold is not reached
    target = windows.AUTO_TARGET
    assert target <= windows.NEGATIVE
    w1 = (1 + target) / (3 * (1 - target))
    width = math.pi / math.acos(2 * w1 - 1)
    choice = windows.choose_window("auto", _delta(order))
    assert choice.name == "hann"
    assert choice.width == pytest.approx(width, rel=1e-6)
    assert np.allclose(choice.factors, reference.window_factors("hann", order, choice.width), rtol=0, atol=1e-15)
    assert choice.describe() == f"hann of width {choice.width:.6g} bands"


def test_auto_widens_beyond_the_classic_hann_when_that_stays_positive() -> None:
    g = [(2 * l + 1) / (4 * math.pi) * s for l, s in enumerate([1.0, 0.3, 0.5])]  # negative unwindowed,
    # positive through Hann of width 3

    def negative(width: float) -> bool:  # below the target share of the windowed peak
        windowed = [g[l] * hann(l, width) for l in range(3)]
        top = max(abs(float(legendre.legval(t, windowed))) for t in (-1, 1))
        return lowest(windowed)[0] < -windows.AUTO_TARGET * top

    inside, outside = 3.0, 6.0
    assert not negative(inside) and negative(1e12)
    while not negative(outside):
        inside, outside = outside, 2 * outside
    for _ in range(60):
        middle = 0.5 * (inside + outside)
        inside, outside = (inside, middle) if negative(middle) else (middle, outside)
    values = np.stack([zonal([0.05], AXES[0], 3), zonal(g, AXES[1], 3), zonal([0.1], AXES[2], 3)], axis=1)
    choice = windows.choose_window("auto", values)
    assert (choice.name, choice.width) == ("hann", pytest.approx(inside, rel=1e-6))


def test_auto_keeps_what_needs_no_window() -> None:
    positive = np.stack([zonal([1.0, 0.3, 0.1], axis, 3) for axis in AXES], axis=1)
    negative_constant = -np.ones((1, 3))  # order 1: a constant has nothing to window
    for values in (positive, negative_constant):
        choice = windows.choose_window("auto", values)
        assert (choice.name, choice.width, choice.describe()) == ("none", None, "none (the exact projection)")
        assert np.array_equal(choice.factors, np.ones(math.isqrt(len(values))))


@pytest.mark.parametrize("name", ["hann", "lanczos", "sinc4"])
def test_a_window_is_exactly_zero_from_its_width_on(name: str) -> None:
    factors = windows.band_window(name, 5, 2.0)  # x = 0, 0.5, 1, 1.5, 2
    assert list(factors[2:]) == [0.0, 0.0, 0.0]
    assert factors[1] == pytest.approx(reference.window_factors(name, 5, 2.0)[1], rel=1e-15)
    choice = windows.choose_window(name, np.ones((25, 3)))
    assert (choice.name, choice.width) == (name, None)
    assert np.allclose(choice.factors, reference.window_factors(name, 5), rtol=1e-15)


def test_an_unknown_window_is_named_in_the_error() -> None:
    with pytest.raises(ValueError, match=r"^unknown window 'box'$"):
        windows.band_window("box", 3)
