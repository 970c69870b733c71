"""Projection of environment maps onto the SH basis, and numpy evaluation of SH functions."""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from collections.abc import Iterator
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
from shgen.layouts import EnvironmentMap, Equirect, pixel_arrays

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
    chunk = basis_chunk(order)
    for start, basis in _basis_blocks(order, flat, chunk):
        out[start : start + chunk] = basis @ scaled
    return out.reshape(*shape, scaled.shape[1])


# Basis tables of the fixed direction sets (the check normals, the dense set), by order: every
# probe of a build evaluates on the same directions. Only read-only sets are remembered, each
# entry holding its directions so that identity can be checked, and only small tables.
_REMEMBERED: dict[tuple[int, int], tuple[np.ndarray, list[tuple[int, np.ndarray]]]] = {}
_REMEMBER_LIMIT = 1 << 22  # values per table (32 MiB)


def _basis_blocks(order: int, flat: np.ndarray, chunk: int) -> Iterator[tuple[int, np.ndarray]]:
    """(start, basis of the directions from start) per chunk, remembered for fixed sets."""
    fixed = not flat.flags.writeable and flat.base is not None and len(flat) * order * order <= _REMEMBER_LIMIT
    key = (order, id(flat.base) if fixed else 0)
    if fixed and key in _REMEMBERED and _REMEMBERED[key][0] is flat.base:
        yield from _REMEMBERED[key][1]
        return
    blocks = [(start, basis_matrix(order, flat[start : start + chunk])) for start in range(0, len(flat), chunk)]
    if fixed:
        for _, block in blocks:
            block.setflags(write=False)
        _REMEMBERED[key] = (flat.base, blocks)
    yield from blocks


def band_factors(order: int, quantity: str) -> np.ndarray:
    """(L*L,) the quantity's factor for each coefficient's band."""
    return np.array([quantity_band_factor(quantity, l) for l in range(order) for _ in range(2 * l + 1)])


def project(environment: EnvironmentMap, order: int) -> np.ndarray:
    """Radiance coefficients L_lm = sum over texels of L * Y_lm * dOmega: (L*L, 3) float64."""
    check_order(order)
    if isinstance(environment, Equirect):
        equirect = EquirectProjection(*environment.pixels.shape[:2], order)
        equirect.add_rows(0, environment.pixels)
        return equirect.result()
    cube = CubeProjection(environment.size, order)
    cube.add_band(0, list(enumerate(environment.faces)))
    return cube.result()


class CubeProjection:
    """Cube projection with the basis evaluated on the +Z face only, fed face rows in any order.

    Every face's direction at (a, b) is a signed permutation P_f of the +Z face's, so
    Y(d_f) = M_f Y(d_z) with M_f the fixed per-band matrix of P_f: each face only adds a
    matrix product with its texels, and the basis is computed on +Z rows.
    """

    def __init__(self, size: int, order: int) -> None:
        check_order(order)
        self.size, self.order = size, order
        self.per_face = np.zeros((6, order * order, 3))

    def add_band(self, top: int, faces: list[tuple[int, np.ndarray]]) -> None:
        """The same face rows (from `top`) of several faces: the basis is evaluated once."""
        rows = len(faces[0][1])
        directions = sphere.cube_face_row_directions(self.size, CANONICAL_FACE, top, top + rows).reshape(-1, 3)
        weights = sphere.cube_row_solid_angles(self.size, top, top + rows).reshape(-1)
        texels = [(face, pixels.reshape(-1, 3)) for face, pixels in faces]
        chunk = basis_chunk(self.order)
        for start in range(0, len(directions), chunk):
            block = slice(start, start + chunk)
            basis = basis_matrix(self.order, directions[block]).T
            for face, values in texels:
                self.per_face[face] += basis @ (values[block] * weights[block, None])

    def result(self) -> np.ndarray:
        total = np.zeros((self.order * self.order, 3))
        for face in range(6):
            total += face_transform_matrix(self.order, face) @ self.per_face[face]
        return total


