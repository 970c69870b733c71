"""The Babylon.js profile, checked by Babylon's own code in Node (tests/engines): its
CubeMapToSphericalPolynomialTools reads the same six float faces, SphericalHarmonics.FromArray
and SphericalPolynomial.FromArray read shgen's export, and the two formulas of its shader
include harmonicsFunctions.fx evaluate them. Both of shgen's must give E / pi as shgen's own
function does at the same directions (Babylon's face table is CONVENTIONS'); Babylon's own
polynomial, which convolves with the Lambert kernel twice, does not."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, run_engine, write_exr

SIZE = 64


def _faces() -> list[np.ndarray]:
    faces = []
    for face in range(6):
        d = reference.face_directions(SIZE, face)
        sky = 0.3 + 0.5 * np.clip(np.stack([d[..., 0] + d[..., 1], d[..., 1], d[..., 2] - d[..., 0]], -1), 0, None)
        faces.append((sky + 3.0 * np.maximum(d[..., 0:1] * 0.6 + d[..., 1:2] * 0.8, 0.0) ** 8).astype(np.float32))
    return faces


@pytest.fixture(scope="module")
def babylon(tmp_path_factory) -> dict:
    folder = tmp_path_factory.mktemp("babylon")
    faces = _faces()
    files = [write_exr(folder / f"face{k}.exr", face) for k, face in enumerate(faces)]
    exported = folder / "babylon.json"
    result = run_cli("export", *files, "--profile", "babylon", "-o", exported)
    assert result.code == 0, result.stderr
    plain = folder / "plain.json"
    assert run_cli("bake", *files, "-o", plain).code == 0
    normals = reference.check_normals(512)
    rgba = [np.concatenate([face, np.ones((*face.shape[:2], 1), np.float32)], -1) for face in faces]
    payload = {
        "faces": [{"size": SIZE, "rgba": base64.b64encode(face.tobytes()).decode()} for face in rgba],
        "export": json.loads(exported.read_text()),
        "normals": normals.tolist(),
    }
    output = run_engine("babylon_probe.mjs", payload)
    coefficients = np.array(json.loads(plain.read_text())["coefficients"])
    output["shgen"] = reference.evaluate(coefficients, normals, "radiance")  # E / pi
    output["files"], output["coefficients"] = files, coefficients
    return output


def _peak_deviation(a: object, b: object) -> float:
    a, b = np.array(a), np.array(b)
    return float(np.abs(a - b).max() / np.abs(b).max())


def test_the_export_is_babylons_own_harmonics(babylon) -> None:
    assert _peak_deviation(babylon["exportedHarmonics"], babylon["generatedHarmonics"]) <= 1e-5


def test_babylons_shader_on_the_export_is_shgens_function(babylon) -> None:
    irradiance = babylon["irradiance"]
    assert _peak_deviation(irradiance["harmonicsExported"], babylon["shgen"]) <= 1e-5
    assert _peak_deviation(irradiance["harmonicsGenerated"], babylon["shgen"]) <= 1e-5
    assert _peak_deviation(irradiance["polynomialExported"], babylon["shgen"]) <= 1e-5


def test_babylons_own_polynomial_convolves_twice(babylon) -> None:
    assert _peak_deviation(babylon["irradiance"]["polynomialGenerated"], babylon["shgen"]) > 0.05


def test_import_of_the_export_is_the_coefficients(babylon, tmp_path: Path) -> None:
    exported = tmp_path / "b.json"
    assert run_cli("export", *babylon["files"], "--profile", "babylon", "-o", exported).code == 0
    back = tmp_path / "back.json"
    result = run_cli("import", exported, "--profile", "babylon", "-o", back)
    assert result.code == 0, result.stderr
    values = np.array(json.loads(back.read_text())["coefficients"])
    assert np.abs(values - babylon["coefficients"]).max() <= 1e-12 * np.abs(babylon["coefficients"]).max()


def _babylon_panorama(hdr: Path, size: int) -> np.ndarray:
    payload = {"hdr": base64.b64encode(hdr.read_bytes()).decode(), "size": size}
    return np.array(run_engine("babylon_panorama.mjs", payload)["harmonics"])


def test_an_equirect_through_babylons_own_hdr_cube_texture_path(tmp_path: Path) -> None:
    """The .hdr as HDRCubeTexture reads it (RGBE_ReadPixels, PanoramaToCubeMapTools, the
    polynomial tools on the faces): shgen's export of the same file agrees up to Babylon's own
    nearest-texel resampling, which halves when the resolution doubles; the unprofiled
    numbers are wrong by far more."""
    deviations, unframed = [], []
    for height in (128, 256):
        d = reference.equirect_directions(height, 2 * height)
        sky = 0.5 + 0.4 * np.clip(d, 0, None) + 0.2 * np.clip(-d[..., [2, 0, 1]], 0, None) ** 2
        pixels = sky + 0.3 * np.clip(d[..., 1:2] * 0.3 + d[..., 0:1] * 0.9, 0, None) ** 4
        hdr = write_exr(tmp_path / f"sky{height}.hdr", pixels)
        exported = tmp_path / f"babylon{height}.json"
        result = run_cli("export", hdr, "--profile", "babylon", "-o", exported)
        assert result.code == 0, result.stderr
        document = json.loads(exported.read_text())
        assert document["texture"] == "equirect"
        babylon = _babylon_panorama(hdr, height)
        deviations.append(_peak_deviation(document["harmonics"], babylon))
        plain = tmp_path / f"plain{height}.json"
        assert run_cli("bake", hdr, "-o", plain).code == 0
        signs = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0])
        lambertian = np.array([1.0, 2 / 3, 2 / 3, 2 / 3, 0.25, 0.25, 0.25, 0.25, 0.25])
        as_is = np.array(json.loads(plain.read_text())["coefficients"])[:9] * (signs * lambertian)[:, None]
        unframed.append(_peak_deviation(as_is, babylon))
    assert deviations[0] <= 6e-3 and 1.6 <= deviations[0] / deviations[1] <= 2.5, deviations
    assert min(unframed) > 0.05, unframed
    back = tmp_path / "back.json"
    assert run_cli("import", exported, "--profile", "babylon", "-o", back).code == 0
    values = np.array(json.loads(back.read_text())["coefficients"])
    baked = np.array(json.loads(plain.read_text())["coefficients"])[:9]
    assert np.abs(values - baked).max() <= 1e-12 * np.abs(baked).max()


def test_a_function_emitted_for_babylon_is_babylons_shader(babylon, tmp_path: Path) -> None:
    from shgen.languages import LANGUAGES

    snippet = tmp_path / "babylon.glsl"
    result = run_cli("emit", *babylon["files"], "--lang", "glsl", "--profile", "babylon", "-o", snippet)
    assert result.code == 0, result.stderr
    output = LANGUAGES["glsl"].run(snippet.read_text(), "shRadiance", reference.check_normals(512), None)
    assert _peak_deviation(output, babylon["irradiance"]["harmonicsGenerated"]) <= 1e-5
