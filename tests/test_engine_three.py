"""The three.js profile, checked by three.js's own code in Node (tests/engines, pinned in its
package-lock.json): its LightProbeGenerator reads the same six 8-bit faces, its ObjectLoader
reads shgen's exported LightProbe, and its getIrradianceAt evaluates both. The export must light
three's world as three's own probe does, and as shgen's function does at the corresponding
directions (three samples a cube texture at (-x, y, z)); the unprofiled numbers would not."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, run_engine

SIZE = 128
MIRROR_X = np.diag([-1.0, 1.0, 1.0])


def _faces() -> list[np.ndarray]:
    """Six sRGB 8-bit faces of a smooth, lopsided sky: bright towards +X+Y, warm towards +Z."""
    faces = []
    for face in range(6):
        d = reference.face_directions(SIZE, face)
        linear = 0.2 + 0.6 * np.clip(np.stack([d[..., 0] + d[..., 1], d[..., 1], d[..., 2]], -1), 0, 1)
        linear = np.clip(linear + 0.15 * np.maximum(d[..., 0:1], 0), 0, 1)
        encoded = np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)
        faces.append(np.round(255 * encoded).astype(np.uint8))
    return faces


def _write_png(path: Path, pixels: np.ndarray) -> Path:
    import OpenImageIO as oiio

    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), oiio.ImageSpec(pixels.shape[1], pixels.shape[0], 3, oiio.UINT8))
    assert out.write_image(pixels)
    out.close()
    return path


def _run_three(payload: dict) -> dict:
    return run_engine("three_probe.mjs", payload)


@pytest.fixture(scope="module")
def three(tmp_path_factory) -> dict:
    folder = tmp_path_factory.mktemp("three")
    faces = _faces()
    files = [_write_png(folder / f"face{k}.png", face) for k, face in enumerate(faces)]
    probe = folder / "probe.json"
    result = run_cli("export", *files, "--profile", "three", "-o", probe)
    assert result.code == 0, result.stderr
    plain = folder / "plain.json"
    assert run_cli("bake", *files, "-o", plain).code == 0
    normals = reference.check_normals(512)
    rgba = [np.concatenate([face, np.full((*face.shape[:2], 1), 255, np.uint8)], -1) for face in faces]
    payload = {
        "faces": [{"size": SIZE, "rgba": base64.b64encode(face.tobytes()).decode()} for face in rgba],
        "probe": json.loads(probe.read_text()),
        "plain": np.array(json.loads(plain.read_text())["coefficients"]).reshape(-1).tolist(),
        "normals": normals.tolist(),
    }
    output = _run_three(payload)
    output["normals"], output["files"], output["folder"] = normals, files, folder
    output["coefficients"] = np.array(json.loads(plain.read_text())["coefficients"])
    return output


def test_three_loads_the_export_as_a_light_probe(three) -> None:
    assert three["type"] == "LightProbe"


def test_the_export_lights_three_as_threes_own_probe(three) -> None:
    generated, exported = (np.array(three["irradiance"][k]) for k in ("generated", "exported"))
    assert np.abs(exported - generated).max() <= 1e-5 * np.abs(generated).max()


def test_the_export_is_shgens_function_at_threes_directions(three) -> None:
    """three's world direction n is shgen's Mx n for a cube texture."""
    exported = np.array(three["irradiance"]["exported"])
    shgen_side = reference.evaluate(three["coefficients"], three["normals"] @ MIRROR_X.T, "irradiance")
    assert np.abs(exported - shgen_side).max() <= 1e-5 * np.abs(shgen_side).max()


def test_unprofiled_numbers_light_three_mirrored(three) -> None:
    generated, plain = (np.array(three["irradiance"][k]) for k in ("generated", "plain"))
    assert np.abs(plain - generated).max() > 0.05 * np.abs(generated).max()


def test_import_of_the_export_is_the_coefficients(three, tmp_path: Path) -> None:
    probe = tmp_path / "probe.json"
    assert run_cli("export", *three["files"], "--profile", "three", "-o", probe).code == 0
    back = tmp_path / "back.json"
    result = run_cli("import", probe, "--profile", "three", "-o", back)
    assert result.code == 0, result.stderr
    values = np.array(json.loads(back.read_text())["coefficients"])
    assert np.abs(values - three["coefficients"]).max() <= 1e-12 * np.abs(three["coefficients"]).max()
    # a bare SphericalHarmonics3.toArray() needs to be told the texture it came from
    bare = tmp_path / "bare.json"
    bare.write_text(json.dumps(json.loads(probe.read_text())["object"]["sh"]))
    assert run_cli("import", bare, "--profile", "three", "--texture", "cube", "-o", back).code == 0
    assert np.abs(np.array(json.loads(back.read_text())["coefficients"]) - three["coefficients"]).max() < 1e-12


def test_an_equirect_texture_needs_no_mirror(tmp_path: Path) -> None:
    from conftest import write_exr

    pixels = np.random.default_rng(2).uniform(0, 1, (32, 64, 3)).astype(np.float32)
    image = write_exr(tmp_path / "e.exr", pixels)
    assert run_cli("export", image, "--profile", "three", "-o", tmp_path / "p.json").code == 0
    exported = np.array(json.loads((tmp_path / "p.json").read_text())["object"]["sh"]).reshape(9, 3)
    assert np.abs(exported - reference.project(pixels, 3)).max() < 1e-12


def test_a_function_emitted_for_three_lights_threes_world(three, tmp_path: Path) -> None:
    from shgen.languages import LANGUAGES

    snippet = tmp_path / "three.glsl"
    words = ["--lang", "glsl", "--quantity", "irradiance", "--profile", "three"]
    result = run_cli("emit", *three["files"], *words, "-o", snippet)
    assert result.code == 0, result.stderr
    text = snippet.read_text()
    assert "three.js's world for a CubeTexture" in text
    output = LANGUAGES["glsl"].run(text, "shIrradiance", three["normals"], None)
    generated = np.array(three["irradiance"]["generated"])  # three's own probe, by three's own code
    assert np.abs(output - generated).max() <= 1e-5 * np.abs(generated).max()
    assert run_cli("validate", snippet).code == 0
    both = run_cli("emit", *three["files"], *words, "--frame", "unity", "-o", tmp_path / "x.glsl")
    assert both.code == 2 and "give --frame or --profile, not both" in both.stderr
