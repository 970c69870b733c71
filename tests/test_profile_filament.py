"""The Filament profile against Filament's published code, written out here (google/filament,
libs/ibl and tools/cmgen): cmgen reads an equirect by CubemapUtils::equirectangularToCubemap
(u = 0.5 + atan2(s.x, s.z) / 2 pi, v = 0.5 - asin(s.y) / pi for the cube direction s) and a
cross by crossToCubemap (GL faces); it then mirrors the cube by default (mirrorCubemap: the
texel at N is the one at (-N.x, N.y, N.z)); `--sh-shader` stores E / pi as nine pre-scaled terms
(computeSH with the truncated cosine, preprocessSHForShader), which the shaders' Irradiance_
SphericalHarmonics sums with 1, y, z, x, yx, yz, 3z^2 - 1, zx, x^2 - y^2 and clamps at 0."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import SAMPLES, run_cli, write_exr


def _cmgen_equirect_uv(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where Filament's direction n reads the equirect: mirror first, then toRectilinear."""
    s = n * [-1.0, 1.0, 1.0]
    u = (np.arctan2(s[..., 0], s[..., 2]) / math.pi + 1.0) * 0.5
    v = (1.0 - np.arcsin(np.clip(s[..., 1], -1, 1)) * 2.0 / math.pi) * 0.5
    return u, v


def _irradiance_spherical_harmonics(terms: np.ndarray, n: np.ndarray) -> np.ndarray:
    x, y, z = n[:, 0], n[:, 1], n[:, 2]
    basis = np.stack([np.ones_like(x), y, z, x, y * x, y * z, 3 * z * z - 1, z * x, x * x - y * y], -1)
    return np.maximum(basis @ terms, 0.0)


def _read_sh_txt(path: Path) -> np.ndarray:
    lines = path.read_text().splitlines()
    assert len(lines) == 9
    names = ["L00", "L1-1", "L10", "L11", "L2-2", "L2-1", "L20", "L21", "L22"]
    rows = []
    for line, name in zip(lines, names, strict=True):  # cmgen's outputSh: std::fixed, precision 15, width 18
        match = re.fullmatch(
            r"\(( *-?\d+\.\d{15}), ( *-?\d+\.\d{15}), ( *-?\d+\.\d{15})\); // (\S+), irradiance, pre-scaled base", line
        )
        assert match and match.group(4) == name, line
        assert all(len(match.group(k)) >= 18 for k in (1, 2, 3))
        rows.append([float(match.group(k)) for k in (1, 2, 3)])
    return np.array(rows)


