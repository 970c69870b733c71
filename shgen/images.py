"""Reading images with OpenImageIO into linear float32 RGB, a strip of rows at a time.

Colour is found by channel name, never by position: R, G, B (or Y as grey) of the file's
default layer, or of the layer `--layer` names. The display window is what maps to the
sphere. A truncated or corrupt file is refused with one line, and the decoders' own messages
are kept off stderr.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from shgen.chromaticity import (
    REC709,
    check_chromaticities,
    from_luminance_chroma,
    is_rec709,
    luminance_weights,
    oriented,
    radiance_orientation,
    to_rec709,
)
from shgen.diagnostics import warn
from shgen.errors import ShgenError
from shgen.reading import blocks, check_regular

COLORSPACES = ("auto", "linear", "srgb")
NONFINITE_POLICIES = ("error", "zero", "clamp")
NEGATIVE_POLICIES = ("keep", "clamp")
MAX_PIXELS = 16384 * 8192  # the largest common equirect map; --max-pixels raises it
STRIP_BYTES = 1 << 25  # decoded float32 RGB per strip: bounds the memory of a read
# Strips start on multiples of this many rows where they can: the row blocks that EXR
# compressors decode together (16, 32 or 256 rows) are then each decoded once.
STRIP_ALIGNMENT = 256

# Colour-space names OpenImageIO reports for linear data ("lin_rec709_scene", "linear", ...).
_LINEAR_NAMES = {"raw", "acescg", "aces2065-1", "scene_linear"}


def _is_linear_name(name: str) -> bool:
    return name.startswith("lin") or "linear" in name or name in _LINEAR_NAMES


class BackgroundHash:
    """file_sha256 in a second thread (hashlib releases the GIL) while the file is decoded and
    projected; `.result()` waits for it and raises what it raised."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._digest: str | None = None
        self._error: ShgenError | None = None
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        try:
            self._digest = file_sha256(self.path)
        except ShgenError as error:
            self._error = error

    def result(self) -> str:
        self._thread.join()
        if self._error is not None:
            raise self._error
        assert self._digest is not None
        return self._digest


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    for block in blocks(path):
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


@contextlib.contextmanager
def _decoder_messages() -> Iterator[None]:
    """Keep what the C decoders print themselves (libpng's 'libpng error: ...') off stderr:
    shgen reports a failure in its own single line."""
    sink = os.open(os.devnull, os.O_WRONLY)
    saved = os.dup(2)
    os.dup2(sink, 2)
    try:
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(sink)


def _first_line(message: str) -> str:
    lines = [line for line in str(message).splitlines() if line.strip()]
    return lines[0] if lines else "unknown error"


class Picked(NamedTuple):
    """Where the colour is: a subimage, a layer name, and the indices of R, G, B, of Y alone
    (grey), or of Y, RY, BY (OpenEXR's luminance and chroma)."""

    subimage: int
    layer: str
    channels: tuple[int, ...]
    luminance_chroma: bool = False

    @property
    def grey(self) -> bool:
        return len(self.channels) == 1


def _split_name(name: str) -> tuple[str, str]:
    layer, _, channel = name.rpartition(".")
    return layer, channel.upper()


def _colour_layers(subimage: int, part: str, names: tuple[str, ...]) -> list[Picked]:
    """Every layer of one subimage that has R, G, B or Y, named 'part.layer' where both exist."""
    by_layer: dict[str, dict[str, int]] = {}
    for index, name in enumerate(names):
        layer, channel = _split_name(name)
        by_layer.setdefault(layer, {}).setdefault(channel, index)
    found = []
    for layer, channels in by_layer.items():
        label = ".".join(part for part in (part, layer) if part)
        if all(c in channels for c in "RGB"):
            found.append(Picked(subimage, label, (channels["R"], channels["G"], channels["B"])))
        elif all(c in channels for c in ("Y", "RY", "BY")):
            found.append(Picked(subimage, label, (channels["Y"], channels["RY"], channels["BY"]), True))
        elif "Y" in channels:
            found.append(Picked(subimage, label, (channels["Y"],)))
    return found


