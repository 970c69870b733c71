"""What an image file says about its colours and orientation (shgen.chromaticity), read in
process, against published matrices and the EXIF definitions.

- Conversion matrices to linear Rec. 709: ITU-R BT.2087 (Rec. 2020 to Rec. 709, D65 both, to
  its four decimals) and ACES' AP0 to Rec. 709 (D60 to D65, Bradford, as ACES and OpenColorIO
  publish it).
- EXIF 2.32, tag 0x0112: which side of the displayed image the stored 0th row and 0th column
  are, for each of the eight orientations."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli
from test_security import _write  # an image file with these attributes, by OpenImageIO

REC709 = (0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290)
PUBLISHED = {
    "rec2020": (
        (0.708, 0.292, 0.170, 0.797, 0.131, 0.046, 0.3127, 0.3290),
        [[1.6605, -0.5876, -0.0728], [-0.1246, 1.1329, -0.0083], [-0.0182, -0.1006, 1.1187]],
        1e-4,
    ),
    "aces-ap0": (
        (0.7347, 0.2653, 0.0, 1.0, 0.0001, -0.0770, 0.32168, 0.33767),
        [
            [2.52168619, -1.13413099, -0.38755520],
            [-0.27647991, 1.37271909, -0.09623917],
            [-0.01537806, -0.15297534, 1.16835340],
        ],
        2e-6,
    ),
}
COLOURS = np.array([[0.5, 0.3, 0.2], [0.1, 0.9, 0.4], [0.7, 0.05, 0.6]])


def _means(path: Path) -> np.ndarray:
    """The map's mean colour, from L00 (= mean * sqrt(4 pi))."""
    result = run_cli("bake", path, "--order", 1, "-o", path.with_suffix(".json"))
    assert result.code == 0, result.stderr
    return np.array(json.loads(path.with_suffix(".json").read_text())["coefficients"])[0] / np.sqrt(4 * np.pi)


def _banded(colours: np.ndarray) -> np.ndarray:
    """A 16 x 32 map of three bands of colour: its mean is a fixed mix of them, and linear."""
    pixels = np.empty((16, 32, 3), np.float32)
    pixels[:5], pixels[5:11], pixels[11:] = colours
    return pixels


@pytest.mark.parametrize("name", PUBLISHED)
def test_primaries_are_converted_to_rec709_as_published(tmp_path, name: str) -> None:
    primaries, matrix, tolerance = PUBLISHED[name]
    plain = _means(_write(tmp_path / "plain.exr", _banded(COLOURS)))
    converted = _means(_write(tmp_path / f"{name}.exr", _banded(COLOURS), chromaticities=primaries))
    assert np.abs(converted - np.array(matrix) @ plain).max() <= tolerance * np.abs(plain).max()


def test_rec709_as_a_file_stores_it_is_taken_as_it_is(tmp_path) -> None:
    # float32 storage moves each value by up to 3e-8: within 1e-6 is Rec. 709, beyond it is not
    plain = _means(_write(tmp_path / "plain.exr", _banded(COLOURS)))
    near = tuple(v + 5e-7 for v in REC709)
    assert np.array_equal(_means(_write(tmp_path / "near.exr", _banded(COLOURS), chromaticities=near)), plain)
    beyond = (REC709[0] + 3e-6, *REC709[1:])
    off = _means(_write(tmp_path / "beyond.exr", _banded(COLOURS), chromaticities=beyond))
    assert 1e-8 < np.abs(off - plain).max() < 1e-4


EIGHT = "chromaticities are eight numbers"
FINITE = "chromaticities must be finite x, y values"
ZERO_Y = "a primary's y is 0, or the white's is not above 0"
DEPENDENT = "the primaries are not independent"


@pytest.mark.parametrize(
    ("values", "reason"),
    [
        ((0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127), EIGHT),
        ((0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, float("nan")), FINITE),
        ((0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, float("inf")), FINITE),
        ((10.5, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290), FINITE),
        ((0.64, 0.0, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290), ZERO_Y),
        ((0.64, 0.33, 0.30, 5e-7, 0.15, 0.06, 0.3127, 0.3290), ZERO_Y),
        ((0.64, 0.33, 0.30, 0.60, 0.15, -5e-7, 0.3127, 0.3290), ZERO_Y),
        ((0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, -0.3290), ZERO_Y),
        ((0.64, 0.33, 0.64, 0.33, 0.15, 0.06, 0.3127, 0.3290), DEPENDENT),  # two equal primaries: singular
        ((0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.64, 0.33), DEPENDENT),  # white = red: green and blue count 0
    ],
)
def test_chromaticities_that_cannot_be_used_are_refused(tmp_path, values: tuple, reason: str) -> None:
    path = _write(tmp_path / "bad.exr", _banded(COLOURS), chromaticities=values)
    result = run_cli("bake", path, "--order", 1, "-o", tmp_path / "out.json")
    assert result.code == 2 and result.stderr.endswith(f": its chromaticities cannot be used: {reason}\n")
    assert result.stderr.count("\n") == 1 and not (tmp_path / "out.json").exists()


def test_wide_but_usable_chromaticities_are_read(tmp_path) -> None:
    # values up to 10 in size (10 itself), and a primary's y below 0 (AP0's blue), are x, y values
    for number, wide in enumerate([(9.5, 0.33, 0.30, 0.60, 0.15, -0.06, 0.3127, 0.3290), (10.0, 0.33, *REC709[2:])]):
        means = _means(_write(tmp_path / f"wide{number}.exr", _banded(COLOURS), chromaticities=wide))
        assert np.all(np.isfinite(means)) and np.abs(means).max() > 0.01


