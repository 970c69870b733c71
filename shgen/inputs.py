"""From the command line's INPUT... to radiance coefficients: images are projected, files read."""

from __future__ import annotations

import argparse
import math
import os
import threading
from collections import OrderedDict
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import NamedTuple, TypeVar

import numpy as np

from shgen import diagnostics, projection
from shgen.atomic import is_safe_text
from shgen.coefficients import CoefficientSet, SourceFile, read_coefficient_file
from shgen.diagnostics import warn
from shgen.errors import ShgenError
from shgen.frames import Rotation, project_turned, rotated_coefficients, turned_lights
from shgen.images import (
    COLORSPACES,
    MAX_PIXELS,
    NEGATIVE_POLICIES,
    NONFINITE_POLICIES,
    STRIP_BYTES,
    BackgroundHash,
    Image,
    ImageReader,
    TexelCheck,
    checked_pixels,
    file_sha256,
    largest_finite,
    read_image,
)
from shgen.layouts import (
    FACE_NAMES,
    LAYOUTS,
    EnvironmentMap,
    assemble_faces,
    face_rows,
    face_size,
    plan_single_image,
    split_single_image,
)
from shgen.lights import AUTO_MOST, MOST, Light, LightChoice, choose_lights
from shgen.optionset import Option, OptionSet, option, positive_integer
from shgen.sphere import Grid

DEFAULT_ORDER = 3


def light_request(text: str) -> int | str:
    """--lights: a count from 0 to lights.MOST, or auto."""
    if text == "auto":
        return text
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of lights or auto, got {text!r}") from None
    if not 0 <= value <= MOST:
        raise argparse.ArgumentTypeError(f"the number of lights must be from 0 to {MOST}, got {value}")
    return value


LAYER_NAME_MOST = 256


def layer_name(text: str) -> str:
    """--layer: a name as an EXR writes it, which a banner can record on one line."""
    if not text or len(text) > LAYER_NAME_MOST or not is_safe_text(text):
        raise argparse.ArgumentTypeError(
            f"a layer name is 1 to {LAYER_NAME_MOST} characters with no control or format character"
        )
    return text


