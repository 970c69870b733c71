"""Environment-map layouts: recognise equirect, cross and strip images and cut out cube faces.

Face orientation follows docs/conventions.md: every face is stored top row first, as seen in the
OpenGL cube-map face table, and the faces come in the order +X, -X, +Y, -Y, +Z, -Z.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from shgen.errors import ShgenError

FACE_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")
LAYOUTS = ("auto", "equirect", "faces", "hcross", "vcross", "hstrip", "vstrip")
CUBE_LAYOUTS = ("faces", "hcross", "vcross", "hstrip", "vstrip")  # what an engine gets as a cube texture

# (row, column) of each face, in face order, in units of the face size.
HCROSS_CELLS = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (1, 3))
VCROSS_CELLS = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (3, 1))


@dataclass(frozen=True)
class Equirect:
    pixels: np.ndarray  # (H, W, 3)


@dataclass(frozen=True)
class CubeMap:
    faces: tuple[np.ndarray, ...]  # six (N, N, 3) arrays in face order

    @property
    def size(self) -> int:
        return int(self.faces[0].shape[0])


EnvironmentMap = Equirect | CubeMap


def pixel_arrays(environment: EnvironmentMap) -> list[np.ndarray]:
    """The map's pixel arrays: the one equirect, or the six faces in face order."""
    return [environment.pixels] if isinstance(environment, Equirect) else list(environment.faces)


def detect_layout(height: int, width: int) -> str:
    """The single-image layout implied by the image shape."""
    if width == 2 * height:
        return "equirect"
    if width * 3 == height * 4 and width % 4 == 0:
        return "hcross"
    if width * 4 == height * 3 and width % 3 == 0:
        return "vcross"
    if width == 6 * height:
        return "hstrip"
    if height == 6 * width:
        return "vstrip"
    raise ShgenError(
        f"a {width}x{height} image fits no layout: expected an equirect (2:1), a horizontal"
        " cross (4:3), a vertical cross (3:4) or a strip (6:1 or 1:6)"
    )


def _check_shape(height: int, width: int, layout: str) -> int:
    """The face size of a single-image cube layout, or an error if the shape does not fit it."""
    columns, rows = {"hcross": (4, 3), "vcross": (3, 4), "hstrip": (6, 1), "vstrip": (1, 6)}[layout]
    if width % columns or height % rows or width // columns != height // rows:
        raise ShgenError(f"a {width}x{height} image does not fit the {layout} layout ({columns}x{rows} faces)")
    return width // columns


class FaceCell(NamedTuple):
    """Where one cube face sits in a single image, in texels."""

    face: int
    top: int
    left: int
    turned: bool = False  # stored turned 180 degrees (the -Z of a vertical cross)


class Plan(NamedTuple):
    """How one image maps to the sphere: an equirect map, or six face cells of one size."""

    layout: str
    size: int = 0
    cells: tuple[FaceCell, ...] = ()


def plan_single_image(height: int, width: int, layout: str) -> Plan:
    if layout == "auto":
        layout = detect_layout(height, width)
    if layout == "equirect":
        if width != 2 * height:
            raise ShgenError(f"a {width}x{height} image is not an equirect map (width must be twice the height)")
        return Plan("equirect")
    if layout == "faces":
        raise ShgenError("--layout faces needs six face images, one per file")
    size = _check_shape(height, width, layout)
    if layout in ("hstrip", "vstrip"):
        cells = tuple(FaceCell(k, 0, k * size) if layout == "hstrip" else FaceCell(k, k * size, 0) for k in range(6))
    else:
        places = HCROSS_CELLS if layout == "hcross" else VCROSS_CELLS
        cells = tuple(
            # -Z hangs below -Y in a vertical cross, turned 180 degrees
            FaceCell(face, row * size, column * size, turned=layout == "vcross" and face == 5)
            for face, (row, column) in enumerate(places)
        )
    return Plan(layout, size, cells)


def face_rows(cell: FaceCell, size: int, top: int, rows: np.ndarray) -> tuple[int, np.ndarray] | None:
    """The part of an image strip (rows starting at image row `top`) that falls in a cell, as
    (first face row, face rows in face orientation); None when the strip misses the cell."""
    start, stop = max(top, cell.top), min(top + len(rows), cell.top + size)
    if start >= stop:
        return None
    block = rows[start - top : stop - top, cell.left : cell.left + size]
    if cell.turned:
        return size - (stop - cell.top), block[::-1, ::-1]
    return start - cell.top, block


def split_single_image(pixels: np.ndarray, layout: str) -> EnvironmentMap:
    plan = plan_single_image(pixels.shape[0], pixels.shape[1], layout)
    if plan.layout == "equirect":
        return Equirect(pixels)
    faces = []
    for cell in plan.cells:
        placed = face_rows(cell, plan.size, 0, pixels)
        assert placed is not None
        faces.append(np.ascontiguousarray(placed[1]))
    return CubeMap(tuple(faces))


def face_size(shapes: list[tuple[int, int]], names: list[str]) -> int:
    """The size of six face images given as (height, width), or why they are no cube map."""
    if len(shapes) != 6:
        raise ShgenError(f"a cube map needs six face images (+X -X +Y -Y +Z -Z), got {len(shapes)}")
    for (height, width), name in zip(shapes, names, strict=True):
        if height != width:
            raise ShgenError(f"{name}: a cube face must be square, this one is {width}x{height}")
    if any(height == 0 for height, _ in shapes):
        raise ShgenError("a cube face has no texels (0x0)")
    sizes = {height for height, _ in shapes}
    if len(sizes) != 1:
        listing = ", ".join(f"{FACE_NAMES[k]} {height}" for k, (height, _) in enumerate(shapes))
        raise ShgenError(f"the six cube faces differ in size ({listing})")
    return sizes.pop()


def assemble_faces(faces: list[np.ndarray], names: list[str]) -> CubeMap:
    """Six separate face images, given in face order."""
    face_size([(face.shape[0], face.shape[1]) for face in faces], names)
    return CubeMap(tuple(np.ascontiguousarray(face) for face in faces))