def texel_irradiance(environment: EnvironmentMap, normals: np.ndarray) -> np.ndarray:
    """E(n) = sum over texels of L max(0, n . w) dOmega, straight from the texels: the ground
    truth every SH sum is measured against. (K, 3).

    Remembered for the process by the digest of the texels and the normals themselves (not by
    where they came from): one run asks for the same map's truth more than once (--lights auto
    chooses against it, then the trade-off measures against it), and each costs a product of
    every texel with every normal."""
    key = _content_key(environment, normals)
    if key in _TRUTHS:
        _TRUTHS.move_to_end(key)
        return _TRUTHS[key].copy()
    total = np.zeros((len(normals), 3))
    for directions, weights, radiance in sphere.texel_blocks(environment):
        total += point_irradiance(normals, directions, radiance.astype(np.float64) * weights[:, None])
    _TRUTHS[key] = total.copy()
    while len(_TRUTHS) > _TRUTHS_KEPT:
        _TRUTHS.popitem(last=False)
    return total


_TRUTHS: OrderedDict[bytes, np.ndarray] = OrderedDict()
_TRUTHS_KEPT = 8  # (K, 3) each: small beside the maps they stand for


def _content_key(environment: EnvironmentMap, normals: np.ndarray) -> bytes:
    """A digest of exactly what texel_irradiance computes from: the layout, each array's shape,
    type and bytes."""
    digest = hashlib.sha256(type(environment).__name__.encode())
    for array in [*pixel_arrays(environment), np.asarray(normals)]:
        contiguous = np.ascontiguousarray(array)
        digest.update(f"|{contiguous.dtype.str}{contiguous.shape}|".encode())
        if contiguous.size:  # an empty array's shape says it all (and has no bytes to view)
            digest.update(memoryview(contiguous).cast("B"))
    return digest.digest()


# point_irradiance's tiles: cosines of this many normals by this many sources, 1 MB in float64,
# stay in the cache between the product that makes them and the one that sums them: four times
# as fast as a 32 MB tile (the accuracy normals over a 512 x 1024 map: 0.7 s, not 2.8 s).
NORMALS_PER_TILE = 512
SOURCES_PER_TILE = 256


def point_irradiance(
    normals: np.ndarray, directions: np.ndarray, flux: np.ndarray, dtype: type = np.float64
) -> np.ndarray:
    """E(n) = sum of flux max(0, n . d) over point sources (texels, or blocks of them). (K, 3).

    `dtype` float32 (the preview's gathered blocks) computes each tile in float32 and sums the
    tiles in float64: its rounding 1e-7 of the peak on a 2048 x 1024 map, far below the
    gathering's own error."""
    total = np.zeros((len(normals), 3))
    normals, directions, flux = (np.asarray(a, dtype=dtype) for a in (normals, directions, flux))
    for first in range(0, len(normals), NORMALS_PER_TILE):
        block = normals[first : first + NORMALS_PER_TILE]
        sums = total[first : first + NORMALS_PER_TILE]
        for start in range(0, len(directions), SOURCES_PER_TILE):
            part = slice(start, start + SOURCES_PER_TILE)
            cosines = block @ directions[part].T
            np.maximum(cosines, 0.0, out=cosines)
            sums += cosines @ flux[part]
    return total


def orthogonality_defect(grid: sphere.Grid, order: int) -> float:
    """max |sum over texels of Y_i Y_j dOmega - delta_ij|: the grid's aliasing at this order."""
    gram = np.zeros((order * order, order * order))
    for directions, weights in grid.blocks():
        basis = basis_matrix(order, directions)
        gram += basis.T @ (basis * weights[:, None])
    return float(np.abs(gram - np.eye(order * order)).max())


def basis_chunk(order: int) -> int:
    """Texels per block of basis evaluation: the block's L*L arrays should stay in cache."""
    return int(np.clip(1 << (16 - 2 * int(np.log2(order + 1))), 1024, 16384))


