"""Sampling the sphere, in float64, per docs/conventions.md: texel directions and exact texel
solid angles of every layout, and the nearly uniform normals every check runs on."""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from shgen.layouts import EnvironmentMap, Equirect, pixel_arrays


def equirect_rows(height: int) -> tuple[np.ndarray, np.ndarray]:
    """(sin, cos) of each row's centre elevation, top row (looking at +Y) first."""
    elevation = np.pi * (0.5 - (np.arange(height) + 0.5) / height)
    return np.sin(elevation), np.cos(elevation)


def equirect_azimuths(width: int) -> np.ndarray:
    """phi = 2 pi (u - 0.5) of each column centre: the centre column looks at +X."""
    return 2.0 * np.pi * ((np.arange(width) + 0.5) / width - 0.5)


def equirect_row_solid_angles(height: int, width: int) -> np.ndarray:
    """Exact solid angle of one texel in each row: (2 pi / W) (sin b_top - sin b_bottom).

    The difference of sines is taken in product form, 2 cos(mean) sin(half-width), so that
    thin rows near the poles keep their full relative precision. The cosine of the row's mean
    latitude pi/2 - pi (r + 1/2) / H is sin(pi k / H) with k the row centre's distance in rows
    from the nearer pole, which is exact: the cosine of an angle near pi/2, or the sine of one
    near pi, would lose the digits the subtraction cancelled (2e-13 of a polar row's solid
    angle at H = 2048).
    """
    rows = np.arange(height)
    from_pole = np.minimum(rows + 0.5, height - rows - 0.5)
    band = 2.0 * np.sin(np.pi * from_pole / height) * np.sin(0.5 * np.pi / height)
    return (2.0 * np.pi / width) * band


def equirect_directions(height: int, width: int, rows: slice = slice(None)) -> np.ndarray:
    """(H, W, 3) unit directions of the texel centres (of `rows` only, where given)."""
    sin_b, cos_b = (values[rows] for values in equirect_rows(height))
    phi = equirect_azimuths(width)
    x = cos_b[:, None] * np.cos(phi)[None, :]
    z = cos_b[:, None] * np.sin(phi)[None, :]
    y = np.broadcast_to(sin_b[:, None], x.shape)
    return np.stack([x, y, z], axis=-1)


