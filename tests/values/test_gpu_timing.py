"""GPU timing (measure.time_per_normal, gl.median_draw_time): the arithmetic and the order of
the draws checked against stand-ins whose times are given here, and one real draw on llvmpipe.
tradeoff times variants only on a hardware GPU, so the suite would not reach them otherwise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shgen import measure
from shgen.expr import Const, Construct, Function, Input
from shgen.languages import LANGUAGES
from shgen.toolchain import gl

IDENTITY = Function((), Construct((Input(0), Input(1), Input(2))))


class _Query:
    def __init__(self, events: list[str], elapsed: float) -> None:
        self.events, self.elapsed = events, elapsed

    def __enter__(self) -> _Query:
        self.events.append("begin")
        return self

    def __exit__(self, *_: object) -> None:
        self.events.append("end")


class _Context:
    def __init__(self, events: list[str], times: list[float]) -> None:
        self.events, self.times = events, list(times)

    def query(self, time: bool = False) -> _Query:
        assert time is True
        return _Query(self.events, self.times.pop(0))

    def finish(self) -> None:
        self.events.append("finish")


def _stand_in(times: list[float], made: list[tuple[object, ...]], events: list[str]) -> type:
    class Pass:
        def __init__(self, source: str, normals: np.ndarray, width: int, uploads: list[object]) -> None:
            made.append((source, normals, width, uploads))
            self.ctx = _Context(events, times)

        def __enter__(self) -> Pass:
            events.append("open")
            return self

        def __exit__(self, *_: object) -> None:
            events.append("close")

        def draw(self) -> None:
            events.append("draw")

    return Pass


@pytest.mark.parametrize(
    ("times", "median"), [([30.0, 10.0, 20.0, 50.0, 40.0], 30.0), ([40.0, 10.0, 20.0, 35.0], 27.5)]
)
def test_the_median_of_the_timed_draws_after_one_untimed(
    times: list[float], median: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    made: list[tuple[object, ...]] = []
    events: list[str] = []
    monkeypatch.setattr(gl, "FragmentPass", _stand_in(times, made, events))
    normals = np.zeros((7, 3), np.float32)
    constants = np.ones((2, 4), np.float32)
    result = gl.median_draw_time("source", normals, constants, len(times))
    assert type(result) is float and result == median
    assert len(made) == 1 and made[0][0] == "source" and made[0][1] is normals
    assert made[0][2] == 1024 and made[0][3] == [("", constants)]
    assert events == ["open", "draw", *["begin", "draw", "end", "finish"] * len(times), "close"]


def test_a_real_draw_on_llvmpipe_takes_some_time() -> None:
    normals = np.random.default_rng(1).normal(size=(4096, 3)).astype(np.float32)
    elapsed = gl.median_draw_time(LANGUAGES["glsl"].standalone_harness(IDENTITY)("330"), normals, None, 3)
    assert math.isfinite(elapsed) and elapsed > 0


def _recorded(timed: float, empty: float, function: Function, monkeypatch: pytest.MonkeyPatch) -> tuple[float, list]:
    calls: list[tuple[str, np.ndarray, np.ndarray | None, int]] = []

    def median_draw_time(source: str, normals: np.ndarray, constants: np.ndarray | None, repeats: int) -> float:
        calls.append((source, normals, constants, repeats))
        return timed if len(calls) == 1 else empty

    monkeypatch.setattr(gl, "median_draw_time", median_draw_time)
    return measure.time_per_normal(function, repeats=7), calls


def test_time_per_normal_is_the_function_less_an_identity_over_a_million_normals(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    function = Function((), Construct((Input(1), Const((2.0,)), Input(2))), uniforms=((1.0, 2.0, 3.0, 4.0),))
    result, calls = _recorded(5.0e6, 1.0e6, function, monkeypatch)
    assert result == pytest.approx(4.0e6 / 2**20, rel=1e-15)
    (source, normals, constants, repeats), (empty_source, empty_normals, empty_constants, empty_repeats) = calls
    glsl = LANGUAGES["glsl"]
    assert source == glsl.standalone_harness(function)("330") and source.startswith("#version 330\n")
    assert empty_source == glsl.standalone_harness(IDENTITY)("330")
    assert normals.shape == (2**20, 3) and normals.dtype == np.float32 and empty_normals is normals
    np.testing.assert_allclose(np.linalg.norm(normals.astype(np.float64), axis=1), 1.0, atol=1e-6)
    assert abs(normals.mean(axis=0)).max() < 5e-3  # spread over the sphere, not one direction
    np.testing.assert_array_equal(constants, [[1.0, 2.0, 3.0, 4.0]])
    assert empty_constants is None and repeats == empty_repeats == 7


def test_a_function_timed_below_the_identity_costs_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    result, calls = _recorded(1.0e6, 3.0e6, IDENTITY, monkeypatch)
    assert result == 0.0 and calls[0][2] is None


def test_time_per_normal_repeats_twenty_times_over_the_same_normals(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[tuple[np.ndarray, int]] = []

    def median_draw_time(source: str, normals: np.ndarray, constants: object, repeats: int) -> float:
        calls.append((normals, repeats))
        return 1.0

    monkeypatch.setattr(gl, "median_draw_time", median_draw_time)
    measure.time_per_normal(IDENTITY)
    measure.time_per_normal(IDENTITY)
    assert [repeats for _, repeats in calls] == [20] * 4
    np.testing.assert_array_equal(calls[0][0], calls[2][0])  # a fixed set: runs are comparable
