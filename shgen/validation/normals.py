"""The normals every check runs on: a Fibonacci sphere plus the axes and the cube diagonals."""

from __future__ import annotations

import itertools

import numpy as np

from shgen.projection import fibonacci_directions


def check_normals(count: int = 4096) -> np.ndarray:
    axes = np.concatenate([np.eye(3), -np.eye(3)])
    diagonals = np.array(list(itertools.product((-1.0, 1.0), repeat=3))) / np.sqrt(3.0)
    return np.concatenate([axes, diagonals, fibonacci_directions(count)])
