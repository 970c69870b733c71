"""What the fitted representations (ambient cube, L1 with Geomerics' reconstruction, spherical
Gaussians) share: where they are fitted and the function they are fitted to.

Each is fitted to the function an SH sum stands for (the map's irradiance, E/pi or radiance,
band-scaled as `forms.prepare` makes it), sampled at the directions of a fit grid (`FIT_GRIDS`),
each alike. Over equal-area directions (the default) a least-squares fit minimises the error
integrated over the sphere; over a latitude-longitude image's pixel centres it minimises the
error every pixel of such an image shows alike (Probulator's figure), which weighs the poles
1/cos(latitude) more. They are not the directions accuracy is measured at
(`sphere.check_normals(ACCURACY_NORMALS)`), so a measured error is not a fit's own residual."""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np

from shgen.basis import order_of
from shgen.frames import directions_in_frame
from shgen.projection import basis_matrix
from shgen.sphere import Grid, fibonacci_directions

FIT_DIRECTIONS = 4096


class FitGrid(NamedTuple):
    """Where a fit can be made (--fit-over): the equal-area spiral, or a map's texel centres."""

    words: str  # for the banner
    texels: Grid | None = None  # None: the spiral of FIT_DIRECTIONS
    # Whether its directions depend on where the world's up is. A latitude-longitude grid has
    # its pole there; the spiral is nearly uniform, and a cube grid maps onto itself under the
    # signed axis permutations every frame is (frames.FRAMES), so a fit over either is the same
    # in every frame.
    has_pole: bool = False


# Probulator's output image, whose pixels are its probes' texels; and a cube map's faces.
_LATLONG = Grid(height=128, width=256)
_CUBE = Grid(size=48)
FIT_GRIDS = {
    "sphere": FitGrid(f"{FIT_DIRECTIONS} equal-area directions"),
    "latlong": FitGrid(
        f"the {_LATLONG.texels} pixel centres of a {_LATLONG.width} x {_LATLONG.height} latitude-longitude image,"
        " each alike",
        _LATLONG,
        has_pole=True,
    ),
    "cube": FitGrid(
        f"the {_CUBE.texels} texel centres of six {_CUBE.size} x {_CUBE.size} cube faces, each alike", _CUBE
    ),
}
DEFAULT_FIT_GRID = "sphere"
# The SH order a fitted form is fitted to when an image gives no --order: the Lambert kernel's
# factor for every band above it is below 0.5% of band 0's (A_10 / A_0 = 0.0046). What those
# bands carry still depends on the map: order 9 is 2.6% off the texels' irradiance at worst
# under a small sun (tradeoff shows it), far below what the fitted forms themselves err.
FITTED_ORDER = 9


@lru_cache(maxsize=16)
def fit_directions(grid: str = DEFAULT_FIT_GRID, frame: str = "gl") -> np.ndarray:
    """The (K, 3) directions a fit over `grid` is made at, as normals of `frame` (a latitude-
    longitude grid's pole is the up of shgen's world, +Y, after any --rotate); read-only."""
    texels = FIT_GRIDS[grid].texels
    if texels is None:
        return fibonacci_directions(FIT_DIRECTIONS)
    directions = np.concatenate([block for block, _ in texels.blocks()])
    directions = np.ascontiguousarray(directions_in_frame(directions, frame))
    directions.setflags(write=False)
    return directions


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
