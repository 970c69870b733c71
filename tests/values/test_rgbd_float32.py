"""RGBD of float32 radiance (what the specular cube's mips are) is worked in float64, texel for
texel as Babylon's toRGBD defines it (D = clamp(floor(255 / max(rgb, 1e-7)), 1, 255), rgb =
round(255 (colour D / 255)^(1/2.2))), written out here: the float32 arithmetic would round some
texels the other way."""

from __future__ import annotations

import numpy as np

from shgen.rgbd import encoded


def _to_rgbd(colour: np.ndarray) -> np.ndarray:
    colour = np.maximum(colour.astype(np.float64), 0.0)
    divisor = np.clip(np.floor(255.0 / np.maximum(colour.max(axis=-1), 1e-7)), 1.0, 255.0)
    rgb = np.round(np.clip(colour * (divisor / 255.0)[..., None], 0.0, 1.0) ** (1.0 / 2.2) * 255.0)
    return np.concatenate([rgb, divisor[..., None]], axis=-1).astype(np.uint8)


def test_float32_radiance_is_encoded_in_float64() -> None:
    radiance = np.random.default_rng(7).uniform(0.0, 300.0, (256, 256, 3)).astype(np.float32)
    radiance[:64] /= 1000.0  # dim texels: large divisors
    assert np.array_equal(encoded(radiance), _to_rgbd(radiance))
