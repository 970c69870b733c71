"""Layouts, file formats and colour decoding: every path from a file to coefficients."""

from __future__ import annotations

import numpy as np
import OpenImageIO as oiio
import pytest
from conftest import write_exr

from shgen import sphere
from shgen.images import read_image, srgb_to_linear
from shgen.inputs import ImageOptions, load_coefficients, load_environment
from shgen.layouts import CubeMap, Equirect
from shgen.projection import basis_matrix

N = 16


def _face_pixels() -> list[np.ndarray]:
    """Each face texel holds its own direction (+ 2, to stay positive)."""
    return [(sphere.cube_face_directions(N, f) + 2.0).astype(np.float32) for f in range(6)]


def _cross(faces: list[np.ndarray], vertical: bool) -> np.ndarray:
    px, nx, py, ny, pz, nz = faces
    if vertical:  # 3 x 4: +Y / -X +Z +X / -Y / -Z turned 180 degrees
        image = np.zeros((4 * N, 3 * N, 3), np.float32)
        cells = {(0, 1): py, (1, 0): nx, (1, 1): pz, (1, 2): px, (2, 1): ny, (3, 1): nz[::-1, ::-1]}
    else:  # 4 x 3: row 1 = -X +Z +X -Z, +Y above +Z, -Y below +Z
        image = np.zeros((3 * N, 4 * N, 3), np.float32)
        cells = {(0, 1): py, (1, 0): nx, (1, 1): pz, (1, 2): px, (1, 3): nz, (2, 1): ny}
    for (row, column), face in cells.items():
        image[row * N : (row + 1) * N, column * N : (column + 1) * N] = face
    return image


@pytest.mark.parametrize("layout", ["hcross", "vcross", "hstrip", "vstrip", "faces"])
def test_cube_layouts_recover_each_face(tmp_path, layout: str) -> None:
    faces = _face_pixels()
    if layout == "faces":
        paths = [str(write_exr(tmp_path / f"face{k}.exr", face)) for k, face in enumerate(faces)]
    else:
        image = {
            "hcross": lambda: _cross(faces, vertical=False),
            "vcross": lambda: _cross(faces, vertical=True),
            "hstrip": lambda: np.concatenate(faces, axis=1),
            "vstrip": lambda: np.concatenate(faces, axis=0),
        }[layout]()
        paths = [str(write_exr(tmp_path / f"{layout}.exr", image))]
    for forced in ("auto", layout):
        environment, _ = load_environment(paths, ImageOptions(layout=forced))
        assert isinstance(environment, CubeMap)
        for k in range(6):
            np.testing.assert_allclose(environment.faces[k] - 2.0, sphere.cube_face_directions(N, k), atol=1e-6)


def test_equirect_and_cube_agree_on_a_smooth_map(tmp_path) -> None:
    order = 5
    weights = np.random.default_rng(7).normal(size=order * order)

    def field(d: np.ndarray) -> np.ndarray:
        value = basis_matrix(order, d.reshape(-1, 3)) @ weights
        return np.repeat(value.reshape(*d.shape[:-1], 1), 3, axis=-1).astype(np.float32)

    equirect = write_exr(tmp_path / "e.exr", field(sphere.equirect_directions(256, 512)))
    faces = [str(write_exr(tmp_path / f"f{k}.exr", field(sphere.cube_face_directions(128, k)))) for k in range(6)]
    from_equirect = load_coefficients([str(equirect)], order, ImageOptions()).values[:, 0]
    from_cube = load_coefficients(faces, order, ImageOptions()).values[:, 0]
    np.testing.assert_allclose(from_equirect, weights, atol=2e-4 * np.abs(weights).max())
    np.testing.assert_allclose(from_cube, weights, atol=2e-4 * np.abs(weights).max())


def _write(path, pixels: np.ndarray, base_type, attributes: dict | None = None) -> str:
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], base_type)
    for key, value in (attributes or {}).items():
        spec.attribute(key, value)
    output = oiio.ImageOutput.create(str(path))
    assert output.open(str(path), spec)
    assert output.write_image(pixels)
    output.close()
    return str(path)


def test_png_is_srgb_decoded_unless_linear(tmp_path) -> None:
    codes = np.arange(256, dtype=np.uint8)
    pixels = np.stack([codes] * 3, axis=-1).reshape(8, 32, 3)
    path = _write(tmp_path / "ramp.png", pixels, oiio.UINT8)
    decoded = read_image(tmp_path / "ramp.png").pixels
    expected = srgb_to_linear(pixels.astype(np.float32) / 255.0)
    np.testing.assert_allclose(decoded, expected, atol=1e-7)
    assert decoded[0, 1, 0] == pytest.approx(1 / 255 / 12.92, rel=1e-6)  # the linear toe of the curve
    linear = read_image(tmp_path / "ramp.png", colorspace="linear").pixels
    np.testing.assert_allclose(linear, pixels / 255.0, atol=1e-7)
    assert path


def test_sixteen_bit_tiff_and_declared_linear_metadata(tmp_path) -> None:
    values = np.linspace(0, 65535, 8 * 16 * 3).astype(np.uint16).reshape(8, 16, 3)
    _write(tmp_path / "srgb.tif", values, oiio.UINT16)
    _write(tmp_path / "linear.png", values, oiio.UINT16, {"oiio:ColorSpace": "linear"})  # stored as gAMA 1.0
    normalised = values / 65535.0
    np.testing.assert_allclose(read_image(tmp_path / "srgb.tif").pixels, srgb_to_linear(normalised), atol=1e-6)
    linear = read_image(tmp_path / "linear.png")
    assert linear.encoding == "linear"
    np.testing.assert_allclose(linear.pixels, normalised, atol=1e-6)


def test_radiance_hdr_and_jpeg_and_greyscale(tmp_path) -> None:
    hdr = np.full((8, 16, 3), 3.5, np.float32)
    _write(tmp_path / "sky.hdr", hdr, oiio.FLOAT)
    image = read_image(tmp_path / "sky.hdr")
    assert image.encoding == "float"
    np.testing.assert_allclose(image.pixels, 3.5, rtol=1e-2)  # RGBE keeps 8 mantissa bits
    grey = np.full((8, 16, 1), 128, np.uint8)
    _write(tmp_path / "grey.jpg", grey, oiio.UINT8)
    jpeg = read_image(tmp_path / "grey.jpg")
    assert jpeg.pixels.shape == (8, 16, 3)
    np.testing.assert_allclose(jpeg.pixels, srgb_to_linear(np.float32(128 / 255)), atol=2e-3)


def test_rgba_alpha_is_ignored(tmp_path) -> None:
    pixels = np.zeros((8, 16, 4), np.float32)
    pixels[..., :3] = 2.0
    pixels[..., 3] = 0.25
    path = write_exr(tmp_path / "rgba.exr", pixels)
    environment, _ = load_environment([str(path)], ImageOptions())
    assert isinstance(environment, Equirect)
    np.testing.assert_array_equal(environment.pixels, 2.0)
