"""Image files written by OpenImageIO for the reader's tests: chosen channel names, sample type
and windows (display and data), or several named parts."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shgen import images


def write_image(
    path: Path, pixels: np.ndarray, names: tuple[str, ...] = ("R", "G", "B"), basetype: str = "FLOAT", **window: int
) -> Path:
    """One image; `window` sets ImageSpec fields (x, y, full_x, full_width, ...)."""
    oiio = images._import_oiio()
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], getattr(oiio, basetype))
    spec.channelnames = names
    for key, value in window.items():
        setattr(spec, key, value)
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec)
    assert out.write_image(pixels)
    out.close()
    return path


def write_parts(path: Path, parts: list[tuple[str, np.ndarray]]) -> Path:
    """A multi-part EXR: one (part name, RGB pixels) per part."""
    oiio = images._import_oiio()
    specs = []
    for name, pixels in parts:
        spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], 3, oiio.FLOAT)
        spec.channelnames = ("R", "G", "B")
        spec.attribute("oiio:subimagename", name)
        specs.append(spec)
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), specs)
    for index, (_, pixels) in enumerate(parts):
        if index:
            assert out.open(str(path), specs[index], "AppendSubimage")
        assert out.write_image(pixels)
    out.close()
    return path
