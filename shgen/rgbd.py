"""RGBD PNGs, EXT_lights_image_based's HDR images: 8-bit RGBA whose colour, decoded as
Babylon.js decodes it (helperFunctions.fx fromRGBD: rgb^2.2 / a), is the linear radiance.

The divisor a = A / 255 is the largest A (at most 255) with max(rgb) A / 255 <= 1, as Babylon's
toRGBD chooses it, so the brightest channel uses the whole 8-bit range: radiance up to 255 is
kept, brighter is clipped (`clipped` counts it). The PNG is written here, unfiltered rows in
one zlib stream at a fixed level, so that the same pixels give the same bytes (with the same
zlib: another build of it may deflate differently).
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

GAMMA = 2.2  # Babylon's LinearEncodePowerApprox, unless an engine asks for exact sRGB
RGBD_RANGE = 255.0


def encoded(radiance: np.ndarray) -> np.ndarray:
    """(H, W, 4) uint8 RGBD of (H, W, 3) linear radiance (negative taken as 0)."""
    colour = np.maximum(np.asarray(radiance, dtype=np.float64), 0.0)
    brightest = np.maximum(colour.max(axis=-1), 1e-7)
    divisor = np.clip(np.floor(RGBD_RANGE / brightest), 1.0, 255.0)
    scaled = np.clip(colour * (divisor / 255.0)[..., None], 0.0, 1.0) ** (1.0 / GAMMA)
    rgb = np.round(scaled * 255.0)
    return np.concatenate([rgb, divisor[..., None]], axis=-1).astype(np.uint8)


def clipped(radiance: np.ndarray) -> int:
    """How many texels are brighter than RGBD keeps."""
    return int((np.asarray(radiance).max(axis=-1) > RGBD_RANGE).sum())


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(rgba: np.ndarray) -> bytes:
    """An 8-bit RGBA PNG of (H, W, 4) uint8 pixels, top row first, no ancillary chunks."""
    height, width = rgba.shape[:2]
    rows = np.concatenate([np.zeros((height, 1), np.uint8), np.ascontiguousarray(rgba).reshape(height, -1)], axis=1)
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)  # 8 bits, RGBA, deflate, no filter, no interlace
    return (
        b"\x89PNG\r\n\x1a\n"
        + _chunk(b"IHDR", header)
        + _chunk(b"IDAT", zlib.compress(rows.tobytes(), 9))
        + _chunk(b"IEND", b"")
    )
