"""Projection of environment maps onto the SH basis, and numpy evaluation of SH functions."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from shgen import sphere
from shgen.basis import (
    SQRT2,
    check_order,
    flat_index,
    legendre_q,
    order_of,
    real_sh,
)
from shgen.kernels import quantity_band_factor
from shgen.layouts import CubeMap, EnvironmentMap, Equirect

# Texels per chunk: bounds the basis table at CHUNK x L*L doubles.
CHUNK_TEXELS = 1 << 16


def basis_matrix(order: int, directions: np.ndarray) -> np.ndarray:
    """(K, L*L) basis values at K unit directions."""
    d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    return np.stack(real_sh(order, x, y, z, np.ones_like(x)), axis=-1)


def evaluate(coefficients: np.ndarray, directions: np.ndarray, quantity: str = "sky") -> np.ndarray:
    """sum_lm f_l c_lm Y_lm(d) at each direction, f_l the quantity's band factor: (..., 3)."""
    order = order_of(len(coefficients))
    shape = np.shape(directions)[:-1]
    scaled = np.asarray(coefficients, dtype=np.float64) * band_factors(order, quantity)[:, None]
    out = np.empty((int(np.prod(shape, dtype=np.int64)), scaled.shape[1]))
    flat = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    for start in range(0, len(flat), CHUNK_TEXELS):
        out[start : start + CHUNK_TEXELS] = basis_matrix(order, flat[start : start + CHUNK_TEXELS]) @ scaled
    return out.reshape(*shape, scaled.shape[1])


def band_factors(order: int, quantity: str) -> np.ndarray:
    """(L*L,) the quantity's factor for each coefficient's band."""
    return np.array([quantity_band_factor(quantity, l) for l in range(order) for _ in range(2 * l + 1)])


def project(environment: EnvironmentMap, order: int) -> np.ndarray:
    """Radiance coefficients L_lm = sum over texels of L * Y_lm * dOmega: (L*L, 3) float64."""
    check_order(order)
    if isinstance(environment, Equirect):
        return project_equirect(environment.pixels, order)
    return project_cube(environment, order)


def project_cube(cube: CubeMap, order: int) -> np.ndarray:
    size = cube.size
    weights = sphere.cube_texel_solid_angles(size)
    rows_per_chunk = max(1, CHUNK_TEXELS // size)
    total = np.zeros((order * order, 3))
    for face_index, face in enumerate(cube.faces):
        directions = sphere.cube_face_directions(size, face_index)
        for top in range(0, size, rows_per_chunk):
            rows = slice(top, top + rows_per_chunk)
            weighted = face[rows].reshape(-1, 3) * weights[rows].reshape(-1, 1)
            total += basis_matrix(order, directions[rows]).T @ weighted
    return total


def project_equirect(pixels: np.ndarray, order: int) -> np.ndarray:
    """Separable projection of an equirect map.

    In the frame P d = (x, z, y), whose polar axis is the map's +Y, every basis function is a
    function of the row (elevation) times a function of the column (azimuth). So each row is
    first reduced to its Fourier sums over the columns (one matrix product), then the rows are
    combined with the Legendre factors, and the result is turned back into the CONVENTIONS
    basis by the fixed per-band matrix of the coordinate swap.
    """
    height, width = pixels.shape[:2]
    sin_b, cos_b = sphere.equirect_rows(height)
    row_weights = sphere.equirect_row_solid_angles(height, width)
    phi = sphere.equirect_azimuths(width)

    # Columns: cos(m phi) for m = 0..L-1, then sin(m phi) for m = 1..L-1.
    m = np.arange(order)
    trig = np.concatenate([np.cos(np.outer(phi, m)), np.sin(np.outer(phi, m[1:]))], axis=1)
    rows_per_chunk = max(1, CHUNK_TEXELS // width)
    fourier = np.empty((height, 3, trig.shape[1]))
    for top in range(0, height, rows_per_chunk):
        chunk = pixels[top : top + rows_per_chunk].astype(np.float64)
        fourier[top : top + rows_per_chunk] = np.swapaxes(chunk, 1, 2) @ trig

    q = legendre_q(order, sin_b, np.ones_like(sin_b))
    cos_power = np.ones_like(cos_b)
    swapped = np.zeros((order * order, 3))
    for mm in range(order):
        polar_weight = cos_power * row_weights
        for l in range(mm, order):
            profile = q[l, mm] * polar_weight
            if mm == 0:
                swapped[flat_index(l, 0)] = profile @ fourier[:, :, 0]
            else:
                swapped[flat_index(l, mm)] = SQRT2 * (profile @ fourier[:, :, mm])
                swapped[flat_index(l, -mm)] = SQRT2 * (profile @ fourier[:, :, order - 1 + mm])
        cos_power = cos_power * cos_b
    return swap_frame_matrix(order) @ swapped


@lru_cache(maxsize=32)
def swap_frame_matrix(order: int) -> np.ndarray:
    """M with Y(d) = M Y(P d), P swapping y and z: block diagonal, one orthogonal block per band.

    Each block is fitted by least squares on a small Fibonacci set of directions; the fit is
    exact to rounding because both sides span the same space of degree-l harmonics.
    """
    matrix = np.zeros((order * order, order * order))
    for l in range(order):
        d = fibonacci_directions(4 * (2 * l + 1) + 8)
        band = slice(l * l, (l + 1) * (l + 1))
        plain = basis_matrix(l + 1, d)[:, band]
        swapped = basis_matrix(l + 1, d[:, [0, 2, 1]])[:, band]
        solution, *_ = np.linalg.lstsq(swapped, plain, rcond=None)
        matrix[band, band] = solution.T
    matrix[np.abs(matrix) < 1e-13] = 0.0
    matrix.setflags(write=False)
    return matrix


def fibonacci_directions(count: int) -> np.ndarray:
    """Nearly uniform unit directions on the sphere (the golden-angle spiral)."""
    k = np.arange(count) + 0.5
    z = 1.0 - 2.0 * k / count
    azimuth = np.pi * (1.0 + np.sqrt(5.0)) * k
    s = np.sqrt((1.0 - z) * (1.0 + z))
    return np.stack([s * np.cos(azimuth), s * np.sin(azimuth), z], axis=-1)