def _lopsided(rows: int) -> np.ndarray:
    pixels = np.random.default_rng(12).uniform(0.5, 1.5, (rows, 2 * rows, 3)).astype(np.float32)
    pixels[rows // 6 : rows // 3, rows // 4 : rows // 2] += 30.0  # so that a wrong frame shows
    return pixels


def test_cmgen_reads_shgens_texel_at_a_quarter_turn() -> None:
    directions = reference.equirect_directions(32, 64)  # shgen's direction of each texel
    rows, columns = np.mgrid[0:32, 0:64]
    filament = np.stack([-directions[..., 2], directions[..., 1], directions[..., 0]], -1)
    u, v = _cmgen_equirect_uv(filament)
    assert np.allclose(np.mod(u, 1.0), (columns + 0.5) / 64, atol=1e-12)
    assert np.allclose(v, (rows + 0.5) / 32, atol=1e-12)


def test_filaments_shader_on_the_export_of_an_equirect_is_shgens_function(tmp_path: Path) -> None:
    pixels = _lopsided(48)
    image = write_exr(tmp_path / "sky.exr", pixels)
    exported = tmp_path / "sh.txt"
    result = run_cli(
        "export", image, "--profile", "filament", "--window", "none", "-o", exported
    )  # cmgen --sh-window no
    assert result.code == 0, result.stderr
    terms = _read_sh_txt(exported)
    normals = reference.check_normals(512)  # Filament's world
    shgen_directions = np.stack([normals[:, 2], normals[:, 1], -normals[:, 0]], -1)
    expected = reference.evaluate(reference.project(pixels, 3), shgen_directions, "radiance")
    assert expected.min() > 0  # the shader's clamp at 0 does not act
    got = _irradiance_spherical_harmonics(terms, normals)
    assert np.abs(got - expected).max() <= 1e-5 * np.abs(expected).max()  # 15 decimals as cmgen prints
    plain = reference.evaluate(reference.project(pixels, 3), normals, "radiance")
    assert np.abs(got - plain).max() > 0.02 * np.abs(plain).max()  # shgen's frame as-is would be wrong
    back = tmp_path / "back.json"
    assert run_cli("import", exported, "--profile", "filament", "-o", back).code == 0
    values = np.array(json.loads(back.read_text())["coefficients"])
    assert np.abs(values - reference.project(pixels, 3)).max() <= 1e-12 * np.abs(values).max() + 1e-14


def test_a_cross_is_mirrored_in_x(tmp_path: Path) -> None:
    size = 24
    faces = []
    for face in range(6):
        d = reference.face_directions(size, face)
        faces.append((1.0 + 0.8 * np.clip(d[..., [0, 1, 2]] + d[..., [1, 2, 0]], 0, None) ** 3).astype(np.float32))
    cross = write_exr(tmp_path / "cross.exr", reference.compose(faces, "hcross"))
    exported = tmp_path / "sh.txt"
    assert run_cli("export", cross, "--profile", "filament", "--window", "none", "-o", exported).code == 0
    normals = reference.check_normals(512)
    expected = reference.evaluate(reference.project(faces, 3), normals * [-1.0, 1.0, 1.0], "radiance")
    got = _irradiance_spherical_harmonics(_read_sh_txt(exported), normals)
    assert np.abs(got - expected).max() <= 1e-5 * np.abs(expected).max()
    unmirrored = reference.evaluate(reference.project(faces, 3), normals, "radiance")
    assert np.abs(got - unmirrored).max() > 0.02 * np.abs(unmirrored).max()
    back = tmp_path / "back.json"
    assert run_cli("import", exported, "--profile", "filament", "--texture", "cube", "-o", back).code == 0


def test_an_emitted_function_for_filament_takes_filament_normals(tmp_path: Path) -> None:
    from shgen.languages import LANGUAGES

    pixels = _lopsided(32)
    image = write_exr(tmp_path / "sky.exr", pixels)
    snippet = tmp_path / "filament.glsl"
    result = run_cli("emit", image, "--lang", "glsl", "--profile", "filament", "-o", snippet)
    assert result.code == 0, result.stderr
    assert "Filament's world" in snippet.read_text()
    normals = reference.check_normals(256)
    shgen_directions = np.stack([normals[:, 2], normals[:, 1], -normals[:, 0]], -1)
    expected = reference.evaluate(reference.project(pixels, 3), shgen_directions, "radiance")
    output = LANGUAGES["glsl"].run(snippet.read_text(), "shRadiance", normals, None)
    assert np.abs(output - expected).max() <= 1e-5 * np.abs(expected).max()


def test_a_file_that_is_not_sh_txt_is_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.txt"
    bad.write_text("(1, 2, 3);\n(4, 5)\n")
    result = run_cli("import", bad, "--profile", "filament", "-o", tmp_path / "out.json")
    assert result.code == 2
    assert result.stderr.strip() == f"shgen: error: {bad}: Filament's sh.txt is nine lines (r, g, b); L00 .. L22"
    assert not (tmp_path / "out.json").exists()


# cmgen's default window, from its source (libs/ibl CubemapSH::windowSH, sincWindow), written
# out here on its own: band l scaled by (sin(pi l / W) / (pi l / W))^4, W searched so that the
# windowed irradiance is not negative.


def _sinc4(band: int, width: float) -> float:
    x = math.pi * band / width
    return (math.sin(x) / x) ** 4


def _width_of(factor: float) -> float:
    """The cut-off W whose band-2 factor is this one (the factor grows with W)."""
    low, high = 2.0, 100.0
    for _ in range(80):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if _sinc4(2, middle) < factor else (low, middle)
    return 0.5 * (low + high)


def _dense_minimum(terms: np.ndarray) -> np.ndarray:
    return _irradiance_spherical_harmonics_unclamped(terms, reference.check_normals(20000)).min(axis=0)


def _irradiance_spherical_harmonics_unclamped(terms: np.ndarray, n: np.ndarray) -> np.ndarray:
    x, y, z = n[:, 0], n[:, 1], n[:, 2]
    basis = np.stack([np.ones_like(x), y, z, x, y * x, y * z, 3 * z * z - 1, z * x, x * x - y * y], -1)
    return basis @ terms


@pytest.mark.parametrize("name", ["forest", "courtyard", "studio"])
def test_the_default_export_is_windowed_as_cmgens_default(tmp_path: Path, name: str) -> None:
    """On the samples cmgen's search stops near a cut-off of 12.8, scaling band 1 by 0.96 and
    band 2 by 0.85 (issue 21, measured with cmgen itself); band 0 is left alone."""
    image = SAMPLES / f"{name}.exr"
    windowed, plain = tmp_path / "w.txt", tmp_path / "n.txt"
    assert run_cli("export", image, "--profile", "filament", "-o", windowed).code == 0
    assert run_cli("export", image, "--profile", "filament", "--window", "none", "-o", plain).code == 0
    assert run_cli("export", image, "--profile", "filament", "--window", "cmgen", "-o", tmp_path / "c.txt").code == 0
    assert (tmp_path / "c.txt").read_bytes() == windowed.read_bytes()
    ratio = _read_sh_txt(windowed) / _read_sh_txt(plain)
    assert np.allclose(ratio[0], 1.0, atol=1e-12)
    band1, band2 = ratio[1:4].mean(), ratio[4:].mean()
    assert np.allclose(ratio[1:4], band1, atol=1e-6) and np.allclose(ratio[4:], band2, atol=1e-6)
    assert round(band1, 2) == 0.96 and round(band2, 2) == 0.85
    width = _width_of(band2)
    assert 12.6 < width < 13.0 and abs(_sinc4(1, width) - band1) < 1e-6  # one sinc^4 window, both bands


def test_cmgens_window_is_the_widest_that_leaves_the_irradiance_non_negative(tmp_path: Path) -> None:
    """A zonal function (band-1 and band-2 parts along +z), whose irradiance goes negative:
    Sloan's bound is exact for it, so the window cmgen finds leaves the irradiance non-negative
    and one 0.15 band wider (more than the search's 0.1-band resolution) would not."""
    source = tmp_path / "ringing.json"
    coefficients = np.zeros((9, 3))
    coefficients[0], coefficients[2], coefficients[6] = 1.0, [0.3, 0.4, 0.5], [5.0, 5.5, 6.0]
    source.write_text(json.dumps({"order": 3, "coefficients": coefficients.tolist(), "texture": "equirect"}))
    windowed, plain = tmp_path / "w.txt", tmp_path / "n.txt"
    assert run_cli("export", source, "--profile", "filament", "-o", windowed).code == 0
    assert run_cli("export", source, "--profile", "filament", "--window", "none", "-o", plain).code == 0
    unwindowed = _read_sh_txt(plain)
    assert np.all(_dense_minimum(unwindowed) < 0)  # it rings
    got = _read_sh_txt(windowed)
    width = _width_of(float((got[6] / unwindowed[6]).min()))
    peak = np.abs(unwindowed).max()
    assert np.all(_dense_minimum(got) >= -1e-6 * peak)
    wider = unwindowed.copy()
    wider[1:4] *= _sinc4(1, width + 0.15)
    wider[4:] *= _sinc4(2, width + 0.15)
    assert _dense_minimum(wider).min() < 0


def test_window_cmgen_is_filaments_alone(tmp_path: Path) -> None:
    result = run_cli(
        "export", SAMPLES / "forest.exr", "--profile", "three", "--window", "cmgen", "-o", tmp_path / "a.json"
    )
    assert result.code == 2 and "Filament" in result.stderr and not (tmp_path / "a.json").exists()


def test_the_window_search_does_not_depend_on_brightness(tmp_path: Path) -> None:
    """The search decides on signs alone: a map 2^990 times brighter (past float32, where cmgen
    itself would hold infinities) gets the same band factors, and no warning leaks out."""
    coefficients = np.zeros((9, 3))
    coefficients[0], coefficients[1], coefficients[6], coefficients[8] = 1.0, 0.4, 4.5, [0.5, 1.0, 1.5]
    factors = []
    for scale in (1.0, 2.0**990):
        source = tmp_path / f"map{len(factors)}.json"
        rows = (coefficients * scale).tolist()
        source.write_text(json.dumps({"order": 3, "coefficients": rows, "texture": "equirect"}))
        windowed, plain = tmp_path / "w.txt", tmp_path / "n.txt"
        result = run_cli("export", source, "--profile", "filament", "-o", windowed)
        assert result.code == 0 and result.stderr == "", result.stderr
        assert run_cli("export", source, "--profile", "filament", "--window", "none", "-o", plain).code == 0
        factors.append(_read_sh_txt(windowed)[[1, 6]] / _read_sh_txt(plain)[[1, 6]])
    assert factors[0][1, 0] < 0.99  # it needed a window
    assert np.allclose(factors[0], factors[1], rtol=1e-12)
