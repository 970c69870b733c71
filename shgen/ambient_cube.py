"""Valve's ambient cube (Source engine; McTaggart, "Half-Life 2 / Valve Source Shading", GDC
2004): six colours, one for each axis direction, blended by the squared components of the
normal,

    E(n) = x^2 C[+x or -x] + y^2 C[+y or -y] + z^2 C[+z or -z]   (the sign of each component
    choosing the face),

fitted here to the function it stands in for, not projected: the six colours with the least
error integrated over the sphere that are not negative (non-negative least squares, as
Probulator's ambient cube is: an unconstrained fit pulls a dark face below zero between bright
ones, and the function then returns negative light about that axis)."""

from __future__ import annotations

import itertools

import numpy as np

from shgen.fitting import least_squares

FACES = ("+x", "-x", "+y", "-y", "+z", "-z")


def face_weights(normals: np.ndarray) -> np.ndarray:
    """(K, 6): each face's weight at each normal, the square of the component on its side."""
    normals = np.asarray(normals, dtype=np.float64)
    weights = np.zeros((len(normals), 6))
    for axis in range(3):
        component = normals[:, axis]
        weights[:, 2 * axis] = np.where(component > 0.0, component * component, 0.0)
        weights[:, 2 * axis + 1] = np.where(component < 0.0, component * component, 0.0)
    return weights


def fit(samples: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """The (6, channels) non-negative face colours closest to `samples` at (K, 3) `directions`,
    in FACES order."""
    design = face_weights(directions)
    return np.stack([non_negative_least_squares(design, samples[:, c]) for c in range(samples.shape[1])], axis=1)


def non_negative_least_squares(design: np.ndarray, target: np.ndarray) -> np.ndarray:
    """min |design x - target| over x >= 0, exactly: the optimum is the plain least-squares fit on
    its own support, so with six unknowns every non-empty support is tried (63 small solves)."""
    columns = design.shape[1]
    best, best_cost = np.zeros(columns), float(target @ target)
    for size in range(1, columns + 1):
        for support in itertools.combinations(range(columns), size):
            chosen = list(support)
            solution = least_squares(design[:, chosen], target[:, None])[:, 0]
            if np.any(solution < 0.0):
                continue
            candidate = np.zeros(columns)
            candidate[chosen] = solution
            residual = design @ candidate - target
            cost = float(residual @ residual)
            if cost < best_cost:
                best, best_cost = candidate, cost
    return best


def evaluate(colours: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Valve's blend of the six colours at (K, 3) normals: (K, channels), in float64."""
    return face_weights(normals) @ np.asarray(colours, dtype=np.float64)
