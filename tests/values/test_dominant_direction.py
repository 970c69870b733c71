"""The colour of a grey map: the top right singular vector, in arithmetic that gives the same
bits on every machine, against LAPACK's SVD and against exact rank-1 matrices."""

from __future__ import annotations

import numpy as np
import pytest

from shgen.forms.prepare import dominant_direction


@pytest.mark.parametrize("seed", range(5))
def test_it_is_the_top_singular_vector(seed: int) -> None:
    rng = np.random.default_rng(seed)
    matrix = rng.normal(size=(25, 3)) * [3.0, 1.0, 0.2]
    _, _, vt = np.linalg.svd(matrix)
    expected = vt[0] / vt[0][np.argmax(np.abs(vt[0]))]
    got = dominant_direction(matrix.tolist())
    assert max(got, key=abs) == 1.0
    assert np.allclose(got, expected, rtol=0, atol=1e-12)


def test_a_rank_one_matrix_gives_its_colour_exactly() -> None:
    grey = [2.0, -1.25, 0.75, 3.5, -0.125]
    rows = [[g, 0.5 * g, 0.25 * g] for g in grey]
    assert dominant_direction(rows) == [1.0, 0.5, 0.25]
    assert dominant_direction([[0.25 * g, -g, 0.5 * g] for g in grey]) == [-0.25, 1.0, -0.5]
