"""A Radiance file's resolution line, read in process: each of the eight orders of its
scanlines (resolu.h: the first axis is the scanline's, its sign the order of the scanlines)
gives the map the standard line -Y H +X W gives, stored in that order."""

from __future__ import annotations

import numpy as np
import pytest
from test_security import _coefficients, _radiance, _sky

# How the displayed map's pixels are stored under each line (H rows of W, displayed).
LINES = {
    "-Y 16 +X 32": lambda a: a,
    "-Y 16 -X 32": lambda a: a[:, ::-1],
    "+Y 16 +X 32": lambda a: a[::-1],
    "+Y 16 -X 32": lambda a: a[::-1, ::-1],
    "+X 32 -Y 16": lambda a: a.swapaxes(0, 1),  # each scanline a column, left to right, top down
    "+X 32 +Y 16": lambda a: a.swapaxes(0, 1)[:, ::-1],  # columns left to right, each bottom up
    "-X 32 -Y 16": lambda a: a[:, ::-1].swapaxes(0, 1),  # columns right to left, each top down
    "-X 32 +Y 16": lambda a: a[::-1, ::-1].swapaxes(0, 1),  # columns right to left, bottom up
}


@pytest.mark.parametrize("line", LINES)
def test_every_resolution_line_is_read_as_it_orders_the_scanlines(tmp_path, line: str) -> None:
    sky = _sky(16, 32)
    standard = _coefficients(_radiance(tmp_path / "standard.hdr", "-Y 16 +X 32", sky))
    other = _coefficients(_radiance(tmp_path / "other.hdr", line, LINES[line](sky)))
    assert standard[1, 0] > 0.1 and np.abs(other - standard).max() < 1e-12
