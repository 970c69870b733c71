"""tradeoff --plot's picture of a fixed set of variants, pinned: its size (two columns of
7 x 4.5 inch panels at 110 dpi, one panel per cost target, the spare one hidden), and its
bytes, against tests/golden/values-plot.png (refreshed only by `pytest --update`): the same
variants give the same picture, with no time stamp in it."""

from __future__ import annotations

import struct
import warnings
from pathlib import Path

import pytest

from shgen.cost import TARGETS
from shgen.measure import Measured, mark_pareto, plot

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "values-plot.png"
NAMES = ("mali-g57", "adreno-630", "spirv")


def _variant(
    order: int, form: str, precision: str, scale: float, error: float, lights: int = 0, names: tuple = NAMES
) -> Measured:
    costs = {name: {metric: scale * (k + 1) for k, metric in enumerate(TARGETS[name].metrics)} for name in names}
    return Measured(order, form, precision, costs, error, error / 2, error / 10, None, lights=lights)


def _variants() -> list[Measured]:
    return mark_pareto(
        [
            _variant(1, "folded", "high", 0.5, 0.4),
            _variant(2, "folded", "medium", 1.0, 0.2),
            _variant(3, "folded", "high", 2.0, 0.05),
            _variant(3, "recurrence", "high", 3.0, 0.06),
            _variant(3, "zh3", "medium", 1.5, 0.08),
            _variant(9, "ambient-cube", "high", 1.2, 0.3),
            _variant(9, "sg", "high", 4.0, 0.04),
            _variant(3, "folded", "high", 2.5, 0.01, lights=1),
        ],
        NAMES,
    )


def test_the_plot_has_one_panel_per_target_in_two_columns(request: pytest.FixtureRequest) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # matplotlib says nothing on stderr while it draws
        picture = plot(_variants(), "a fixed set of variants")
    assert picture[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", picture[16:24])
    assert (width, height) == (2 * 7 * 110, 2 * round(4.5 * 110))
    if request.config.getoption("--update"):
        GOLDEN.write_bytes(picture)
    assert picture == GOLDEN.read_bytes(), "the plot drifted from tests/golden/values-plot.png (pytest --update)"
    assert plot(_variants(), "a fixed set of variants") == picture


def test_one_variant_and_none_draw_their_panels() -> None:
    """One variant: a panel for each of its targets; none: the SPIR-V panel alone, empty."""
    one = plot(_variants()[:1], "one")
    assert struct.unpack(">II", one[16:24]) == (2 * 7 * 110, 2 * round(4.5 * 110))
    none = plot([], "none")
    assert struct.unpack(">II", none[16:24]) == (7 * 110, round(4.5 * 110))


def _names_drawn(monkeypatch: pytest.MonkeyPatch, measured: list[Measured]) -> list[str]:
    """The labels plot() writes beside its points, on every panel."""
    from matplotlib.axes import Axes

    drawn: list[str] = []
    original = Axes.annotate

    def annotate(self: Axes, text: str, *args: object, **kwargs: object) -> object:
        drawn.append(text)
        return original(self, text, *args, **kwargs)

    monkeypatch.setattr(Axes, "annotate", annotate)
    plot(measured, "crowded")
    return drawn


def _many(count: int) -> list[Measured]:
    """Costs rising with k; every even k's error falls, every odd k's is 0.5 (off the front)."""
    return mark_pareto(
        [
            _variant(k % 9 + 1, "folded", "high", k + 1.0, 0.5 if k % 2 else 1.0 / (k + 2), names=NAMES[-1:])
            for k in range(count)
        ],
        NAMES[-1:],
    )


@pytest.mark.parametrize("count", [60, 61])
def test_a_crowded_plot_names_the_front_only(monkeypatch: pytest.MonkeyPatch, count: int) -> None:
    """Up to 60 variants every point is named; past 60 only the front's (one target's panel)."""
    measured = _many(count)
    drawn = _names_drawn(monkeypatch, measured)
    fronts = [[m for m in measured if name in m.front] for name in NAMES[-1:]]
    assert all(len(front) == (count + 1) // 2 for front in fronts)  # the even k
    if count <= 60:
        assert drawn == [str(m.order) for m in measured]
    else:
        assert drawn == [str(m.order) for front in fronts for m in front]


def test_the_users_matplotlib_settings_do_not_reach_the_picture() -> None:
    """A matplotlibrc of the user's (another format, widths, marker, colours, font) changes
    nothing: the plot is drawn in matplotlib's own style, the golden bytes."""
    import matplotlib
    from cycler import cycler

    hostile = {
        "savefig.format": "svg",
        "patch.linewidth": 3.0,
        "lines.linewidth": 4.0,
        "scatter.marker": "x",
        "axes.prop_cycle": cycler(color=["r", "g"]),
        "font.size": 20.0,
    }
    with matplotlib.rc_context(hostile):
        assert plot(_variants(), "a fixed set of variants") == GOLDEN.read_bytes()
