"""World frames and exact rotations of the environment.

A frame is the matrix F that takes a direction written in that engine's world to shgen's
(CONVENTIONS: right-handed, +Y up, -Z forward): d_shgen = F d_frame. A rotation R turns the
environment: what was seen in direction d is afterwards seen in R d.

Both act on SH coefficients through the per-band matrix M of an orthogonal P, Y(P d) = M Y(d)
(`projection.orthogonal_transform_matrix`, exact to rounding at any order):
    the environment turned by R:          L'_lm = (M_R L)_lm,   since L'(w) = L(R^T w);
    a function of frame normals n:        f(n) = sum_i c_i Y_i(F n) = sum_j (M_F^T c)_j Y_j(n).
Both are orthogonal, so neither changes a band's energy.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import NamedTuple

import numpy as np

from shgen.basis import order_of
from shgen.lights import Light
from shgen.projection import basis_matrix, orthogonal_transform_matrix
from shgen.sphere import texel_blocks

# F by rows (d_shgen = F d_frame); its columns are the engine's x, y and z axes in shgen's frame.
FRAMES: dict[str, tuple[tuple[float, ...], ...]] = {
    "gl": ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),  # OpenGL, glTF, three.js: shgen's own
    "godot": ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),  # right-handed, +Y up, -Z forward
    "unity": ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, -1.0)),  # left-handed, +Y up, +Z forward
    "unreal": ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (-1.0, 0.0, 0.0)),  # left-handed, +Z up, +X forward, +Y right
    "blender": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0)),  # right-handed, +Z up, +Y forward
}
FRAME_NAMES = tuple(FRAMES)  # what --frame offers; the engine profiles add the frames below
# three.js samples a CubeTexture made from files at (-x, y, z): its world for such a map.
FRAMES["three-cube"] = ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
# Filament's cmgen reads a cross's faces by the GL table and then mirrors x (--no-mirror skips it).
FRAMES["filament-cube"] = FRAMES["three-cube"]
# cmgen samples an equirect at u = 0.5 + atan2(x, z) / 2 pi, then mirrors x: shgen's direction
# d is Filament's (-d.z, d.y, d.x), a quarter turn about +Y.
FRAMES["filament-equirect"] = ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (-1.0, 0.0, 0.0))
# Unity's own cube-face table (SRP Core's CUBEMAP_FACE_BASIS_MAPPING) is the GL table written in
# Unity's axes: a cubemap's texel has the same coordinates in Unity's world as in shgen's.
FRAMES["unity-cube"] = FRAMES["gl"]
# Babylon's PanoramaToCubeMapTools reads cube direction v at u = 0.5 + atan2(v.z, v.x) / 2 pi, from
# the bottom row up (invertY), into faces its polynomial tools read by the GL table: shgen's
# direction d is Babylon's (d.z, d.y, d.x).
FRAMES["babylon-equirect"] = ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0))

# Each frame in words, for the banner of a function written for it.
FRAME_WORDS = {
    "gl": "right-handed, +Y up; see shgen CONVENTIONS",
    "godot": "Godot's world: right-handed, +Y up, -Z forward, as shgen CONVENTIONS",
    "unity": "Unity's world: left-handed, +Y up, +Z forward; shgen's direction is (x, y, -z)",
    "unreal": "Unreal's world: left-handed, +Z up, +X forward, +Y right; shgen's direction is (y, z, -x)",
    "blender": "Blender's world: right-handed, +Z up, +Y forward; shgen's direction is (x, z, -y)",
    "three-cube": "three.js's world for a CubeTexture of these files, which three samples at (-x, y, z);"
    " shgen's direction is (-x, y, z)",
    "unity-cube": "Unity's world for a cubemap of these faces, whose face table is CONVENTIONS' in Unity's"
    " left-handed axes; shgen's direction is (x, y, z)",
    "babylon-equirect": "Babylon.js's world for this equirect as HDRCubeTexture resamples it (PanoramaToCubeMapTools);"
    " shgen's direction is (z, y, x)",
    "filament-cube": "Filament's world for this cross as cmgen reads it (GL faces, then mirrored in x);"
    " shgen's direction is (-x, y, z)",
    "filament-equirect": "Filament's world for this equirect as cmgen reads it (u = 0.5 + atan2(x, z) / 2 pi,"
    " then mirrored in x); shgen's direction is (z, y, -x)",
}


class Rotation(NamedTuple):
    """--rotate YAW,PITCH,ROLL in degrees, each by the right-hand rule about its axis:
    yaw about +Y (up), pitch about +X, roll about +Z, applied roll, then pitch, then yaw."""

    yaw: float
    pitch: float
    roll: float

    def __str__(self) -> str:
        return ",".join(repr(float(v)) for v in self)

    @property
    def matrix(self) -> np.ndarray:
        return _about(1, self.yaw) @ _about(0, self.pitch) @ _about(2, self.roll)

    def seen_from(self, directions: np.ndarray) -> np.ndarray:
        """Where the unturned map shows what the turned one shows at each (K, 3) direction n:
        R^T n, as rows (n^T R)."""
        return directions @ self.matrix


def _about(axis: int, degrees: float) -> np.ndarray:
    """The right-hand rotation about a coordinate axis; quarter turns are exact."""
    turns = degrees / 90.0
    if turns == round(turns):
        cosine, sine = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[round(turns) % 4]
    else:
        cosine, sine = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    first, second = [(1, 2), (2, 0), (0, 1)][axis]  # the plane turned: first -> second
    matrix = np.eye(3)
    matrix[first, first] = matrix[second, second] = cosine
    matrix[second, first], matrix[first, second] = sine, -sine
    return matrix


def matrix_key(matrix: np.ndarray) -> tuple[tuple[float, ...], ...]:
    """A 3 x 3 matrix as `transformed` takes it (hashable, so its band matrices are cached)."""
    return tuple(tuple(float(v) for v in row) for row in matrix)


def rotated_coefficients(coefficients: np.ndarray, rotation: Rotation) -> np.ndarray:
    """The coefficients of the environment turned by the rotation: M_R L."""
    return transformed(coefficients, matrix_key(rotation.matrix))


def in_frame(coefficients: np.ndarray, frame: str) -> np.ndarray:
    """Coefficients of the same function written for normals in the frame: M_F^T c."""
    if frame == "gl":
        return coefficients
    return transformed(coefficients, FRAMES[frame], transpose=True)


def out_of_frame(coefficients: np.ndarray, frame: str) -> np.ndarray:
    """Coefficients of a function of frame normals written for shgen's: M_F c (undoes in_frame)."""
    if frame == "gl":
        return coefficients
    return transformed(coefficients, FRAMES[frame])