def pick_channels(specs: list[tuple[str, tuple[str, ...]]], layer: str | None, where: str) -> Picked:
    """The colour channels to read, from each subimage's (name, channel names)."""
    candidates = [picked for k, (part, names) in enumerate(specs) for picked in _colour_layers(k, part, names)]
    if layer is not None:
        chosen = [picked for picked in candidates if picked.layer == layer]
        if chosen:
            return chosen[0]
        listing = ", ".join(repr(p.layer) for p in candidates) or "none"
        raise ShgenError(f"{where}: no layer {layer!r} with R, G, B or Y channels; the layers with colour: {listing}")
    if not candidates:
        channels = ", ".join(repr(name) for _, names in specs for name in names)[:300] or "none"
        raise ShgenError(f"{where}: no colour channels (R, G, B or Y); the file has: {channels}")
    default = [p for p in candidates if p.subimage == 0 and p.layer == ""]
    if default:
        return default[0]
    if len(candidates) == 1:
        return candidates[0]
    listing = ", ".join(repr(p.layer) for p in candidates)
    raise ShgenError(f"{where}: several layers have colour ({listing}); choose one with --layer NAME")


class ImageReader:
    """An open image: its display window as linear RGB rows, read a strip at a time."""

    def __init__(self, path: Path, colorspace: str = "auto", layer: str | None = None, max_pixels: int = MAX_PIXELS):
        self.path = path
        oiio = _import_oiio()
        self._oiio = oiio
        self._turned: np.ndarray | None = None
        check_regular(path)
        with _decoder_messages():
            self._input = oiio.ImageInput.open(str(path))
        if self._input is None:
            raise ShgenError(f"{path}: cannot read image: {_first_line(oiio.geterror())}")
        try:
            self._inspect(colorspace, layer, max_pixels)
        except BaseException:
            self.close()
            raise

    def _inspect(self, colorspace: str, layer: str | None, max_pixels: int) -> None:
        oiio, source = self._oiio, self._input
        specs = []
        while True:
            spec = source.spec()
            specs.append((str(spec.getattribute("oiio:subimagename") or ""), tuple(spec.channelnames)))
            if not source.seek_subimage(len(specs), 0):
                source.geterror()  # seeking past the last subimage is how its count is found
                break
        self.picked = pick_channels(specs, layer, str(self.path))
        source.seek_subimage(self.picked.subimage, 0)
        spec = source.spec()
        self._data = (spec.x, spec.y, spec.width, spec.height)
        full = (spec.full_x, spec.full_y, spec.full_width, spec.full_height)
        self._display = full if full[2] > 0 and full[3] > 0 else self._data
        x, y, w, h = self._display
        dx, dy, dw, dh = self._data
        if w <= 0 or h <= 0:
            raise ShgenError(f"{self.path}: image has no pixels ({w}x{h})")
        if dx > x or dy > y or dx + dw < x + w or dy + dh < y + h:
            raise ShgenError(
                f"{self.path}: the data window ({dw}x{dh} at {dx},{dy}) does not cover the display window"
                f" ({w}x{h} at {x},{y}), so part of the sphere has no pixels; crop the display window to the"
                " data or fill the image"
            )
        if w * h > max_pixels:
            raise ShgenError(f"{self.path}: {w}x{h} is {w * h} pixels, more than --max-pixels {max_pixels}")
        self._colour(spec)
        self.orientation = self._orientation(spec)
        if self.orientation != 1 and self._display != self._data:
            raise ShgenError(f"{self.path}: an image turned by its Orientation must have no data window of its own")
        if self.orientation >= 5:  # stored columns are displayed rows
            w, h = h, w
        if dw * dh > max_pixels:  # the decoder reads whole data-window rows: they are what costs
            raise ShgenError(
                f"{self.path}: its data window {dw}x{dh} is {dw * dh} pixels, more than --max-pixels {max_pixels}"
                f" (the display window is {w}x{h})"
            )
        self.width, self.height = w, h
        formats = {spec.channelformat(index).basetype for index in self.picked.channels}
        is_float = bool(formats & {oiio.FLOAT, oiio.HALF, oiio.DOUBLE})
        if is_float and colorspace != "auto":
            warn(f"{self.path}: --colorspace {colorspace} has no effect: floating-point images are linear")
        self.encoding = "float" if is_float else self._integer_encoding(spec, colorspace)

    def _colour(self, spec: object) -> None:
        """The matrix to Rec. 709 and the luminance weights, from the file's chromaticities."""
        stored = spec.getattribute("chromaticities")  # type: ignore[attr-defined]
        try:
            chromaticities = REC709 if stored is None else check_chromaticities(stored)
        except (ValueError, TypeError) as error:
            raise ShgenError(f"{self.path}: its chromaticities cannot be used: {error}") from None
        self._to_rec709 = None if is_rec709(chromaticities) else to_rec709(chromaticities)
        self._weights = luminance_weights(chromaticities)

    def _orientation(self, spec: object) -> int:
        """1 to 8, as EXIF counts them: how the stored rows are turned for display."""
        reported = spec.get_int_attribute("Orientation", 1)  # type: ignore[attr-defined]
        if not 1 <= reported <= 8:
            raise ShgenError(f"{self.path}: its Orientation {reported} is none of EXIF's 1 to 8")
        return radiance_orientation(reported) if self._input.format_name() == "hdr" else reported

    @staticmethod
    def _integer_encoding(spec: object, colorspace: str) -> str:
        if colorspace != "auto":
            return colorspace
        declared = str(spec.get_string_attribute("oiio:ColorSpace", "")).strip().lower()  # type: ignore[attr-defined]
        gamma = spec.get_float_attribute("oiio:Gamma", 0.0)  # type: ignore[attr-defined]
        return "linear" if _is_linear_name(declared) or gamma == 1.0 else "srgb"

    def rows(self, start: int, stop: int) -> np.ndarray:
        """Display rows start..stop as (rows, width, 3) linear float32, in Rec. 709 primaries."""
        if self.orientation == 1:
            return self._linear(self._stored_rows(start, stop))
        if self._turned is None:  # the whole image, once: a turn mixes every stored row
            self._turned = oriented(self._stored_rows(0, self._display[3]), self.orientation)
        return self._linear(self._turned[start:stop])

    def _linear(self, picked: np.ndarray) -> np.ndarray:
        """The picked channels decoded (sRGB), made RGB (grey, luminance and chroma) and taken
        to Rec. 709's primaries."""
        if self.encoding == "srgb":  # a few rows at a time: the curve works in float64
            decoded = np.empty(picked.shape, dtype=np.float32)
            step = max(1, (1 << 18) // max(1, picked.shape[1]))
            for top in range(0, len(picked), step):
                decoded[top : top + step] = srgb_to_linear(picked[top : top + step])
            picked = decoded
        if self.picked.grey:
            picked = np.repeat(picked, 3, axis=2)
        elif self.picked.luminance_chroma:
            picked = from_luminance_chroma(picked.astype(np.float64), self._weights)
        if self._to_rec709 is not None:
            picked = picked.astype(np.float64) @ self._to_rec709.T
        return np.ascontiguousarray(picked, dtype=np.float32)

    def _stored_rows(self, start: int, stop: int) -> np.ndarray:
        """Stored rows start..stop of the display window: the picked channels, as stored."""
        x, y, _, _ = self._display
        dx = self._data[0]
        first, last = min(self.picked.channels), max(self.picked.channels) + 1
        with _decoder_messages():
            pixels = self._input.read_scanlines(
                self.picked.subimage, 0, y + start, y + stop, 0, first, last, self._oiio.FLOAT
            )
            failed = self._input.has_error
            message = self._input.geterror() if failed else ""
        if pixels is None or failed or not isinstance(pixels, np.ndarray):
            raise ShgenError(f"{self.path}: the file is truncated or corrupt: {_first_line(message)}")
        pixels = np.asarray(pixels, dtype=np.float32).reshape(stop - start, -1, last - first)
        columns = slice(x - dx, x - dx + self._display[2])
        picked = [index - first for index in self.picked.channels]
        if picked == list(range(picked[0], picked[0] + len(picked))):
            return pixels[:, columns, picked[0] : picked[0] + len(picked)]  # a view: no copy
        return pixels[:, columns, picked]

    def strips(self, strip_bytes: int = STRIP_BYTES) -> Iterator[tuple[int, np.ndarray]]:
        """(first row, rows) over the whole display window, a few MiB at a time."""
        step = max(1, strip_bytes // (12 * max(self.width, self._data[2])))
        if step >= STRIP_ALIGNMENT:
            step -= step % STRIP_ALIGNMENT
        for start in range(0, self.height, step):
            yield start, self.rows(start, min(start + step, self.height))

    def close(self) -> None:
        if self._input is not None:
            with _decoder_messages():
                self._input.close()
            self._input = None

    def __enter__(self) -> ImageReader:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()


@dataclass(frozen=True)
class Image:
    """One decoded image: pixels are (rows, columns, 3) linear RGB, top row first."""

    pixels: np.ndarray
    encoding: str  # "float" (used as stored), "linear" or "srgb" (decoded from integers)


def read_image(path: Path, colorspace: str = "auto", layer: str | None = None, max_pixels: int = MAX_PIXELS) -> Image:
    """Read one whole image file as linear RGB."""
    with ImageReader(path, colorspace, layer, max_pixels) as reader:
        pixels = np.empty((reader.height, reader.width, 3), dtype=np.float32)
        for start, rows in reader.strips():
            pixels[start : start + len(rows)] = rows
        encoding = reader.encoding
    return Image(pixels=pixels, encoding=encoding)  # the file's digest is taken where it is recorded


class TexelCheck:
    """NaN/Inf and negative texels of one image, found strip by strip: NaN/Inf are refused
    (naming how many and the first) or replaced; negatives are kept with a warning that says
    how many and where, or clamped to zero."""

    def __init__(self, where: str, nonfinite: str, negative: str, ceiling: float | None = None) -> None:
        self.where, self.nonfinite, self.negative = where, nonfinite, negative
        self.ceiling = ceiling  # the largest finite value, for --nonfinite clamp
        self.bad = 0
        self.first_bad: tuple[int, int] | None = None
        self.negatives = 0
        self.lowest: tuple[float, int, int] | None = None

    def apply(self, top: int, pixels: np.ndarray) -> np.ndarray:
        if not pixels.size:
            return pixels
        lowest, highest = float(pixels.min()), float(pixels.max())
        finite = bool(np.isfinite(lowest) and np.isfinite(highest))
        if finite and lowest >= 0.0:
            return pixels  # the common case, in two passes: no NaN, no infinity, nothing negative
        if not finite:
            pixels = self._nonfinite(top, pixels)
        # Comparisons with NaN are quietly false. A NaN left here (--nonfinite error) ends in a
        # refusal at finish(), so the lowest value found beside it is never reported.
        rows = np.flatnonzero((pixels < 0.0).any(axis=(1, 2)))  # only these rows need a closer look
        if rows.size:
            flat = pixels[rows].reshape(-1, 3)
            per_texel = np.minimum(np.minimum(flat[:, 0], flat[:, 1]), flat[:, 2])
            self.negatives += int(np.count_nonzero(per_texel < 0.0))
            index = int(np.argmin(per_texel))
            value = float(per_texel[index])
            width = pixels.shape[1]
            if self.lowest is None or value < self.lowest[0]:
                self.lowest = (value, top + int(rows[index // width]), index % width)
            if self.negative == "clamp":
                pixels = np.maximum(pixels, 0.0)
        return pixels

    def _nonfinite(self, top: int, pixels: np.ndarray) -> np.ndarray:
        bad = ~np.isfinite(pixels)
        rows = bad.any(axis=-1)
        self.bad += int(np.count_nonzero(rows))
        if self.first_bad is None:
            row, column = (int(i) for i in np.argwhere(rows)[0])
            self.first_bad = (top + row, column)
        # Under --nonfinite error the map is refused once every strip is counted (finish); until
        # then its bad texels read as 0, so no arithmetic on them speaks before the refusal.
        fixed = pixels.copy()
        fixed[np.isnan(pixels) | np.isneginf(pixels)] = 0.0
        fixed[np.isposinf(pixels)] = (self.ceiling or 0.0) if self.nonfinite == "clamp" else 0.0
        return fixed

    def finish(self) -> None:
        if self.bad and self.nonfinite == "error":
            assert self.first_bad is not None
            raise ShgenError(
                f"{self.where}: {self.bad} texel(s) are NaN or infinite, the first at row {self.first_bad[0]},"
                f" column {self.first_bad[1]}; use --nonfinite zero or --nonfinite clamp to accept them"
            )
        if self.negatives and self.lowest is not None:
            verdict = "clamped to 0" if self.negative == "clamp" else "kept (--negative clamp sets them to 0)"
            value, row, column = self.lowest
            warn(
                f"{self.where}: {self.negatives} texel(s) have negative values, the lowest {value:.4g}"
                f" at row {row}, column {column}; {verdict}"
            )


def largest_finite(reader: ImageReader) -> float:
    """The largest finite texel value of an image (what --nonfinite clamp puts for +Inf)."""
    largest = 0.0
    for _, rows in reader.strips():
        finite = rows[np.isfinite(rows)]
        if finite.size:
            largest = max(largest, float(finite.max()))
    return largest


def checked_pixels(pixels: np.ndarray, where: str, nonfinite: str, negative: str) -> np.ndarray:
    """The texel checks over a whole image at once."""
    ceiling = None
    if nonfinite == "clamp" and np.isposinf(pixels).any():
        finite = pixels[np.isfinite(pixels)]
        ceiling = float(finite.max()) if finite.size else 0.0
    check = TexelCheck(where, nonfinite, negative, ceiling)
    fixed = check.apply(0, pixels)
    check.finish()
    return fixed
