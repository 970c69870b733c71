"""shgen.frames' rotations against Rodrigues' formula written out here, and the texel-by-texel
projection of a turned map against the reference's own basis at the turned directions, on a
map larger than one block of the projection."""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference

from shgen.frames import Rotation, project_turned
from shgen.layouts import Equirect

AXES = {"yaw": np.array([0.0, 1.0, 0.0]), "pitch": np.array([1.0, 0.0, 0.0]), "roll": np.array([0.0, 0.0, 1.0])}


def _rodrigues(axis: np.ndarray, degrees: float, exact_quarters: bool = False) -> np.ndarray:
    """The right-hand rotation about a unit axis: I cos + sin [a]x + (1 - cos) a a^T."""
    cosine, sine = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    if exact_quarters:
        cosine, sine = float(round(cosine)), float(round(sine))
    cross = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) * cosine + sine * cross + (1.0 - cosine) * np.outer(axis, axis)


def _rotation(name: str, degrees: float) -> Rotation:
    return Rotation(**{key: (degrees if key == name else 0.0) for key in AXES})


@pytest.mark.parametrize("name", AXES)
def test_quarter_turns_about_each_axis_are_exact(name: str) -> None:
    for quarters in range(-4, 9):
        matrix = _rotation(name, 90.0 * quarters).matrix
        assert np.array_equal(matrix, _rodrigues(AXES[name], 90.0 * quarters, exact_quarters=True)), quarters


@pytest.mark.parametrize("name", AXES)
def test_other_angles_are_rodrigues_to_rounding(name: str) -> None:
    for degrees in (-170.0, -30.0, 12.5, 45.0, 100.0, 359.0):
        np.testing.assert_allclose(_rotation(name, degrees).matrix, _rodrigues(AXES[name], degrees), rtol=0, atol=1e-15)
    # roll, then pitch, then yaw
    turn = Rotation(35.0, -20.0, 50.5)
    composed = _rodrigues(AXES["yaw"], 35.0) @ _rodrigues(AXES["pitch"], -20.0) @ _rodrigues(AXES["roll"], 50.5)
    np.testing.assert_allclose(turn.matrix, composed, rtol=0, atol=1e-15)


def test_a_turned_projection_of_a_map_of_many_blocks_is_the_reference_at_turned_directions() -> None:
    height, width, order = 128, 256, 5  # 32768 texels: two blocks and more
    rng = np.random.default_rng(11)
    pixels = rng.uniform(0.0, 1.0, (height, width, 3)).astype(np.float32)
    turn = Rotation(35.0, -20.0, 50.5)
    directions = reference.equirect_directions(height, width).reshape(-1, 3) @ turn.matrix.T
    weights = reference.equirect_solid_angles(height, width).reshape(-1, 1)
    expected = reference.real_sh(order, directions).T @ (pixels.reshape(-1, 3).astype(np.float64) * weights)
    found = project_turned(Equirect(pixels), order, turn)
    np.testing.assert_allclose(found, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
