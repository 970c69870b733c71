"""The Unity profile against Unity's published formulas, written out here: the panoramic
skybox's mapping (Skybox-Panoramic.shader's ToRadialCoords: u = 0.5 - atan2(z, x) / 2 pi,
v = 1 - acos(y) / pi), the seven constants from SphericalHarmonicsL2 as Unity's documentation's
SHToShaderCoefficients packs them, and ShadeSH9 (UnityCG.cginc: SHEvalLinearL0L1 and
SHEvalLinearL2), which must give shgen's E / pi at the same texel's direction."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import reference
from conftest import run_cli, write_exr


def _unity_uv(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x, y, z = direction[..., 0], direction[..., 1], direction[..., 2]
    return 0.5 - np.arctan2(z, x) / (2 * math.pi), 1.0 - np.arccos(np.clip(y, -1, 1)) / math.pi


def _shade_sh9(constants: dict, n: np.ndarray) -> np.ndarray:
    """UnityCG.cginc's ShadeSH9 for normals n (Unity's world), linear colour space."""
    normal4 = np.concatenate([n, np.ones((len(n), 1))], axis=1)
    vb = normal4[:, [0, 1, 2, 2]] * normal4[:, [1, 2, 2, 0]]  # normal.xyzz * normal.yzzx
    vc = n[:, 0] ** 2 - n[:, 1] ** 2
    result = np.zeros((len(n), 3))
    for channel, suffix in enumerate("rgb"):
        result[:, channel] = normal4 @ constants[f"unity_SHA{suffix}"] + vb @ constants[f"unity_SHB{suffix}"]
    return result + vc[:, None] * np.array(constants["unity_SHC"][:3])


def _sh_to_shader_constants(sh: np.ndarray) -> dict:
    """SphericalHarmonicsL2 sh[rgb, i] to unity_SHAr .. unity_SHC, as Unity's manual packs them."""
    constants = {}
    for i, suffix in enumerate("rgb"):
        constants[f"unity_SHA{suffix}"] = [sh[i, 3], sh[i, 1], sh[i, 2], sh[i, 0] - sh[i, 6]]
        constants[f"unity_SHB{suffix}"] = [sh[i, 4], sh[i, 5], sh[i, 6] * 3.0, sh[i, 7]]
    constants["unity_SHC"] = [sh[0, 8], sh[1, 8], sh[2, 8], 1.0]
    return constants


def test_the_skybox_mapping_is_shgens_with_z_negated() -> None:
    directions = reference.equirect_directions(32, 64)
    rows, columns = np.mgrid[0:32, 0:64]
    u, v = _unity_uv(directions * [1.0, 1.0, -1.0])  # the texel's direction in Unity's world
    assert np.allclose(np.mod(u, 1.0), (columns + 0.5) / 64, atol=1e-12)
    assert np.allclose(v, 1.0 - (rows + 0.5) / 32, atol=1e-12)  # Unity's v counts from the bottom


def test_shade_sh9_on_the_export_is_shgens_function(tmp_path: Path) -> None:
    pixels = np.random.default_rng(8).uniform(0.0, 2.0, (48, 96, 3)).astype(np.float32)
    pixels[5:12, 60:70] += 20.0  # something lopsided, so that a wrong frame shows
    image = write_exr(tmp_path / "sky.exr", pixels)
    exported = tmp_path / "unity.json"
    result = run_cli("export", image, "--profile", "unity", "-o", exported)
    assert result.code == 0, result.stderr
    document = json.loads(exported.read_text())
    sh = np.array(document["SphericalHarmonicsL2"]).reshape(3, 9)
    packed = _sh_to_shader_constants(sh)
    for name, values in packed.items():
        assert np.allclose(document[name], values, rtol=1e-15, atol=0), name
    normals = reference.check_normals(512)  # Unity's world
    expected = reference.evaluate(reference.project(pixels, 3), normals * [1.0, 1.0, -1.0], "radiance")
    assert np.abs(_shade_sh9(document, normals) - expected).max() <= 1e-9 * np.abs(expected).max()
    plain = reference.evaluate(reference.project(pixels, 3), normals, "radiance")
    assert np.abs(_shade_sh9(document, normals) - plain).max() > 0.02 * np.abs(plain).max()
    back = tmp_path / "back.json"
    assert run_cli("import", exported, "--profile", "unity", "-o", back).code == 0
    values = np.array(json.loads(back.read_text())["coefficients"])
    assert np.abs(values - reference.project(pixels, 3)).max() <= 1e-9 * np.abs(values).max()


def test_an_emitted_function_for_unity_takes_unity_normals(tmp_path: Path) -> None:
    from shgen.languages import LANGUAGES

    pixels = np.random.default_rng(9).uniform(0.0, 2.0, (48, 96, 3)).astype(np.float32)
    pixels[30:40, 10:20] += 20.0
    image = write_exr(tmp_path / "sky.exr", pixels)
    snippet = tmp_path / "unity.hlsl"
    assert run_cli("emit", image, "--lang", "hlsl", "--profile", "unity", "-o", snippet).code == 0
    normals = reference.check_normals(256)
    expected = reference.evaluate(reference.project(pixels, 3), normals * [1.0, 1.0, -1.0], "radiance")
    output = LANGUAGES["hlsl"].run(snippet.read_text(), "shRadiance", normals, None)
    assert np.abs(output - expected).max() <= 1e-5 * np.abs(expected).max()


