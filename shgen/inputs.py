"""From the command line's INPUT... to radiance coefficients: images are projected, files read."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shgen import projection
from shgen.coefficients import CoefficientSet, SourceFile, read_coefficient_file
from shgen.diagnostics import warn
from shgen.errors import ShgenError
from shgen.images import (
    COLORSPACES,
    NEGATIVE_POLICIES,
    NONFINITE_POLICIES,
    Image,
    file_sha256,
    handle_negative,
    handle_nonfinite,
    read_image,
)
from shgen.layouts import (
    FACE_NAMES,
    LAYOUTS,
    CubeMap,
    EnvironmentMap,
    Equirect,
    assemble_faces,
    split_single_image,
)
from shgen.optionset import Option, OptionSet, option

DEFAULT_ORDER = 3


@dataclass(frozen=True)
class ImageOptions(OptionSet):
    """How the input images are read."""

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

    def checked(self, pixels: np.ndarray, where: str) -> np.ndarray:
        return handle_negative(handle_nonfinite(pixels, self.nonfinite, where), self.negative, where)


def is_coefficient_file(path: str) -> bool:
    return Path(path).suffix.lower() == ".json"


def load_environment(paths: list[str], options: ImageOptions) -> tuple[EnvironmentMap, list[Image]]:
    images = [read_image(Path(p), options.colorspace) for p in paths]
    if len(images) == 1:
        pixels = options.checked(images[0].pixels, paths[0])
        return split_single_image(pixels, options.layout), images
    if options.layout not in ("auto", "faces"):
        raise ShgenError(f"--layout {options.layout} takes one image; six face images need --layout faces or auto")
    faces = [
        options.checked(image.pixels, f"{path} ({name})")
        for image, path, name in zip(images, paths, FACE_NAMES, strict=False)
    ]
    return assemble_faces(faces, paths), images


def layout_name(environment: EnvironmentMap, options: ImageOptions, count: int) -> str:
    if isinstance(environment, Equirect):
        return "equirect"
    if count == 6:
        return "faces"
    return options.layout if options.layout != "auto" else "cube"


def check_resolution(environment: EnvironmentMap, order: int, where: str) -> None:
    """Warn when the texel grid is too coarse for the order, with the error to expect: how far
    the basis is from orthonormal when summed over this grid."""
    if isinstance(environment, Equirect):
        texels = environment.pixels.shape[0] * environment.pixels.shape[1]
        small_face = False
    else:
        texels = 6 * environment.size**2
        small_face = environment.size < order - 1
    if texels >= 4 * order * order and not small_face:
        return
    defect = projection.orthogonality_defect(environment, order)
    reason = (
        f"a {texels // 6 and int(np.sqrt(texels // 6))}-texel-wide face is smaller than band {order - 1}"
        if small_face
        else (f"{texels} texels for {order * order} coefficients (fewer than 4 each)")
    )
    warn(f"{where}: {reason}: expect coefficient errors of about {defect:.2g} of a unit basis function")


def load_coefficients(paths: list[str], order: int | None, options: ImageOptions) -> CoefficientSet:
    """Coefficients of the given order (default 3, or a coefficient file's own order)."""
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
        stored = read_coefficient_file(path, file_sha256(path), paths[0])
        return stored if order is None else stored.truncated(order)
    if len(paths) not in (1, 6):
        raise ShgenError(f"expected one image or six cube faces (+X -X +Y -Y +Z -Z), got {len(paths)} files")
    order = DEFAULT_ORDER if order is None else order
    environment, images = load_environment(paths, options)
    try:
        values = projection.project(environment, order)
    except ValueError as error:
        raise ShgenError(str(error)) from None
    check_resolution(environment, order, " ".join(paths) if len(paths) == 1 else "the cube faces")
    details: dict[str, object] = {
        "layout": layout_name(environment, options, len(paths)),
        "encoding": sorted({image.encoding for image in images}),
    }
    if isinstance(environment, CubeMap):
        details["face_size"] = environment.size
    else:
        details["size"] = [int(environment.pixels.shape[1]), int(environment.pixels.shape[0])]
    sources = tuple(SourceFile(p, image.sha256) for p, image in zip(paths, images, strict=True))
    return CoefficientSet(order, values, sources, details)
