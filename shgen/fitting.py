"""What the fitted representations (ambient cube, L1 with Geomerics' reconstruction, spherical
Gaussians) share: where they are fitted and the function they are fitted to.

Each is fitted to the function an SH sum stands for (the map's irradiance, E/pi or radiance,
band-scaled as `forms.prepare` makes it), sampled at equal-area directions: a least-squares fit
over them minimises the error integrated over the sphere. They are not the directions accuracy
is measured at (`sphere.check_normals(ACCURACY_NORMALS)`), so a measured error is not a fit's
own residual."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from shgen.basis import order_of
from shgen.projection import basis_matrix
from shgen.sphere import fibonacci_directions

FIT_DIRECTIONS = 4096
# The SH order a fitted form is fitted to when an image gives no --order: the Lambert kernel's
# factor for every band above it is below 0.5% of band 0's (A_10 / A_0 = 0.0046). What those
# bands carry still depends on the map: order 9 is 2.6% off the texels' irradiance at worst
# under a small sun (tradeoff shows it), far below what the fitted forms themselves err.
FITTED_ORDER = 9


@lru_cache(maxsize=1)
def fit_directions() -> np.ndarray:
    """The equal-area directions every fit is made over; read-only."""
    return fibonacci_directions(FIT_DIRECTIONS)


def sampled(values: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """sum_i values[i] Y_i(d) at (K, 3) directions for (L*L, channels) band-scaled values: (K,
    channels). Summed a term at a time in a fixed order (elementwise operations, no BLAS
    product whose summation order varies between CPUs' kernels), so a fit's input is the same
    on every machine. The fits themselves solve with LAPACK, whose last bits can differ
    between kernels: the same machine writes the same bytes, another CPU may move a fitted
    literal's last digit."""
    values = np.asarray(values, dtype=np.float64)
    basis = basis_matrix(order_of(len(values)), directions)
    total = np.zeros((len(directions), values.shape[1]))
    for index in range(len(values)):
        if np.any(values[index]):
            total += basis[:, index : index + 1] * values[index][None, :]
    return total


def least_squares(design: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """The (P, channels) weights minimising |design @ weights - targets| for a (K, P) design."""
    solution, *_ = np.linalg.lstsq(design, targets, rcond=None)
    return np.asarray(solution)


def residual_rms(design: np.ndarray, weights: np.ndarray, targets: np.ndarray) -> float:
    return float(np.sqrt(np.mean((design @ weights - targets) ** 2)))
