"""GGX-prefiltered specular cube maps: the radiance EXT_lights_image_based keeps beside the
irradiance, one cube of mips, each for a roughness.

Mip k of N (faces of `size >> k`, the last 16 x 16) is filtered for roughness r = k / (N - 1),
GGX alpha = r^2 (glTF's metallic-roughness convention), with the split-sum assumption that the
normal and the view are the reflected direction r (Karis, "Real Shading in Unreal Engine 4", 2013):

    P(r) = sum L(l) D(h) (r.l)+ dOmega  /  sum D(h) (r.l)+ dOmega,      h = normalize(r + l),

D the GGX (Trowbridge-Reitz) distribution alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2). With
n = r, (n.h)^2 = (1 + r.l) / 2, so a texel's weight depends on c = r.l alone:
c / (a + b c)^2 with a = (1 + alpha^2) / 2 and b = (alpha^2 - 1) / 2. Mip 0 (alpha 0) is the map.

The sums run over a box-filtered cube of the map whose texels are a few times finer than the
lobe. Source texels near a block of outputs (within NEAR_HALF_WIDTHS half-widths of the lobe)
count one by one; beyond, where the weight changes slowly, a tile of a face's quadtree counts as
one texel at its centroid, with its whole solid angle and radiance, once it looks small from the
block (Barnes and Hut's criterion). Every texel is counted once, so a tile only moves a slowly
varying weight to its centroid.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np

from shgen.frames import Rotation
from shgen.layouts import EnvironmentMap, Equirect
from shgen.sphere import (
    cube_face_directions,
    cube_face_row_directions,
    cube_row_solid_angles,
    cube_texel_solid_angles,
    equirect_directions,
    equirect_row_solid_angles,
    face_vector,
)

SMALLEST_MIP = 16  # the extension's "say, 16x16" for roughness 1
SPECULAR_SIZES = tuple(1 << k for k in range(5, 11))  # --specular-size: 32 (a sharp and a rough mip) .. 1024
FINE_TEXELS_PER_HALF_WIDTH = 6.0  # source texels across the lobe's half-width, at least
NEAR_HALF_WIDTHS = 4.0  # within this many half-widths of the lobe every texel counts alone
OPENING = 0.12  # beyond, a tile counts as one texel where its radius is at most this of its distance
BLOCK = 8  # outputs per side of a block that shares its source terms
STRIP_ROWS = 64  # rows of the map (or of a face) read at a time
SMALLEST_SOURCE = 32  # even the widest lobe is summed over texels this fine (at most mip 0's)


def mip_sizes(size: int) -> list[int]:
    """Face sizes of the mips: size, size / 2, ..., 16."""
    sizes = []
    while size >= SMALLEST_MIP:
        sizes.append(size)
        size //= 2
    return sizes


def mip_roughness(mips: int) -> list[float]:
    """Roughness of each mip: evenly from 0 to 1, as the extension maps them."""
    return [k / (mips - 1) for k in range(mips)] if mips > 1 else [0.0]


def lobe_constants(alpha: float) -> tuple[float, float]:
    """(a, b) of the weight c / (a + b c)^2, c = r.l."""
    return 0.5 * (1.0 + alpha * alpha), 0.5 * (alpha * alpha - 1.0)


def lobe_weight(alpha: float, c: np.ndarray) -> np.ndarray:
    """The GGX weight of a direction at cosine c from r, up to a constant; 0 behind."""
    a, b = lobe_constants(alpha)
    return np.where(c > 0.0, c / (a + b * c) ** 2, 0.0)


def half_width(alpha: float) -> float:
    """The angle from r at which the weight is half its peak (bisection; 60 degrees at alpha 1)."""
    peak = float(lobe_weight(alpha, np.array(1.0)))
    low, high = 0.0, 0.5 * math.pi
    for _ in range(60):
        middle = 0.5 * (low + high)
        if float(lobe_weight(alpha, np.array(math.cos(middle)))) > 0.5 * peak:
            low = middle
        else:
            high = middle
    return 0.5 * (low + high)


def cube_texels(size: int, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(face, row, column) of the texel of a size-N cube (CONVENTIONS' table) that each (K, 3)
    direction falls in."""
    x, y, z = directions[:, 0], directions[:, 1], directions[:, 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    on_x = (ax >= ay) & (ax >= az)
    on_y = ~on_x & (ay >= az)
    face = np.where(on_x, np.where(x > 0, 0, 1), np.where(on_y, np.where(y > 0, 2, 3), np.where(z > 0, 4, 5)))
    major = np.where(on_x, ax, np.where(on_y, ay, az))
    # Inverse of the face table: a and b of each face, over the major axis.
    a_of = (-z, z, x, x, x, -x)
    b_of = (-y, -y, z, -z, -y, -y)
    a = np.choose(face, a_of) / major
    b = np.choose(face, b_of) / major
    column = np.clip(np.floor((a + 1.0) * 0.5 * size), 0, size - 1).astype(np.intp)
    row = np.clip(np.floor((b + 1.0) * 0.5 * size), 0, size - 1).astype(np.intp)
    return face, row, column


def _lookup(environment: EnvironmentMap) -> Callable[[np.ndarray], np.ndarray]:
    """The radiance of the texel each (K, 3) direction falls in."""
    if isinstance(environment, Equirect):
        pixels = environment.pixels
        height, width = pixels.shape[:2]

        def equirect(directions: np.ndarray) -> np.ndarray:
            u = np.arctan2(directions[:, 2], directions[:, 0]) / (2.0 * math.pi) + 0.5
            v = 0.5 - np.arcsin(np.clip(directions[:, 1], -1.0, 1.0)) / math.pi
            column = np.floor(u * width).astype(np.intp) % width
            row = np.clip(np.floor(v * height), 0, height - 1).astype(np.intp)
            return pixels[row, column]

        return equirect
    faces = np.stack(environment.faces)

    def cube(directions: np.ndarray) -> np.ndarray:
        face, row, column = cube_texels(faces.shape[1], directions)
        return faces[face, row, column]

    return cube


def _texels_per_quarter_turn(environment: EnvironmentMap) -> int:
    if isinstance(environment, Equirect):
        return max(1, environment.pixels.shape[1] // 4)
    return environment.size


def base_cube(environment: EnvironmentMap, size: int, rotation: Rotation | None = None) -> np.ndarray:
    """(6, N, N, 3) float32: the (turned) map box-filtered into the texels of a size-N cube."""
    if _texels_per_quarter_turn(environment) >= 2 * size:
        return _splatted(environment, size, rotation)
    return _supersampled(environment, size, rotation)


def _texel_strips(environment: EnvironmentMap) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(directions, solid angles, radiance) of every texel, a strip of rows at a time."""
    if isinstance(environment, Equirect):
        height, width = environment.pixels.shape[:2]
        angles = equirect_row_solid_angles(height, width)
        for top in range(0, height, STRIP_ROWS):
            rows = slice(top, min(top + STRIP_ROWS, height))
            yield (
                equirect_directions(height, width, rows).reshape(-1, 3),
                np.repeat(angles[rows], width),
                environment.pixels[rows].reshape(-1, 3),
            )
        return
    size = environment.size
    for face, pixels in enumerate(environment.faces):
        for top in range(0, size, STRIP_ROWS):
            stop = min(top + STRIP_ROWS, size)
            yield (
                cube_face_row_directions(size, face, top, stop).reshape(-1, 3),
                cube_row_solid_angles(size, top, stop).reshape(-1),
                pixels[top:stop].reshape(-1, 3),
            )


def _splatted(environment: EnvironmentMap, size: int, rotation: Rotation | None) -> np.ndarray:
    """Each texel of a map finer than the cube added, by its solid angle, into the cube texel
    its (turned) direction falls in: the box filter, every texel counted once."""
    count = 6 * size * size
    totals = np.zeros((4, count))
    for directions, angles, radiance in _texel_strips(environment):
        turned = directions if rotation is None else directions @ rotation.matrix.T  # seen at R d
        face, row, column = cube_texels(size, turned)
        index = (face * size + row) * size + column
        for channel in range(3):
            totals[channel] += np.bincount(index, weights=radiance[:, channel] * angles, minlength=count)
        totals[3] += np.bincount(index, weights=angles, minlength=count)
    if (totals[3] <= 0.0).any():  # not reached at twice the cube's density; kept whole regardless
        return _supersampled(environment, size, rotation)
    return (totals[:3] / totals[3]).T.reshape(6, size, size, 3).astype(np.float32)


def _supersampled(environment: EnvironmentMap, size: int, rotation: Rotation | None) -> np.ndarray:
    """A map at most twice as fine as the cube: each cube texel the mean of s x s points on it,
    s = 2 x the map's density over the cube's (at most 4), each point's texel looked up."""
    lookup = _lookup(environment)
    steps = int(np.clip(math.ceil(2.0 * _texels_per_quarter_turn(environment) / size), 1, 4))
    offsets = ((np.arange(steps) + 0.5) / steps - 0.5) * (2.0 / size)
    centres = 2.0 * (np.arange(size) + 0.5) / size - 1.0
    cube = np.zeros((6, size, size, 3), dtype=np.float64)
    for face in range(6):
        for row_start in range(0, size, STRIP_ROWS):
            rows = centres[row_start : row_start + STRIP_ROWS]
            total = np.zeros((len(rows), size, 3))
            for db in offsets:
                for da in offsets:
                    b, a = np.meshgrid(rows + db, centres + da, indexing="ij")
                    vector = face_vector(face, a, b).reshape(-1, 3)
                    vector /= np.linalg.norm(vector, axis=1, keepdims=True)
                    if rotation is not None:
                        vector = rotation.seen_from(vector)
                    total += lookup(vector).reshape(len(rows), size, 3)
            cube[face, row_start : row_start + len(rows)] = total / (steps * steps)
    return cube.astype(np.float32)


def halved(cube: np.ndarray) -> np.ndarray:
    """The cube at half the size: each texel the solid-angle-weighted mean of its four."""
    size = cube.shape[1]
    weights = cube_texel_solid_angles(size)[None, :, :, None]
    shape = (6, size // 2, 2, size // 2, 2)
    total = (cube * weights).reshape(*shape, 3).sum(axis=(2, 4))
    return (total / weights.reshape(1, *shape[1:], 1).sum(axis=(2, 4))).astype(np.float32)


class Source:
    """The filtered map as the sums read it: a quadtree on each face, level 0 the texels and
    level k tiles of 2^k x 2^k of them (the top one the whole face), each node with its
    direction (the solid-angle centroid), a radius (at least the angle to any of its texels) and
    its radiance times solid angle, the solid angle itself as a fourth column."""

    def __init__(self, cube: np.ndarray) -> None:
        size = cube.shape[1]
        directions = np.stack([cube_face_directions(size, f) for f in range(6)])
        angles = np.broadcast_to(cube_texel_solid_angles(size)[None, :, :, None], (6, size, size, 1))
        weighted = np.concatenate([cube * angles, angles], axis=-1)
        moment = directions * angles
        radii = np.zeros((6, size, size))
        self.directions = [directions.reshape(-1, 3).astype(np.float32)]
        self.weighted = [weighted.reshape(-1, 4).astype(np.float32)]
        self.radii = [radii.reshape(-1)]
        while size > 1:
            size //= 2
            weighted = weighted.reshape(6, size, 2, size, 2, 4).sum(axis=(2, 4))
            moment = moment.reshape(6, size, 2, size, 2, 3).sum(axis=(2, 4))
            centroid = moment / np.linalg.norm(moment, axis=-1, keepdims=True)
            children = directions.reshape(6, size, 2, size, 2, 3)
            cosines = np.einsum("fiajbk,fijk->fiajb", children, centroid)
            spread = np.arccos(np.clip(cosines, -1.0, 1.0)) + radii.reshape(6, size, 2, size, 2)
            radii = spread.max(axis=(2, 4))
            directions = centroid
            self.directions.append(directions.reshape(-1, 3).astype(np.float32))
            self.weighted.append(weighted.reshape(-1, 4).astype(np.float32))
            self.radii.append(radii.reshape(-1))

    @staticmethod
    def children(nodes: np.ndarray, level: int, top: int) -> np.ndarray:
        """The four nodes one level down of each node (flat indices) at `level` of a quadtree
        whose level 0 is `top` texels wide."""
        width = top >> level
        face, rest = np.divmod(nodes, width * width)
        row, column = np.divmod(rest, width)
        below = 2 * width
        first = face * below * below + 2 * row * below + 2 * column
        return (first[:, None] + np.array([0, 1, below, below + 1])[None, :]).reshape(-1)

    def terms(self, centre: np.ndarray, radius: float, near: float) -> tuple[np.ndarray, np.ndarray]:
        """(directions, weighted) of the nodes that stand for the whole map as seen from a block
        of outputs (its centre and radius): from the faces down, a node is taken whole when no
        texel of it can be within `near` of an output and it looks small from there (its radius
        at most OPENING times its distance), and opened into its four otherwise; within `near`
        that goes down to the texels. Each texel is in exactly one node taken."""
        top = len(self.directions) - 1
        size = 1 << top
        nodes = np.arange(6)
        directions, weighted = [], []
        for level in range(top, 0, -1):
            distance = np.arccos(np.clip(self.directions[level][nodes] @ centre, -1.0, 1.0)) - radius
            node_radii = self.radii[level][nodes]
            whole = (distance - node_radii >= near) & (node_radii <= OPENING * distance)
            directions.append(self.directions[level][nodes[whole]])
            weighted.append(self.weighted[level][nodes[whole]])
            nodes = self.children(nodes[~whole], level, size)
        directions.append(self.directions[0][nodes])
        weighted.append(self.weighted[0][nodes])
        return np.concatenate(directions), np.concatenate(weighted)


def _blocks(size: int) -> list[tuple[int, slice, slice]]:
    """Square blocks of output texels: (face, rows, columns)."""
    step = min(BLOCK, size)
    return [
        (face, slice(r, r + step), slice(c, c + step))
        for face in range(6)
        for r in range(0, size, step)
        for c in range(0, size, step)
    ]


def prefiltered(source: Source, alpha: float, directions: np.ndarray) -> np.ndarray:
    """(6, n, n, 3): P at a cube's texel directions (6, n, n, 3), for GGX alpha, a block of
    outputs at a time."""
    a, b = (np.float32(v) for v in lobe_constants(alpha))
    near = NEAR_HALF_WIDTHS * half_width(alpha)
    result = np.zeros(directions.shape, dtype=np.float64)
    for face, rows, columns in _blocks(directions.shape[1]):
        outputs = directions[face, rows, columns]
        flat = outputs.reshape(-1, 3)
        centre = flat.sum(axis=0)
        centre /= np.linalg.norm(centre)
        radius = float(np.arccos(np.clip((flat @ centre).min(), -1.0, 1.0)))
        texels, weighted = source.terms(centre.astype(np.float32), radius, near)
        c = flat.astype(np.float32) @ texels.T
        denominator = c * b
        denominator += a
        denominator *= denominator
        np.divide(c, denominator, out=denominator)
        np.maximum(denominator, 0.0, out=denominator)
        sums = denominator @ weighted
        result[face, rows, columns] = (sums[:, :3] / sums[:, 3:]).reshape(outputs.shape)
    return result


def source_size(alpha: float, largest: int) -> int:
    """The coarsest cube (a power of two, at most `largest`) with FINE_TEXELS_PER_HALF_WIDTH
    texels across the lobe's half-width at a face's centre."""
    needed = FINE_TEXELS_PER_HALF_WIDTH * 0.5 * math.pi / half_width(alpha)
    size = SMALLEST_SOURCE
    while size < needed and size < largest:
        size *= 2
    return min(size, largest)


def specular_cube(
    environment: EnvironmentMap, size: int, frame: np.ndarray, rotation: Rotation | None = None
) -> list[np.ndarray]:
    """The mips, each (6, n, n, 3) float32 in CONVENTIONS' face order and orientation, texel
    (f, i, j) holding P at frame @ (its direction): the cube of an engine that samples
    direction s where shgen's world has frame @ s. `frame` must permute the axes (with signs),
    so that mip 0's texels are the box-filtered cube's, moved."""
    base = base_cube(environment, size, rotation)
    # The sums are linear in the radiance: they run on the map over its brightest texel, so that
    # float32 never overflows however bright it is, and the mips are scaled back.
    peak = float(base.max())
    scale = peak if math.isfinite(peak) and peak > 0.0 else 1.0
    base = (base / np.float32(scale)).astype(np.float32)
    levels = {size: base}  # the cubes the sums may run over: mip 0's, halved down to SMALLEST_SOURCE
    while min(levels) > SMALLEST_SOURCE:
        smaller = min(levels)
        levels[smaller // 2] = halved(levels[smaller])
    sources: dict[int, Source] = {}
    mips = []
    sizes = mip_sizes(size)
    for mip, (n, roughness) in enumerate(zip(sizes, mip_roughness(len(sizes)), strict=True)):
        directions = np.stack([cube_face_directions(n, f) for f in range(6)]) @ np.asarray(frame).T
        if mip == 0:
            face, row, column = cube_texels(size, directions.reshape(-1, 3))
            mips.append((base[face, row, column].reshape(6, n, n, 3) * np.float64(scale)).astype(np.float32))
            continue
        alpha = roughness * roughness
        level = source_size(alpha, size)
        if level not in sources:
            sources[level] = Source(levels[level])
        mips.append((prefiltered(sources[level], alpha, directions) * scale).astype(np.float32))
    return mips
