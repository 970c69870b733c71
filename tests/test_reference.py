"""The independent reference (tests/reference.py) against mpmath and exact values, and proof
that it shares no code with shgen."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import mpmath
import numpy as np
import pytest
import reference
from conftest import unit_vectors
from test_basis import _mpmath_real_sh


def test_reference_imports_nothing_from_shgen() -> None:
    tree = ast.parse(Path(reference.__file__).read_text())
    imported = [alias.name for node in ast.walk(tree) if isinstance(node, ast.Import) for alias in node.names]
    imported += [node.module or "" for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)]
    assert imported and not any(name.split(".")[0] in ("shgen", "conftest") for name in imported)


def test_basis_matches_mpmath() -> None:
    mpmath.mp.dps = 30
    directions = np.concatenate([unit_vectors(6, seed=5), np.eye(3), -np.eye(3)])
    order = 9
    ours = reference.real_sh(order, directions)
    for l in range(order):
        for m in range(-l, l + 1):
            exact = [_mpmath_real_sh(l, m, d) for d in directions]
            np.testing.assert_allclose(ours[:, reference.flat(l, m)], exact, rtol=0, atol=1e-13)


def test_basis_matches_the_conventions_table() -> None:
    d = unit_vectors(5, seed=1)
    x, y, z = d.T
    table = [
        0.282095 + 0 * x,
        0.488603 * y,
        0.488603 * z,
        0.488603 * x,
        1.092548 * x * y,
        1.092548 * y * z,
        0.315392 * (3 * z * z - 1),
        1.092548 * x * z,
        0.546274 * (x * x - y * y),
    ]
    np.testing.assert_allclose(reference.real_sh(3, d), np.stack(table, axis=1), atol=1e-6)


@pytest.mark.parametrize("l", range(9))
def test_lambert_factor_is_the_funk_hecke_integral(l: int) -> None:
    # A_l = 2 pi * integral_0^1 t P_l(t) dt: the clamped cosine's zonal coefficient.
    mpmath.mp.dps = 30
    exact = 2 * mpmath.pi * mpmath.quad(lambda t: t * mpmath.legendre(l, t), [0, 1])
    assert reference.lambert(l) == pytest.approx(float(exact), abs=1e-14)


def test_cap_zonal_integrals_match_mpmath() -> None:
    mpmath.mp.dps = 30
    cos_radius = math.cos(0.3)
    ours = reference.cap_zonal_integrals(8, cos_radius)
    for l in range(8):
        exact = 2 * mpmath.pi * mpmath.quad(lambda t, l=l: mpmath.legendre(l, t), [cos_radius, 1])
        assert ours[l] == pytest.approx(float(exact), abs=1e-14)


def test_solid_angles_are_exact() -> None:
    mpmath.mp.dps = 20
    assert reference.equirect_solid_angles(7, 14).sum() == pytest.approx(4 * math.pi, rel=1e-14)
    assert 6 * reference.face_solid_angles(5).sum() == pytest.approx(4 * math.pi, rel=1e-14)
    # One texel of a 4x4 face: integral over the face plane of (1 + a^2 + b^2)^(-3/2).
    exact = mpmath.quad(lambda a, b: (1 + a * a + b * b) ** -1.5, [0, 0.5], [-0.5, 0])
    assert reference.face_solid_angles(4)[1, 2] == pytest.approx(float(exact), rel=1e-13)
    # One equirect texel: the zone between two latitudes, over its share of the azimuth.
    top, bottom = math.pi * (0.5 - 2 / 6), math.pi * (0.5 - 3 / 6)
    assert reference.equirect_solid_angles(6, 12)[2, 5] == pytest.approx(
        (2 * math.pi / 12) * (math.sin(top) - math.sin(bottom)), rel=1e-14
    )


def test_directions_follow_the_conventions_landmarks() -> None:
    d = reference.equirect_directions(4, 8)
    assert d[0, 0, 1] > 0.9  # the top row looks up
    # u = 0.25 looks at -Z and u = 0.75 at +Z; the centre column (u = 0.5) looks at +X.
    np.testing.assert_allclose(reference.equirect_directions(1, 2)[0], [[0, 0, -1], [0, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(reference.equirect_directions(1, 3)[0, 1], [1, 0, 0], atol=1e-15)
    centres = [reference.face_directions(1, f)[0, 0] for f in range(6)]
    np.testing.assert_allclose(centres, [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
    # The top-left texel of +X looks up (+Y) and toward +Z, as the OpenGL table says.
    corner = reference.face_directions(2, 0)[0, 0]
    assert corner[0] > 0 and corner[1] > 0 and corner[2] > 0


@pytest.mark.parametrize(
    ("layout", "where", "degrees"),
    [
        ("equirect", (150, 530), 4.0),  # generic
        ("equirect", (4, 90), 4.0),  # next to the pole: rows the cap crosses whole
        ("equirect", (250, 0), 4.0),  # on the seam: the azimuth interval wraps
        ("faces", (5, 60, 190), 4.0),
        ("faces", (2, 1, 254), 4.0),  # on three faces at once
        ("faces", (4, 30, 70), 12.0),
    ],
)
def test_a_caps_flux_is_its_solid_angle(layout: str, where: tuple[int, ...], degrees: float) -> None:
    # each texel's covered share times its exact solid angle, summed: 2 pi (1 - cos r), to the
    # float32 texels' rounding
    cos_radius = math.cos(math.radians(degrees))
    if layout == "equirect":
        centre = reference.equirect_directions(384, 768)[where]
        flux = float(
            (reference.cap_map(384, centre, cos_radius, 1.0)[:, :, 0] * reference.equirect_solid_angles(384, 768)).sum()
        )
    else:
        size = 256 if degrees == 4.0 else 96
        centre = reference.face_directions(size, where[0])[where[1], where[2]]
        faces = reference.cap_faces(size, centre, cos_radius, 1.0)
        flux = float(sum((face[:, :, 0] * reference.face_solid_angles(size)).sum() for face in faces))
    assert flux == pytest.approx(2 * math.pi * (1 - cos_radius), rel=5e-7)


def test_projection_of_a_cap_is_funk_hecke() -> None:
    centre = np.array([0.2, -0.4, 0.7]) / np.linalg.norm([0.2, -0.4, 0.7])
    cos_radius = math.cos(math.radians(12))
    projected = reference.project(reference.cap_map(256, centre, cos_radius, 3.0), 5)[:, 0]
    closed = reference.cap_coefficients(5, centre, cos_radius, 3.0)
    np.testing.assert_allclose(projected, closed, atol=2e-3 * closed[0])
    faces = reference.cap_faces(96, centre, cos_radius, 3.0)
    np.testing.assert_allclose(reference.project(faces, 5)[:, 0], closed, atol=2e-3 * closed[0])
    for layout in ("hcross", "vcross", "hstrip", "vstrip"):
        assert reference.compose(faces, layout).sum() == pytest.approx(sum(f.sum() for f in faces))
