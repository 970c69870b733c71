"""shgen.cmgen_window.sloan_minimum against P.-P. Sloan's bound ("Deringing Spherical Harmonics",
SIGGRAPH Asia 2017) written out here from the basis, in float64.

For a channel turned so that its band-1 part points along +z, at z = cos(theta) the m = 0 terms
are A0 f0 + A2 f2 z + A6 f6 (3 z^2 - 1), the m = +-2 terms are at least -A8 (1 - z^2) |f4, f8|
and the m = +-1 terms at least -A4 |z| sqrt(1 - z^2) |f5, f7|. The bound cmgen takes is the
quadratic q(z) = a z^2 + b z + c of the first two and the last as d z sqrt(1 - z^2):

- first, min over [-1, 1] of q, less d / 2 (the largest |z| sqrt(1 - z^2)); if that is not
  negative it is the answer;
- else Newton's method for g'(z) = 0, g = q + d z sqrt(1 - z^2), from z = -sqrt(1/2), until a
  step is below 1e-5 or z leaves [-1, 1] (then the smaller of g(1) and g(-1)).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from shgen.cmgen_window import sloan_minimum

ROOT_PI = math.sqrt(math.pi)
A0, A2, A4 = 1 / (2 * ROOT_PI), math.sqrt(3) / (2 * ROOT_PI), math.sqrt(15) / (2 * ROOT_PI)
A6, A8 = math.sqrt(5) / (4 * ROOT_PI), math.sqrt(15) / (4 * ROOT_PI)
GRID = np.linspace(-1.0, 1.0, 400001)


def _terms(f: np.ndarray) -> tuple[float, float, float, float]:
    m2 = A8 * math.hypot(f[4], f[8])
    return 3 * A6 * f[6] + m2, A2 * f[2], A0 * f[0] - A6 * f[6] - m2, A4 * math.hypot(f[5], f[7])


def _first_estimate(f: np.ndarray) -> float:
    a, b, c, d = _terms(f)
    return float((a * GRID * GRID + b * GRID + c).min()) - 0.5 * d


def _newton(f: np.ndarray) -> float:
    a, b, c, d = _terms(f)

    def g(z: float) -> float:
        return a * z * z + b * z + c + d * z * math.sqrt(1 - z * z)

    z, value = -math.sqrt(0.5), 0.0
    for _ in range(64):
        root = math.sqrt(1 - z * z)
        slope = 2 * a * z + b + d * (root - z * z / root)
        curvature = 2 * a + d * (-z / root - (2 * z * root + z**3 / root) / (root * root))
        # a flat g: the step is infinite (z leaves the interval), or 0 / 0
        step = slope / curvature if curvature else (math.nan if slope == 0 else math.copysign(math.inf, slope))
        value = g(z)
        z -= step
        if not (abs(z) <= 1 and abs(step) > 1e-5):
            break
    return min(g(1.0), g(-1.0)) if abs(z) > 1 else value


def _aligned_channels(seed: int, count: int, brightness: float) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    channels = []
    for _ in range(count):
        f = rng.normal(size=9)
        f[1] = f[3] = 0.0  # band 1 along +z
        f[0] = brightness * abs(f[0]) + brightness
        channels.append(f.astype(np.float32).astype(np.float64))  # what cmgen holds
    return channels


def test_a_channel_far_from_negative_is_decided_by_the_first_estimate() -> None:
    decided = 0
    for f in _aligned_channels(3, 300, 4.0):
        expected = _first_estimate(f)
        if expected >= 0:
            decided += 1
            assert float(sloan_minimum(f)) == pytest.approx(expected, rel=1e-5, abs=1e-5), f
    assert decided > 150


@pytest.mark.parametrize("vertex", [-1.5, -0.999, -0.4, 0.3, 0.999, 1.5])
def test_the_quadratics_minimum_is_its_vertex_only_inside_the_interval(vertex: float) -> None:
    # a > 0 with the vertex -b / 2a at `vertex`: outside [-1, 1] the minimum is an end's value
    f = np.zeros(9)
    f[0], f[6] = 6.0, 0.5
    a = 3 * A6 * f[6]
    f[2] = -2 * a * vertex / A2
    f[5] = 0.2
    expected = _first_estimate(f)
    assert expected >= 0
    assert float(sloan_minimum(f)) == pytest.approx(expected, rel=1e-6, abs=1e-6)
    f[6] = -0.5  # a < 0: the vertex is a maximum, the minimum an end's value
    f[2] = 0.3
    assert float(sloan_minimum(f)) == pytest.approx(_first_estimate(f), rel=1e-6, abs=1e-6)


def test_a_channel_near_negative_takes_newtons_stationary_value() -> None:
    searched = 0
    for f in _aligned_channels(5, 400, 0.5):
        if _first_estimate(f) < 0:
            searched += 1
            expected = _newton(f)
            assert float(sloan_minimum(f)) == pytest.approx(expected, rel=1e-4, abs=1e-4), f
    assert searched > 300


@pytest.mark.parametrize(
    "terms",
    [
        {2: 1.0, 5: 3.0},  # a = 0, b != 0: -b / 0
        {5: 3.0},  # a = 0 and b = 0: 0 / 0
        {2: 1.0, 6: 1e-30, 5: 3.0},  # a tiny: the vertex's square overflows float32
        {2: 1.0, 6: 6e-40, 5: 3.0},  # a subnormal: the vertex -b / 2a itself overflows
        {2: 1.0},  # a = 0 and d = 0: Newton's step divides by zero
        {0: -0.1},  # only a negative constant: Newton's step is 0 / 0
        {2: 1.0, 5: 5e-41},  # d subnormal: Newton's step overflows
    ],
)
def test_degenerate_quadratics_raise_no_floating_point_warning(terms: dict[int, float]) -> None:
    f = np.zeros(9)
    f[0] = 0.1
    for index, value in terms.items():
        f[index] = value
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = float(sloan_minimum(f))
    assert math.isfinite(result) and result == pytest.approx(_newton(f), rel=1e-4, abs=1e-4)


def test_a_channel_is_rounded_to_float32_first_as_cmgen_holds_it() -> None:
    rng = np.random.default_rng(11)
    for _ in range(200):
        f = rng.normal(size=9)
        f[1] = f[3] = 0.0
        assert sloan_minimum(f) == sloan_minimum(f.astype(np.float32))