def transformed(coefficients: np.ndarray, matrix: tuple[tuple[float, ...], ...], transpose: bool = False) -> np.ndarray:
    """M c (or M^T c) for the per-band matrix of Y(P d) = M Y(d), P orthogonal."""
    band_matrix = orthogonal_transform_matrix(order_of(len(coefficients)), matrix)
    return (band_matrix.T if transpose else band_matrix) @ coefficients


def directions_in_frame(directions: np.ndarray, frame: str) -> np.ndarray:
    """(K, 3) directions of shgen's world written in the frame: F^T d, as rows d @ F."""
    return directions if frame == "gl" else directions @ np.array(FRAMES[frame], dtype=np.float64)


def lights_in_frame(lights: tuple[Light, ...], frame: str) -> tuple[Light, ...]:
    """The lights' directions written in the frame: F^T d."""
    return lights if frame == "gl" else _moved(lights, np.array(FRAMES[frame]).T)


def turned_lights(lights: tuple[Light, ...], rotation: Rotation) -> tuple[Light, ...]:
    """The lights of the environment turned by the rotation."""
    return _moved(lights, rotation.matrix)


def _moved(lights: tuple[Light, ...], matrix: np.ndarray) -> tuple[Light, ...]:
    """Each light's direction d taken to matrix @ d."""
    moved = []
    for light in lights:
        x, y, z = (float(v) for v in matrix @ np.array(light.direction))
        moved.append(replace(light, direction=(x, y, z)))
    return tuple(moved)


def project_turned(environment: object, order: int, rotation: Rotation) -> np.ndarray:
    """The turned environment's coefficients straight from the texels: every texel's direction
    d is turned to R d before the basis is evaluated there (sum of L Y(R d) dOmega)."""
    matrix = rotation.matrix
    total = np.zeros((order * order, 3))
    for directions, weights, radiance in texel_blocks(environment):  # type: ignore[arg-type]
        for start in range(0, len(directions), 1 << 14):
            part = slice(start, start + (1 << 14))
            basis = basis_matrix(order, directions[part] @ matrix.T)
            total += basis.T @ (radiance[part].astype(np.float64) * weights[part, None])
    return total