# Direction of face texel (a, b) before normalisation, a and b in [-1, 1]: OpenGL's table.
def face_vector(face: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    one = np.ones_like(a)
    table = (
        (one, -b, -a),  # +X
        (-one, -b, a),  # -X
        (a, one, b),  # +Y
        (a, -one, -b),  # -Y
        (a, -b, one),  # +Z
        (-a, -b, -one),  # -Z
    )
    return np.stack(table[face], axis=-1)


@lru_cache(maxsize=8)
def face_coordinates(size: int) -> tuple[np.ndarray, np.ndarray]:
    """(a, b) of each texel centre of an N x N face, as (N, N) arrays: a along columns."""
    centres = 2.0 * (np.arange(size) + 0.5) / size - 1.0
    b, a = np.meshgrid(centres, centres, indexing="ij")
    return a, b


def cube_face_directions(size: int, face: int) -> np.ndarray:
    """(N, N, 3) unit directions of the texel centres of one face."""
    a, b = face_coordinates(size)
    vector = face_vector(face, a, b)
    return vector / np.linalg.norm(vector, axis=-1, keepdims=True)


def cube_face_row_directions(size: int, face: int, top: int, stop: int) -> np.ndarray:
    """(rows, N, 3) unit directions of face rows top..stop, without the whole face's table."""
    centres = 2.0 * (np.arange(size) + 0.5) / size - 1.0
    b, a = np.meshgrid(centres[top:stop], centres, indexing="ij")
    vector = face_vector(face, a, b)
    return vector / np.linalg.norm(vector, axis=-1, keepdims=True)


# Faces up to this size keep their whole solid-angle table (32 MiB at 2048); larger ones
# compute the rows asked for, so that memory stays bounded.
CACHED_FACE_SIZE = 2048


def cube_row_solid_angles(size: int, top: int, stop: int) -> np.ndarray:
    """(rows, N) exact solid angles of the texels of face rows top..stop (the same on every face)."""
    if size <= CACHED_FACE_SIZE:
        return cube_texel_solid_angles(size)[top:stop]
    edges = 2.0 * np.arange(size + 1) / size - 1.0
    return face_rectangle_solid_angles(edges, edges[top : stop + 1])


def _triangle_solid_angle(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Solid angle of the spherical triangle (p, q, r) (Van Oosterom and Strackee, 1983).

    The triple product is formed from the edge vectors q - p and r - p, which are exact for
    texel corners, so small texels do not lose their digits to cancellation.
    """
    triple = np.einsum("...i,...i->...", p, np.cross(q - p, r - p))
    lp, lq, lr = (np.linalg.norm(v, axis=-1) for v in (p, q, r))
    dot = lambda u, v: np.einsum("...i,...i->...", u, v)  # noqa: E731
    denominator = lp * lq * lr + dot(p, q) * lr + dot(p, r) * lq + dot(q, r) * lp
    return 2.0 * np.arctan2(np.abs(triple), denominator)


@lru_cache(maxsize=8)
def cube_texel_solid_angles(size: int) -> np.ndarray:
    """(N, N) exact solid angle of each texel; identical on all six faces; sums to 4 pi / 6."""
    edges = 2.0 * np.arange(size + 1) / size - 1.0
    angles = face_rectangle_solid_angles(edges, edges)
    angles.setflags(write=False)
    return angles


def face_rectangle_solid_angles(a_edges: np.ndarray, b_edges: np.ndarray) -> np.ndarray:
    """Solid angles of the rectangles between consecutive edges on the face plane z = 1."""
    b, a = np.meshgrid(b_edges, a_edges, indexing="ij")
    corner = np.stack([a, b, np.ones_like(a)], axis=-1)  # the face plane z = 1
    p00, p01 = corner[:-1, :-1], corner[:-1, 1:]
    p10, p11 = corner[1:, :-1], corner[1:, 1:]
    return _triangle_solid_angle(p00, p01, p11) + _triangle_solid_angle(p00, p11, p10)


class Grid(NamedTuple):
    """The texel grid of a map: an equirect map (height, width) or six faces of `size`."""

    height: int = 0
    width: int = 0
    size: int = 0

    @classmethod
    def of(cls, environment: EnvironmentMap) -> Grid:
        if isinstance(environment, Equirect):
            return cls(height=environment.pixels.shape[0], width=environment.pixels.shape[1])
        return cls(size=environment.size)

    @property
    def texels(self) -> int:
        return self.height * self.width if not self.size else 6 * self.size * self.size

    def blocks(self) -> Iterator[tuple[np.ndarray, np.ndarray]]:
        """(directions (K, 3), solid angles (K,)) of every texel, one block per map or face, in
        the order of a map's pixels (faces +X -X +Y -Y +Z -Z)."""
        if not self.size:
            yield (
                equirect_directions(self.height, self.width).reshape(-1, 3),
                np.repeat(equirect_row_solid_angles(self.height, self.width), self.width),
            )
            return
        weights = cube_texel_solid_angles(self.size).reshape(-1)
        for face in range(6):
            yield cube_face_directions(self.size, face).reshape(-1, 3), weights


def texel_blocks(environment: EnvironmentMap) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(directions (K, 3), solid angles (K,), radiance (K, 3)) of every texel, one block per
    equirect map or cube face, so that no caller holds all six faces' directions at once."""
    for (directions, weights), block in zip(Grid.of(environment).blocks(), pixel_arrays(environment), strict=True):
        yield directions, weights, block.reshape(-1, 3)


@lru_cache(maxsize=16)
def fibonacci_directions(count: int) -> np.ndarray:
    """Nearly uniform unit directions on the sphere (the golden-angle spiral); read-only."""
    k = np.arange(count) + 0.5
    z = 1.0 - 2.0 * k / count
    azimuth = np.pi * (1.0 + np.sqrt(5.0)) * k
    s = np.sqrt((1.0 - z) * (1.0 + z))
    directions = np.stack([s * np.cos(azimuth), s * np.sin(azimuth), z], axis=-1)
    directions.setflags(write=False)
    return directions


# Where accuracy against the texels is measured (tradeoff, --max-error, --lights auto).
ACCURACY_NORMALS = 1024


@lru_cache(maxsize=4)
def check_normals(count: int = 4096) -> np.ndarray:
    """The normals every check runs on: the axes, the cube diagonals and a Fibonacci sphere;
    read-only."""
    axes = np.concatenate([np.eye(3), -np.eye(3)])
    diagonals = np.array(list(itertools.product((-1.0, 1.0), repeat=3))) / np.sqrt(3.0)
    normals = np.concatenate([axes, diagonals, fibonacci_directions(count)])
    normals.setflags(write=False)
    return normals
