"""The prefiltered specular cube of a small map, pinned: every mip of `specular_cube` on a
64 x 32 equirect with a bright spot, against tests/golden/values-specular.txt (refreshed only
by `pytest --update`), to 2e-6 of each mip's largest value (the float32 sums' last bits
depend on how many threads OpenBLAS splits a product over: 1e-7 of it). tests/test_gltf_light.py holds the filter
to its error bound against a brute-force sum; this pins the result inside that bound, so that
a change to the tree's centroids, its radii, which nodes it opens or the order of its sums
shows, though it stays within the bound."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shgen.layouts import Equirect
from shgen.specular import specular_cube

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
CLOSE = 2e-6  # of each mip's largest value

# Every STRIDE-th texel of each mip along both axes of each face.
STRIDES = (4, 2, 1)


def _map(height: int = 32) -> Equirect:
    v = (np.arange(height)[:, None] + 0.5) / height
    u = (np.arange(2 * height)[None, :] + 0.5) / (2 * height)
    channels = np.broadcast_arrays(0.2 + np.sin(3.0 * u) * v, 0.1 + u * u + 0.0 * v, 0.3 + 0.0 * u + v * v)
    pixels = np.stack(channels, axis=-1).astype(np.float32)
    spot = height // 32
    pixels[8 * spot : 10 * spot, 20 * spot : 23 * spot] = [40.0, 30.0, 20.0]  # a small bright source
    return Equirect(pixels)


def _text(mips: list[np.ndarray], strides: tuple[int, ...] = STRIDES) -> str:
    lines = []
    for number, (mip, stride) in enumerate(zip(mips, strides, strict=True)):
        lines.append(f"mip {number}: {mip.shape[1]} x {mip.shape[2]}, every {stride}")
        for face in range(6):
            for row in mip[face, ::stride, ::stride]:
                lines.append(" ".join(f"{v:.6e}" for v in row.reshape(-1)))
    return "\n".join(lines) + "\n"


def _check(request: pytest.FixtureRequest, name: str, mips: list[np.ndarray], strides: tuple[int, ...]) -> None:
    """The mips against the golden file's numbers, mip by mip (--update rewrites the file)."""
    path = GOLDEN / name
    if request.config.getoption("--update"):
        path.write_text(_text(mips, strides), encoding="utf-8")
    blocks = path.read_text(encoding="utf-8").split("mip ")[1:]
    assert len(blocks) == len(mips), name
    for number, (block, mip, stride) in enumerate(zip(blocks, mips, strides, strict=True)):
        header, *rows = block.strip().splitlines()
        assert header == f"{number}: {mip.shape[1]} x {mip.shape[2]}, every {stride}", (name, header)
        expected = np.array([[float(v) for v in row.split()] for row in rows])
        got = mip[:, ::stride, ::stride].reshape(expected.shape)
        scale = float(np.abs(expected).max())
        assert np.abs(got - expected).max() <= CLOSE * scale, (name, number, float(np.abs(got - expected).max()))


def test_the_specular_mips_of_a_small_map(request: pytest.FixtureRequest) -> None:
    mips = specular_cube(_map(), 64, np.eye(3))
    assert [m.shape for m in mips] == [(6, 64, 64, 3), (6, 32, 32, 3), (6, 16, 16, 3)]
    assert all(m.dtype == np.float32 for m in mips)
    _check(request, "values-specular.txt", mips, STRIDES)


def test_the_specular_mips_of_a_larger_cube(request: pytest.FixtureRequest) -> None:
    """At 128 the sharpest prefiltered mip (roughness 1/3) sums over the 128 cube, not the 32
    the rougher ones take."""
    mips = specular_cube(_map(), 128, np.eye(3))
    _check(request, "values-specular-128.txt", mips, (16, 8, 4, 2))


def test_the_specular_mips_of_a_map_twice_as_fine_as_the_cube(request: pytest.FixtureRequest) -> None:
    """A 256 x 128 map has 64 texels a quarter turn, twice a 32 cube's: the base cube is then
    box-filtered from the texels themselves, not supersampled."""
    mips = specular_cube(_map(128), 32, np.eye(3))
    _check(request, "values-specular-fine.txt", mips, (2, 1))


def test_a_black_map_has_black_mips() -> None:
    mips = specular_cube(Equirect(np.zeros((32, 64, 3), dtype=np.float32)), 32, np.eye(3))
    assert all(np.array_equal(m, np.zeros_like(m)) for m in mips)


def test_a_turned_frame_moves_the_texels_it_reads() -> None:
    """With frame = a quarter turn about +Y the mips hold P at the turned directions: mip 0's
    face +Z of the turned cube is the unturned cube's face +X, texel for texel (the turn maps
    one face onto the other)."""
    turn = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # +Z -> +X
    plain = specular_cube(_map(), 64, np.eye(3))
    turned = specular_cube(_map(), 64, turn)
    assert np.array_equal(turned[0][4], plain[0][0])
    np.testing.assert_allclose(turned[2][4], plain[2][0], rtol=2e-5)