def rotation(text: str) -> Rotation:
    """--rotate YAW,PITCH,ROLL in degrees."""
    try:
        values = [float(part) for part in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected YAW,PITCH,ROLL in degrees (three numbers), got {text!r}")
    return Rotation(*values)


@dataclass(frozen=True)
class ImageOptions(OptionSet):
    """How the input images are read, and what of them is modelled as compact lights."""

    layout: str = option(Option("--layout", "image layout; auto detects it from the shape", LAYOUTS, "auto"))
    colorspace: str = option(
        Option("--colorspace", "encoding of 8/16-bit images; HDR files are always linear", COLORSPACES, "auto")
    )
    nonfinite: str = option(
        Option("--nonfinite", "what to do with NaN or infinite texels", NONFINITE_POLICIES, "error")
    )
    negative: str = option(
        Option(
            "--negative", "negative texels: keep them (with a warning) or clamp them to 0", NEGATIVE_POLICIES, "keep"
        )
    )
    layer: str | None = option(
        Option(
            "--layer",
            "the layer whose R, G, B (or Y) to read, when a file has several",
            parse=layer_name,
            metavar="NAME",
        )
    )
    max_pixels: int = option(
        Option(
            "--max-pixels",
            "refuse images with more pixels than this, before decoding them",
            default=MAX_PIXELS,
            parse=positive_integer("the pixel count"),
            metavar="N",
            quiet_default=True,
        )
    )
    lights: int | str = option(
        Option(
            "--lights",
            "take up to N compact lights (suns, lamps) out of the map as analytic terms; auto: as many of"
            f" 0..{AUTO_MOST} as lower the measured error",
            default=0,
            parse=light_request,
            metavar="N|auto",
            quiet_default=True,
        )
    )

    rotate: Rotation | None = option(
        Option(
            "--rotate",
            "turn the environment by YAW,PITCH,ROLL degrees (right-hand rule about +Y, +X, +Z; roll first),"
            " exactly: images by turning texel directions, coefficient files by SH rotation",
            parse=rotation,
            metavar="Y,P,R",
        )
    )

    def reader(self, path: str) -> ImageReader:
        return ImageReader(Path(path), self.colorspace, self.layer, self.max_pixels)

    def check(self, where: str, reader: ImageReader) -> TexelCheck:
        ceiling = largest_finite(reader) if self.nonfinite == "clamp" else None
        return TexelCheck(where, self.nonfinite, self.negative, ceiling)


def is_coefficient_file(path: str) -> bool:
    return Path(path).suffix.lower() == ".json"


def _face_names(paths: list[str]) -> list[str]:
    return [f"{path} ({name})" for path, name in zip(paths, FACE_NAMES, strict=False)]


def load_environment(paths: list[str], options: ImageOptions) -> tuple[EnvironmentMap, list[Image]]:
    """The whole map in memory (for integrating over its texels)."""
    _check_count(paths, options)
    images = [read_image(Path(p), options.colorspace, options.layer, options.max_pixels) for p in paths]
    if len(images) == 1:
        pixels = checked_pixels(images[0].pixels, paths[0], options.nonfinite, options.negative)
        return split_single_image(pixels, options.layout), images
    faces = [
        checked_pixels(image.pixels, where, options.nonfinite, options.negative)
        for image, where in zip(images, _face_names(paths), strict=True)
    ]
    return assemble_faces(faces, paths), images


def _check_count(paths: list[str], options: ImageOptions) -> None:
    if len(paths) not in (1, 6):
        raise ShgenError(f"expected one image or six cube faces (+X -X +Y -Y +Z -Z), got {len(paths)} files")
    if len(paths) == 6 and options.layout not in ("auto", "faces"):
        raise ShgenError(f"--layout {options.layout} takes one image; six face images need --layout faces or auto")


def check_resolution(grid: Grid, order: int, where: str) -> None:
    """Warn when the texel grid is too coarse for the order, with the error to expect: how far
    the basis is from orthonormal when summed over this grid."""
    small_face = bool(grid.size) and grid.size < order - 1
    if grid.texels >= 4 * order * order and not small_face:
        return
    defect = projection.orthogonality_defect(grid, order)
    reason = (
        f"a {grid.size}-texel-wide face is smaller than band {order - 1}"
        if small_face
        else (f"{grid.texels} texels for {order * order} coefficients (fewer than 4 each)")
    )
    warn(f"{where}: {reason}: expect coefficient errors of about {defect:.2g} of a unit basis function")


class Piece(NamedTuple):
    """Rows of one plane of the map: the equirect (face None) or a cube face, from its row
    `first`, in the plane's orientation."""

    face: int | None
    first: int
    rows: np.ndarray


class TexelStrips:
    """The texels of one image or six face images, a strip at a time, checked as they come
    (NaN, infinity, negatives): the one way both the projection and the preview read a map
    without holding it. Each strip is a list of pieces, one per plane it touches."""

    def __init__(self, paths: list[str], options: ImageOptions, strip_bytes: int = STRIP_BYTES) -> None:
        self.readers: list[ImageReader] = []
        self.strip_bytes = strip_bytes
        try:
            for path in paths:
                self.readers.append(options.reader(path))
            if len(paths) == 1:
                reader = self.readers[0]
                self.plan = plan_single_image(reader.height, reader.width, options.layout)
                self.layout, self.size = self.plan.layout, self.plan.size
                self.grid = Grid(reader.height, reader.width) if self.layout == "equirect" else Grid(size=self.size)
                self.checks = [options.check(paths[0], reader)]
            else:
                self.size = face_size([(reader.height, reader.width) for reader in self.readers], paths)
                self.layout, self.grid = "faces", Grid(size=self.size)
                self.checks = [
                    options.check(where, reader) for reader, where in zip(self.readers, _face_names(paths), strict=True)
                ]
        except BaseException:
            self.close()
            raise
        self.encodings = {reader.encoding for reader in self.readers}

    def strips(self) -> Iterator[list[Piece]]:
        if self.layout == "faces":
            # The six faces a strip at a time, in step: each strip's basis serves all six.
            for strips in zip(*(reader.strips(self.strip_bytes) for reader in self.readers), strict=True):
                top = strips[0][0]
                yield [
                    Piece(face, top, check.apply(top, rows))
                    for face, (check, (_, rows)) in enumerate(zip(self.checks, strips, strict=True))
                ]
        else:
            for top, rows in self.readers[0].strips(self.strip_bytes):
                rows = self.checks[0].apply(top, rows)
                if self.layout == "equirect":
                    yield [Piece(None, top, rows)]
                    continue
                placed = (face_rows(cell, self.size, top, rows) for cell in self.plan.cells)
                yield [Piece(cell.face, *p) for cell, p in zip(self.plan.cells, placed, strict=True) if p is not None]
        for check in self.checks:
            check.finish()

    def close(self) -> None:
        for reader in self.readers:
            reader.close()

    def __enter__(self) -> TexelStrips:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()


class Projector:
    """The SH projection of a map fed strip by strip (TexelStrips' pieces)."""

    def __init__(self, grid: Grid, order: int) -> None:
        self.equirect = None if grid.size else projection.EquirectProjection(grid.height, grid.width, order)
        self.cube = projection.CubeProjection(grid.size, order) if grid.size else None

    def add(self, pieces: list[Piece]) -> None:
        if self.equirect is not None:
            for piece in pieces:
                self.equirect.add_rows(piece.first, piece.rows)
            return
        assert self.cube is not None
        bands: dict[tuple[int, int], list[tuple[int, np.ndarray]]] = {}
        for piece in pieces:  # faces side by side share their rows' basis
            bands.setdefault((piece.first, len(piece.rows)), []).append((piece.face, piece.rows))  # type: ignore[arg-type]
        for (first, _), faces in bands.items():
            self.cube.add_band(first, faces)

    def result(self) -> np.ndarray:
        return (self.equirect or self.cube).result()  # type: ignore[union-attr]


class _Projected(NamedTuple):
    values: np.ndarray
    grid: Grid
    layout: str
    encodings: set[str]


def _project(paths: list[str], order: int, options: ImageOptions) -> _Projected:
    with TexelStrips(paths, options) as source:
        projector = Projector(source.grid, order)
        for pieces in source.strips():
            projector.add(pieces)
        return _Projected(projector.result(), source.grid, source.layout, source.encodings)


def load_coefficients(
    paths: list[str], order: int | None, options: ImageOptions, digests: list[str] | None = None
) -> CoefficientSet:
    """Coefficients of the given order (default 3, or a coefficient file's own order). Images
    are read and projected a strip at a time: memory stays bounded whatever their size.
    `digests`, when the caller has hashed the images already, are their sha256."""
    if not paths:
        raise ShgenError("no input given: name an image, six face images or a coefficient file")
    if order is not None and order < 1:
        raise ShgenError(f"--order must be at least 1, got {order}")
    json_paths = [p for p in paths if is_coefficient_file(p)]
    if json_paths:
        if len(paths) != 1:
            raise ShgenError("a coefficient file is given alone, not with other inputs")
        path = Path(paths[0])
        if not path.is_file():
            raise ShgenError(f"{paths[0]}: {'not a file' if path.exists() else 'no such file'}")
        reading = [o for o in ImageOptions.declared() if o.dest != "rotate"]  # a rotation turns a file too
        changed = [o.flag for o in reading if getattr(options, o.dest) != o.default]
        if changed:
            warn(f"{' '.join(changed)} has no effect on a coefficient file (no image is read)")
        stored = read_coefficient_file(path, file_sha256(path), paths[0])
        stored = stored if order is None else stored.truncated(order)
        return stored if options.rotate is None else turned(stored, options.rotate)
    _check_count(paths, options)
    order = DEFAULT_ORDER if order is None else order
    return remembered(("coefficients", order, options), paths, lambda: _load_images(paths, order, options, digests))


def _load_images(paths: list[str], order: int, options: ImageOptions, digests: list[str] | None) -> CoefficientSet:
    if options.lights != 0 or options.rotate is not None:
        return _load_in_memory(paths, order, options, digests)
    hashes = [BackgroundHash(Path(p)) for p in paths] if digests is None else []
    try:
        projected = _project(paths, order, options)
    except ValueError as error:
        raise ShgenError(str(error)) from None
    found = digests if digests is not None else [digest.result() for digest in hashes]
    return _coefficient_set(paths, order, projected, found)


T = TypeVar("T")
# Results computed from image files, remembered for the rest of the process: small ones only (a
# coefficient set, the texels' irradiance at the accuracy normals), never a map's texels.
_REMEMBERED: OrderedDict[tuple[object, ...], tuple[object, tuple[str, ...]]] = OrderedDict()
_REMEMBERING = threading.Lock()  # a dask worker may run several probes in threads
REMEMBERED_MOST = 32


def _file_state(path: str) -> tuple[int, ...]:
    """What changes whenever a file's bytes may have: its inode, size and change times."""
    found = os.stat(path)
    return (found.st_dev, found.st_ino, found.st_size, found.st_mtime_ns, found.st_ctime_ns)


def _read_only(value: object) -> None:
    """Make the arrays of a remembered result read-only, so that no user of it can change
    what the next one gets."""
    if isinstance(value, np.ndarray):
        value.setflags(write=False)
    elif isinstance(value, tuple | list):
        for item in value:
            _read_only(item)
    elif hasattr(value, "__dataclass_fields__"):
        for name in value.__dataclass_fields__:
            _read_only(getattr(value, name))


def remembered(what: tuple[object, ...], paths: list[str], compute: Callable[[], T]) -> T:
    """compute(), whose result depends only on `what` and the files' bytes, remembered while
    the files stay as they were (the same inode, size and change times): emitting one map in
    five languages, or measuring it for tradeoff and then for --max-error, reads it once. Each
    later use says again what computing it said (a warning about the map's texels). A path
    that cannot be looked at is computed, to fail as it would."""
    try:
        key = (what, tuple(paths), tuple(_file_state(path) for path in paths))
    except (OSError, ValueError):
        return compute()
    with _REMEMBERING:
        found = _REMEMBERED.get(key)
        if found is not None:
            _REMEMBERED.move_to_end(key)
    if found is not None:
        value, said = found
        diagnostics.say_again(said)
        return value  # type: ignore[return-value]
    with diagnostics.recording() as said:
        value = compute()
    _read_only(value)
    with _REMEMBERING:
        _REMEMBERED[key] = (value, tuple(said))
        while len(_REMEMBERED) > REMEMBERED_MOST:
            _REMEMBERED.popitem(last=False)
    return value


def _coefficient_set(
    paths: list[str], order: int, projected: _Projected, digests: list[str], choice: LightChoice | None = None
) -> CoefficientSet:
    check_resolution(projected.grid, order, " ".join(paths) if len(paths) == 1 else "the cube faces")
    details: dict[str, object] = {"layout": projected.layout, "encoding": sorted(projected.encodings)}
    if projected.grid.size:
        details["face_size"] = projected.grid.size
    else:
        details["size"] = [projected.grid.width, projected.grid.height]
    lights: tuple[Light, ...] = ()
    if choice is not None:
        lights = choice.extraction.lights
        details["light_search"] = choice.search()
    sources = tuple(SourceFile(p, digest) for p, digest in zip(paths, digests, strict=True))
    return CoefficientSet(order, projected.values, sources, details, lights)


def _load_in_memory(paths: list[str], order: int, options: ImageOptions, digests: list[str] | None) -> CoefficientSet:
    return load_map(paths, order, options, digests)[0]


def load_map(
    paths: list[str], order: int, options: ImageOptions, digests: list[str] | None = None
) -> tuple[CoefficientSet, EnvironmentMap]:
    """The whole map in memory, and its coefficients from those same texels: its lights taken
    out, and what is left projected (turned by --rotate texel by texel, where asked)."""
    if any(is_coefficient_file(p) for p in paths):
        raise ShgenError("this needs the map's texels: give the image (or six face images), not a coefficient file")
    environment, images = load_environment(paths, options)
    choice = None
    if options.lights != 0:
        choice = choose_lights(environment, order, options.lights)
        values, residual = choice.coefficients, choice.extraction.residual
    else:
        values, residual = np.zeros(0), environment
    if options.rotate is not None or options.lights == 0:
        values = project_turned(residual, order, options.rotate or Rotation(0.0, 0.0, 0.0))
    grid = Grid.of(environment)
    layout = "faces" if len(paths) == 6 else plan_single_image(*images[0].pixels.shape[:2], options.layout).layout
    projected = _Projected(values, grid, layout, {image.encoding for image in images})
    found = digests if digests is not None else [file_sha256(Path(p)) for p in paths]
    coefficients = _coefficient_set(paths, order, projected, found, choice)
    if options.rotate is not None:  # the lights turn with the map (their coefficients already have)
        coefficients = replace(coefficients, lights=turned_lights(coefficients.lights, options.rotate))
    return coefficients, environment


def turned(coefficients: CoefficientSet, rotation: Rotation) -> CoefficientSet:
    """A coefficient set of the environment turned by the rotation: exact SH rotation."""
    values = rotated_coefficients(coefficients.values, rotation)
    return replace(coefficients, values=values, lights=turned_lights(coefficients.lights, rotation))