# SRP Core's CUBEMAP_FACE_BASIS_MAPPING (Unity-Technologies/Graphics, Packages/com.unity.render-
# pipelines.core/ShaderLibrary/Sampling/Sampling.hlsl): per face +X -X +Y -Y +Z -Z, the world
# vectors of the face's x (columns, left to right), y (rows, top to bottom) and its centre.
UNITY_FACE_BASIS = [
    ((0, 0, -1), (0, -1, 0), (1, 0, 0)),
    ((0, 0, 1), (0, -1, 0), (-1, 0, 0)),
    ((1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ((1, 0, 0), (0, 0, -1), (0, -1, 0)),
    ((1, 0, 0), (0, -1, 0), (0, 0, 1)),
    ((-1, 0, 0), (0, -1, 0), (0, 0, -1)),
]


def test_a_unity_cubemap_texel_has_shgens_coordinates_in_unitys_world() -> None:
    size = 8
    nvc = (np.arange(size) + 0.5) * 2 / size - 1
    y, x = np.meshgrid(nvc, nvc, indexing="ij")
    for face, (along_x, along_y, centre) in enumerate(UNITY_FACE_BASIS):
        unity = x[..., None] * along_x + y[..., None] * along_y + np.array(centre)
        unity /= np.linalg.norm(unity, axis=-1, keepdims=True)
        assert np.allclose(unity, reference.face_directions(size, face), atol=1e-12)


def test_shade_sh9_on_the_export_of_cube_faces_is_shgens_function(tmp_path: Path) -> None:
    faces = []
    for face in range(6):
        d = reference.face_directions(16, face)
        faces.append((0.5 + np.clip(d[..., [0, 1, 2]] + 0.5 * d[..., [2, 0, 1]], 0, None) ** 2).astype(np.float32))
    files = [write_exr(tmp_path / f"f{k}.exr", face) for k, face in enumerate(faces)]
    exported = tmp_path / "unity.json"
    result = run_cli("export", *files, "--profile", "unity", "-o", exported)
    assert result.code == 0, result.stderr
    document = json.loads(exported.read_text())
    assert document["texture"] == "cube"
    normals = reference.check_normals(512)  # Unity's world
    expected = reference.evaluate(reference.project(faces, 3), normals, "radiance")
    assert np.abs(_shade_sh9(document, normals) - expected).max() <= 1e-9 * np.abs(expected).max()
    back = tmp_path / "back.json"
    assert run_cli("import", exported, "--profile", "unity", "-o", back).code == 0
    values = np.array(json.loads(back.read_text())["coefficients"])
    assert np.abs(values - reference.project(faces, 3)).max() <= 1e-9 * np.abs(values).max()


def test_a_unity_include_takes_unity_normals_in_every_form_and_precision(tmp_path: Path) -> None:
    """--lang unity-hlsl: Unity's world normals (normalWS), half for medium precision, compiled
    by glslang's HLSL front end and run like the HLSL target, at Unity's world directions."""
    from shgen.languages import LANGUAGES

    pixels = np.random.default_rng(10).uniform(0.0, 2.0, (48, 96, 3)).astype(np.float32)
    pixels[8:16, 40:52] += 15.0
    image = write_exr(tmp_path / "sky.exr", pixels)
    normals = reference.check_normals(256)  # Unity's world
    coefficients = reference.project(pixels, 3)
    batch = []
    for form in ("folded", "packed", "recurrence"):
        for precision in ("high", "medium"):
            for quantity in ("radiance", "irradiance"):
                name = f"sh_{form}_{precision}_{quantity}"
                snippet = tmp_path / f"{name}.hlsl"
                result = run_cli(
                    "emit", image, "--lang", "unity-hlsl", "--form", form, "--precision", precision,
                    "--quantity", quantity, "--name", name, "-o", snippet,
                )  # fmt: skip
                assert result.code == 0, result.stderr
                text = snippet.read_text()
                assert f"float3 {name}(float3 normalWS)" in text and "Unity's world" in text
                assert ("half3" in text) == (precision == "medium") and "min16float" not in text
                constants = None
                if form == "packed":
                    constants = np.array(
                        [v["value"] for v in json.loads(Path(f"{snippet}.json").read_text())["vectors"]]
                    )
                batch.append((name, quantity, precision, text, constants))
    checked = run_cli(
        "validate", tmp_path / "sh_folded_high_radiance.hlsl", tmp_path / "sh_packed_medium_irradiance.hlsl"
    )
    assert checked.code == 0 and checked.stdout.count(" ok") == 2, checked.stdout + checked.stderr
    outputs = LANGUAGES["unity-hlsl"].run_batch([(text, name, c) for name, _, _, text, c in batch], normals)
    for (name, quantity, precision, _, _), output in zip(batch, outputs, strict=True):
        expected = reference.evaluate(coefficients, normals * [1.0, 1.0, -1.0], quantity)
        tolerance = 1e-5 if precision == "high" else 2e-3  # medium: the half body's rounding bound
        assert np.abs(output - expected).max() <= tolerance * np.abs(expected).max(), name


def test_a_unity_include_refuses_another_world(tmp_path: Path) -> None:
    image = write_exr(tmp_path / "sky.exr", np.ones((8, 16, 3), np.float32))
    other = run_cli("emit", image, "--lang", "unity-hlsl", "--profile", "three", "-o", tmp_path / "a.hlsl")
    assert other.code == 2
    assert other.stderr.strip() == (
        "shgen: error: --lang unity-hlsl takes normals in the world of --profile unity: --profile three cannot apply"
    )
    framed = run_cli("emit", image, "--lang", "unity-hlsl", "--frame", "blender", "-o", tmp_path / "b.hlsl")
    assert framed.code == 2 and "give --frame or --lang unity-hlsl, not both" in framed.stderr
    assert not any((tmp_path / name).exists() for name in ("a.hlsl", "b.hlsl"))