class EquirectProjection:
    """Separable projection of an equirect map, fed rows in any order.

    In the frame P d = (x, z, y), whose polar axis is the map's +Y, every basis function is a
    function of the row (elevation) times a function of the column (azimuth). So each row is
    first reduced to its Fourier sums over the columns (one matrix product, as rows arrive),
    then the rows are combined with the Legendre factors, and the result is turned back into
    the CONVENTIONS basis by the fixed per-band matrix of the coordinate swap.
    """

    def __init__(self, height: int, width: int, order: int) -> None:
        check_order(order)
        self.height, self.width, self.order = height, width, order
        # Columns: cos(m phi) for m = 0..L-1, then sin(m phi) for m = 1..L-1.
        phi = sphere.equirect_azimuths(width)
        m = np.arange(order)
        self.trig = np.concatenate([np.cos(np.outer(phi, m)), np.sin(np.outer(phi, m[1:]))], axis=1)
        self.fourier = np.zeros((height, 3, self.trig.shape[1]))

    def add_rows(self, top: int, pixels: np.ndarray) -> None:
        rows_per_chunk = max(1, CHUNK_TEXELS // self.width)
        for start in range(0, len(pixels), rows_per_chunk):
            chunk = pixels[start : start + rows_per_chunk].astype(np.float64)
            self.fourier[top + start : top + start + len(chunk)] = np.swapaxes(chunk, 1, 2) @ self.trig

    def result(self) -> np.ndarray:
        order, fourier = self.order, self.fourier
        sin_b, cos_b = sphere.equirect_rows(self.height)
        row_weights = sphere.equirect_row_solid_angles(self.height, self.width)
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
        return orthogonal_transform_matrix(order, _SWAP_Y_Z) @ swapped  # Y(d) = M Y(P d), P = P^-1


CANONICAL_FACE = 4  # +Z


def face_linear_map(face: int) -> np.ndarray:
    """F with face_vector(face, a, b) = F @ (a, b, 1)."""
    a = np.array([0.0, 1.0, 0.0])
    b = np.array([0.0, 0.0, 1.0])
    v = sphere.face_vector(face, a, b)  # at (a, b) = (0, 0), (1, 0), (0, 1)
    return np.stack([v[1] - v[0], v[2] - v[0], v[0]], axis=1)


def face_transform_matrix(order: int, face: int) -> np.ndarray:
    """M_f with Y(d_f) = M_f Y(d_z), d_f and d_z the directions of texel (a, b) on face f and +Z."""
    permutation = face_linear_map(face) @ np.linalg.inv(face_linear_map(CANONICAL_FACE))
    return orthogonal_transform_matrix(order, tuple(tuple(float(v) for v in row) for row in permutation))


@lru_cache(maxsize=64)
def orthogonal_transform_matrix(order: int, transform: tuple[tuple[float, ...], ...]) -> np.ndarray:
    """M with Y(P e) = M Y(e) for an orthogonal 3x3 P: block diagonal, one block per band.

    Each block is fitted by least squares on a small Fibonacci set of directions; the fit is
    exact to rounding because both sides span the same space of degree-l harmonics.
    """
    p = np.array(transform)
    matrix = np.zeros((order * order, order * order))
    # Low bands are fitted each on its own small set; the high ones share one evaluation of the
    # basis on a set large enough for the highest band (evaluating all lower bands again for
    # every band would cost order^4).
    shared = sphere.fibonacci_directions(4 * (2 * order - 1) + 8)
    plain_all = moved_all = None
    if order > _OWN_SET_BANDS:
        plain_all, moved_all = basis_matrix(order, shared), basis_matrix(order, shared @ p.T)
    for l in range(order):
        band = slice(l * l, (l + 1) * (l + 1))
        if l < _OWN_SET_BANDS:
            e = sphere.fibonacci_directions(4 * (2 * l + 1) + 8)
            plain, moved = basis_matrix(l + 1, e)[:, band], basis_matrix(l + 1, e @ p.T)[:, band]
        else:
            assert plain_all is not None and moved_all is not None
            plain, moved = plain_all[:, band], moved_all[:, band]
        solution, *_ = np.linalg.lstsq(plain, moved, rcond=None)
        matrix[band, band] = solution.T
    matrix[np.abs(matrix) < 1e-13] = 0.0
    matrix.setflags(write=False)
    return matrix


_OWN_SET_BANDS = 24
_SWAP_Y_Z = ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0))
