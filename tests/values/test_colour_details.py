"""Two details of reading a file's chromaticities (shgen.chromaticity) that the published
matrices of test_colour_and_orientation cannot see."""

from __future__ import annotations

import numpy as np
from conftest import run_cli
from test_colour_and_orientation import COLOURS, DEPENDENT, PUBLISHED, REC709, _banded
from test_security import _write


def test_primaries_the_solve_itself_finds_singular_are_refused(tmp_path) -> None:
    # 0.5 and 0.25 are exact in the file's float32, so red and green are the same column and
    # the solve for the white's scale fails outright (0.64, 0.33 rounded leave it a zero
    # determinant instead, which the later check refuses with the same words).
    values = (0.5, 0.25, 0.5, 0.25, 0.15, 0.06, 0.3127, 0.3290)
    path = _write(tmp_path / "bad.exr", _banded(COLOURS), chromaticities=values)
    result = run_cli("bake", path, "--order", 1, "-o", tmp_path / "out.json")
    assert result.code == 2 and result.stderr.endswith(f": its chromaticities cannot be used: {DEPENDENT}\n")


def _xyz_matrix(primaries: tuple[float, ...]) -> np.ndarray:
    """RGB to XYZ (SMPTE RP 177), in the order of operations shgen's is written in."""
    xyz = [np.array([x / y, 1.0, (1.0 - x - y) / y]) for x, y in zip(primaries[0::2], primaries[1::2], strict=True)]
    columns = np.column_stack(xyz[:3])
    return columns * np.linalg.solve(columns, xyz[3])


def test_a_d65_white_is_not_adapted_even_by_an_identity() -> None:
    # Bradford from D65 to D65 is the identity only to rounding: applying it would move the last
    # bits of every texel. A file's D65 white (as float32 stores it) takes the plain primaries.
    from shgen.chromaticity import to_rec709

    stored = tuple(float(np.float32(v)) for v in PUBLISHED["rec2020"][0])
    plain = np.linalg.solve(_xyz_matrix(REC709), _xyz_matrix(stored))
    assert np.array_equal(to_rec709(stored), plain)
