"""The grid's aliasing that the coarse-grid warning reports, against the reference's own texel
directions, solid angles and basis: max |sum over texels Y_i Y_j dOmega - delta_ij|."""

from __future__ import annotations

import numpy as np
import pytest
import reference

from shgen import sphere
from shgen.projection import orthogonality_defect


def _defect(directions: np.ndarray, weights: np.ndarray, order: int) -> float:
    basis = reference.real_sh(order, directions)
    return float(np.abs(basis.T @ (basis * weights[:, None]) - np.eye(order * order)).max())


@pytest.mark.parametrize(("size", "order"), [(2, 3), (4, 5), (8, 4)])
def test_cube_defect_sums_all_six_faces(size: int, order: int) -> None:
    directions = np.concatenate([reference.face_directions(size, face).reshape(-1, 3) for face in range(6)])
    weights = np.tile(reference.face_solid_angles(size).reshape(-1), 6)
    expected = _defect(directions, weights, order)
    assert orthogonality_defect(sphere.Grid(size=size), order) == pytest.approx(expected, rel=1e-9, abs=1e-13)


@pytest.mark.parametrize(("height", "order"), [(4, 3), (16, 6)])
def test_equirect_defect(height: int, order: int) -> None:
    directions = reference.equirect_directions(height, 2 * height).reshape(-1, 3)
    weights = reference.equirect_solid_angles(height, 2 * height).reshape(-1)
    expected = _defect(directions, weights, order)
    found = orthogonality_defect(sphere.Grid(height=height, width=2 * height), order)
    assert found == pytest.approx(expected, rel=1e-9, abs=1e-13)
