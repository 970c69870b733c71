"""Layout arithmetic at the shapes that sit one texel off a fit, called at the function level
(the command-line refusals are in tests/test_edges.py)."""

from __future__ import annotations

import numpy as np
import pytest

from shgen.errors import ShgenError
from shgen.layouts import FaceCell, assemble_faces, face_rows, face_size, plan_single_image


@pytest.mark.parametrize(
    ("layout", "width", "height"),
    # the width is one texel off while width // columns still equals height // rows
    [("hcross", 401, 300), ("vcross", 301, 400), ("hstrip", 601, 100), ("vstrip", 101, 600)],
)
def test_a_width_one_texel_off_is_refused_even_when_the_face_sizes_agree(layout: str, width: int, height: int) -> None:
    with pytest.raises(ShgenError, match=f"a {width}x{height} image does not fit the {layout} layout"):
        plan_single_image(height, width, layout)


def test_face_size_refusals_word_for_word() -> None:
    names = [f"f{k}" for k in range(6)]
    with pytest.raises(ShgenError) as five:
        face_size([(8, 8)] * 5, names[:5])
    assert str(five.value) == "a cube map needs six face images (+X -X +Y -Y +Z -Z), got 5"
    with pytest.raises(ShgenError) as empty:
        face_size([(0, 0)] * 6, names)
    assert str(empty.value) == "a cube face has no texels (0x0)"
    assert face_size([(3, 3)] * 6, names) == 3


def test_assembled_faces_are_checked_for_squareness() -> None:
    faces = [np.zeros((8, 8, 3), np.float32)] * 5 + [np.zeros((9, 8, 3), np.float32)]
    with pytest.raises(ShgenError, match="f5: a cube face must be square, this one is 8x9"):
        assemble_faces(faces, [f"f{k}" for k in range(6)])


def test_a_strip_that_ends_where_a_cell_begins_misses_it() -> None:
    rows = np.arange(4 * 8 * 3, dtype=np.float32).reshape(4, 8, 3)
    assert face_rows(FaceCell(0, top=4, left=0), 4, 0, rows) is None
    assert face_rows(FaceCell(0, top=0, left=0), 4, 4, rows) is None
    first, block = face_rows(FaceCell(0, top=2, left=4), 4, 0, rows)
    assert first == 0 and np.array_equal(block, rows[2:4, 4:8])
