"""RGBD texels and PNGs (shgen.rgbd) against Babylon.js's own definition of RGBD, written out
here from its helperFunctions.fx (toRGBD: D = clamp(floor(max(255 / max(rgb, 1e-7), 1)) / 255,
0, 1), rgb = (colour D)^(1/2.2) clamped to [0, 1]; fromRGBD: rgb^2.2 / D), and the PNG read back
by OpenImageIO, chunk by chunk as the PNG specification lays them out."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest

from shgen.rgbd import clipped, encoded, png


def _babylon_to_rgbd(colour: np.ndarray) -> np.ndarray:
    colour = np.maximum(colour.astype(np.float64), 0.0)
    brightest = np.maximum(colour.max(axis=-1), 1e-7)
    d = np.clip(np.floor(np.maximum(255.0 / brightest, 1.0)) / 255.0, 0.0, 1.0)
    rgb = np.clip((colour * d[..., None]) ** (1.0 / 2.2), 0.0, 1.0)
    return np.concatenate([np.round(rgb * 255.0), np.round(d * 255.0)[..., None]], axis=-1)


def _from_rgbd(texels: np.ndarray) -> np.ndarray:
    values = texels.astype(np.float64) / 255.0
    return values[..., :3] ** 2.2 / values[..., 3:]


COLOURS = np.array(
    [
        [[1.0, 0.5, 0.25], [0.0, 0.0, 0.0], [254.9, 3.0, 0.1], [255.0, 255.0, 255.0]],
        [[1000.0, 10.0, 1.0], [300.0, 0.0, 0.0], [-5.0, 2.0, 0.5], [1e-9, 2e-9, 0.0]],
    ]
)


def test_texels_are_babylons_rgbd() -> None:
    rng = np.random.default_rng(17)
    random = (rng.random((8, 8, 3)) ** 3 * rng.choice([0.01, 1.0, 50.0, 250.0], size=(8, 8, 1))).astype(np.float64)
    for colours in (COLOURS, random):
        texels = encoded(colours)
        assert texels.dtype == np.uint8 and texels.shape == (*colours.shape[:2], 4)
        np.testing.assert_array_equal(texels, _babylon_to_rgbd(colours))
    assert encoded(COLOURS)[0, 0, 3] == 255  # a brightest channel of exactly 1 keeps the whole range
    assert list(encoded(COLOURS)[1, 0]) == [255, 59, 21, 1]  # beyond 255: the smallest divisor, red clipped


def test_texels_decode_back_within_eight_bits() -> None:
    colours = np.random.default_rng(19).random((16, 16, 3)) * 200.0
    decoded = _from_rgbd(encoded(colours))
    brightest = colours.max(axis=-1, keepdims=True)
    assert np.all(np.abs(decoded - colours) <= 0.012 * brightest + 1e-9)


def test_a_float32_map_encodes_as_its_float64_value() -> None:
    colours = (np.random.default_rng(23).random((32, 32, 3)) * 100.0).astype(np.float32)
    assert np.array_equal(encoded(colours), encoded(colours.astype(np.float64)))


def test_clipped_counts_the_texels_brighter_than_255() -> None:
    cube = np.zeros((6, 4, 4, 3))
    cube[0, 0, 0] = [255.0, 255.0, 255.0]  # exactly the range: kept
    cube[1, 2, 3] = [0.0, 255.5, 0.0]
    cube[5, 3, 3] = [1e4, 1e4, 1e4]
    cube[2, 1, 1] = [300.0, 0.0, 300.0]
    assert clipped(cube) == 3
    assert clipped(cube[1]) == 1 and clipped(cube[3]) == 0


@pytest.mark.parametrize(("height", "width"), [(1, 1), (3, 5), (16, 16)])
def test_the_png_reads_back_as_its_pixels(tmp_path: Path, height: int, width: int) -> None:
    rgba = np.random.default_rng(height * width).integers(0, 256, size=(height, width, 4), dtype=np.uint8)
    data = png(rgba)
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    chunks, at = [], 8
    while at < len(data):
        (length,) = struct.unpack(">I", data[at : at + 4])
        kind, body = data[at + 4 : at + 8], data[at + 8 : at + 8 + length]
        (crc,) = struct.unpack(">I", data[at + 8 + length : at + 12 + length])
        assert crc == zlib.crc32(kind + body)
        chunks.append((kind, body))
        at += 12 + length
    assert [kind for kind, _ in chunks] == [b"IHDR", b"IDAT", b"IEND"] and chunks[2][1] == b""
    assert chunks[0][1] == struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    rows = zlib.decompress(chunks[1][1])
    assert chunks[1][1] == zlib.compress(rows, 9)  # the fixed level: the same pixels, the same bytes
    path = tmp_path / "t.png"
    path.write_bytes(data)
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)  # the texels as stored, not premultiplied
    reader = oiio.ImageInput.open(str(path), config)
    read = reader.read_image(0, 0, 0, 4, oiio.UINT8)
    reader.close()
    np.testing.assert_array_equal(read, rgba)
