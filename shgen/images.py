"""Reading images with OpenImageIO into linear float32 RGB arrays."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shgen.diagnostics import warn
from shgen.errors import ShgenError

COLORSPACES = ("auto", "linear", "srgb")
NONFINITE_POLICIES = ("error", "zero", "clamp")
NEGATIVE_POLICIES = ("keep", "clamp")

# Colour-space names OpenImageIO reports for linear data ("lin_rec709_scene", "linear", ...).
_LINEAR_NAMES = {"raw", "acescg", "aces2065-1", "scene_linear"}


def _is_linear_name(name: str) -> bool:
    return name.startswith("lin") or "linear" in name or name in _LINEAR_NAMES


@dataclass(frozen=True)
class Image:
    """One decoded image: pixels are (rows, columns, 3) linear RGB, top row first."""

    pixels: np.ndarray
    sha256: str
    encoding: str  # "float" (used as stored), "linear" or "srgb" (decoded from integers)


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def srgb_to_linear(values: np.ndarray) -> np.ndarray:
    """The IEC 61966-2-1 sRGB decoding curve."""
    values = values.astype(np.float64)
    low = values / 12.92
    high = ((values + 0.055) / 1.055) ** 2.4
    return np.where(values <= 0.04045, low, high).astype(np.float32)


def _import_oiio():
    try:
        import OpenImageIO as oiio
    except ImportError as error:  # pragma: no cover - depends on the installation
        raise ShgenError(f"OpenImageIO is not installed (pip install OpenImageIO): {error}") from None
    return oiio


def _decide_encoding(spec: object, is_float: bool, colorspace: str) -> str:
    if is_float:
        return "float"
    if colorspace != "auto":
        return colorspace
    declared = str(spec.get_string_attribute("oiio:ColorSpace", "")).strip().lower()  # type: ignore[attr-defined]
    gamma = spec.get_float_attribute("oiio:Gamma", 0.0)  # type: ignore[attr-defined]
    if _is_linear_name(declared) or gamma == 1.0:
        return "linear"
    return "srgb"


def read_image(path: Path, colorspace: str = "auto") -> Image:
    """Read one image file as linear RGB. Integer files are sRGB-decoded unless declared linear."""
    oiio = _import_oiio()
    if not path.exists():
        raise ShgenError(f"{path}: no such file")
    if not path.is_file():
        raise ShgenError(f"{path}: not a file")
    source = oiio.ImageInput.open(str(path))
    if source is None:
        raise ShgenError(f"{path}: cannot read image: {_first_line(oiio.geterror())}")
    try:
        spec = source.spec()
        if spec.width <= 0 or spec.height <= 0:
            raise ShgenError(f"{path}: image has no pixels ({spec.width}x{spec.height})")
        is_float = spec.format.basetype in (oiio.FLOAT, oiio.HALF, oiio.DOUBLE)
        pixels = source.read_image(0, 0, 0, spec.nchannels, oiio.FLOAT)
        if pixels is None or not isinstance(pixels, np.ndarray):
            raise ShgenError(f"{path}: cannot decode image: {_first_line(source.geterror())}")
    finally:
        source.close()
    pixels = np.asarray(pixels, dtype=np.float32).reshape(spec.height, spec.width, spec.nchannels)
    rgb = _to_rgb(pixels, spec.nchannels)
    encoding = _decide_encoding(spec, is_float, colorspace)
    if encoding == "srgb":
        rgb = srgb_to_linear(rgb)
    return Image(pixels=np.ascontiguousarray(rgb), sha256=file_sha256(path), encoding=encoding)


def _to_rgb(pixels: np.ndarray, channels: int) -> np.ndarray:
    if channels >= 3:
        return pixels[:, :, :3]  # alpha and extra channels are ignored
    grey = pixels[:, :, :1]  # luminance, or luminance + alpha
    return np.repeat(grey, 3, axis=2)


def _first_line(message: str) -> str:
    lines = [line for line in str(message).splitlines() if line.strip()]
    return lines[0] if lines else "unknown error"


def handle_nonfinite(pixels: np.ndarray, policy: str, where: str) -> np.ndarray:
    """Refuse NaN/Inf texels (naming how many and the first), or replace them by zero or clamp."""
    bad = ~np.isfinite(pixels)
    count = int(np.count_nonzero(bad.any(axis=-1)))
    if count == 0:
        return pixels
    if policy == "error":
        first = tuple(int(i) for i in np.argwhere(bad.any(axis=-1))[0])
        position = ", ".join(f"{axis} {index}" for axis, index in zip(("row", "column"), first, strict=True))
        raise ShgenError(
            f"{where}: {count} texel(s) are NaN or infinite, the first at {position};"
            " use --nonfinite zero or --nonfinite clamp to accept them"
        )
    fixed = pixels.astype(np.float32, copy=True)
    if policy == "zero":
        fixed[bad] = 0.0
    else:  # clamp: +Inf to the largest finite value of the image, -Inf and NaN to zero
        finite = pixels[np.isfinite(pixels)]
        ceiling = float(finite.max()) if finite.size else 0.0
        fixed[np.isposinf(pixels)] = ceiling
        fixed[np.isnan(pixels) | np.isneginf(pixels)] = 0.0
    return fixed


def handle_negative(pixels: np.ndarray, policy: str, where: str) -> np.ndarray:
    """Negative radiance is unphysical but can be real data (a denoiser's undershoot): it is kept
    with a warning that says how much and where, or clamped to zero on request."""
    negative = pixels < 0.0
    count = int(np.count_nonzero(negative.any(axis=-1)))
    if count == 0:
        return pixels
    lowest = np.unravel_index(int(np.argmin(pixels)), pixels.shape)
    verdict = "clamped to 0" if policy == "clamp" else "kept (--negative clamp sets them to 0)"
    warn(
        f"{where}: {count} texel(s) have negative values, the lowest {float(pixels[lowest]):.4g}"
        f" at row {lowest[0]}, column {lowest[1]}; {verdict}"
    )
    return np.maximum(pixels, 0.0) if policy == "clamp" else pixels