# Bradford (Lam 1985, as Lindbloom tabulates it): cone responses of XYZ.
BRADFORD = np.array([[0.8951, 0.2664, -0.1614], [-0.7502, 1.7135, 0.0367], [0.0389, -0.0685, 1.0296]])


def _to_xyz(primaries: tuple[float, ...]) -> np.ndarray:
    """RGB to XYZ of these primaries and white (SMPTE RP 177): columns the primaries' XYZ, scaled
    so that RGB (1, 1, 1) is the white at Y = 1."""
    xyz = [np.array([x / y, 1.0, (1 - x - y) / y]) for x, y in zip(primaries[0::2], primaries[1::2], strict=True)]
    columns = np.column_stack(xyz[:3])
    return columns * np.linalg.solve(columns, xyz[3])


def _expected(primaries: tuple[float, ...]) -> np.ndarray:
    white = _to_xyz(primaries) @ np.ones(3)
    d65 = _to_xyz(REC709) @ np.ones(3)
    adapt = np.linalg.inv(BRADFORD) @ np.diag((BRADFORD @ d65) / (BRADFORD @ white)) @ BRADFORD
    return np.linalg.inv(_to_xyz(REC709)) @ adapt @ _to_xyz(primaries)


@pytest.mark.parametrize("white", [(0.3227, 0.3290), (0.3127, 0.3390), (0.32168, 0.33767)])
def test_a_white_other_than_d65_in_either_coordinate_is_adapted(tmp_path, white: tuple[float, float]) -> None:
    primaries = (*PUBLISHED["rec2020"][0][:6], *white)
    plain = _means(_write(tmp_path / "plain.exr", _banded(COLOURS)))
    converted = _means(_write(tmp_path / "white.exr", _banded(COLOURS), chromaticities=primaries))
    stored = tuple(float(np.float32(v)) for v in primaries)  # as the file holds them
    np.testing.assert_allclose(converted, _expected(stored) @ plain, rtol=2e-7)  # the float32 texels' rounding


@pytest.mark.parametrize("name", ["rec709", "rec2020"])
def test_luminance_and_chroma_use_the_files_own_weights(tmp_path, name: str) -> None:
    # OpenEXR's Y, RY, BY: Y the luminance of the file's primaries (the Y row of their RGB to
    # XYZ matrix; Rec. 2020's published as 0.2627, 0.6780, 0.0593), RY = R / Y - 1, BY = B / Y - 1
    primaries = REC709 if name == "rec709" else PUBLISHED["rec2020"][0]
    weights = np.array([0.2126, 0.7152, 0.0722]) if name == "rec709" else np.array([0.2627, 0.6780, 0.0593])
    colour = np.array([0.8, 0.5, 0.2])
    y = weights @ colour
    planes = np.array([y, colour[0] / y - 1, colour[2] / y - 1], np.float32)
    attributes = {"channels": ("Y", "RY", "BY")}
    if name != "rec709":
        attributes["chromaticities"] = primaries
    mean = _means(_write(tmp_path / f"yc-{name}.exr", np.tile(planes, (16, 32, 1)), **attributes))
    plain = _means(
        _write(
            tmp_path / "rgb.exr",
            np.tile(colour.astype(np.float32), (16, 32, 1)),
            **({"chromaticities": primaries} if name != "rec709" else {}),
        )
    )
    assert np.abs(mean - plain).max() < 3e-4 * np.abs(plain).max()  # the published weights' 4 decimals


# The displayed image from the stored one, for each EXIF orientation: (stored 0th row, stored
# 0th column) are the displayed image's (top, left), (top, right), (bottom, right), (bottom,
# left), (left, top), (right, top), (right, bottom), (left, bottom).
DISPLAYED = {
    1: lambda s: s,
    2: np.fliplr,
    3: lambda s: np.rot90(s, 2),
    4: np.flipud,
    5: lambda s: np.transpose(s, (1, 0, 2)),
    6: lambda s: np.rot90(s, -1),
    7: lambda s: np.rot90(np.transpose(s, (1, 0, 2)), 2),
    8: lambda s: np.rot90(s, 1),
}


@pytest.mark.parametrize("orientation", DISPLAYED)
def test_each_exif_orientation_is_read_as_displayed(tmp_path, orientation: int) -> None:
    rng = np.random.default_rng(orientation)
    tall = orientation >= 5  # rows and columns swap: a 2:1 map is stored 1:2
    stored = rng.uniform(0.1, 1.0, (32, 16, 3) if tall else (16, 32, 3)).astype(np.float32)
    displayed = np.ascontiguousarray(DISPLAYED[orientation](stored))
    assert displayed.shape == (16, 32, 3)
    expected = run_cli("bake", _write(tmp_path / "upright.tif", displayed), "--order", 3, "-o", tmp_path / "e.json")
    turned = run_cli(
        "bake",
        _write(tmp_path / "turned.tif", stored, Orientation=orientation),
        "--order",
        3,
        "-o",
        tmp_path / "t.json",
    )
    assert expected.code == turned.code == 0, turned.stderr
    e, t = (json.loads((tmp_path / f"{k}.json").read_text())["coefficients"] for k in "et")
    assert np.array_equal(np.array(e), np.array(t))
    # the four corner-pixel checks the definitions make, on the stored and displayed arrays
    corner = {1: (0, 0), 2: (0, -1), 3: (-1, -1), 4: (-1, 0), 5: (0, 0), 6: (0, -1), 7: (-1, -1), 8: (-1, 0)}
    assert np.array_equal(displayed[corner[orientation]], stored[0, 0])
