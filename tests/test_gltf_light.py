"""The glTF light (export --profile gltf) as Babylon.js's own loader lights a model with it, in
Node (tests/engines/babylon_gltf.mjs: @babylonjs/loaders' EXT_lights_image_based on a NullEngine,
only the GPU upload stubbed): the irradiance at the model's normals, a surface facing the map's
one bright disc, and each specular mip as the GPU would sample it (the PNG decoded, uploaded
with the texture's UNPACK_FLIP_Y, read by the GL cube-map table, decoded from RGBD as Babylon's
fromRGBD) against a brute-force GGX integral of the map written here from the published
formulas. The files validate against the extension's JSON schemas (tests/data/gltf-schema)."""

from __future__ import annotations

import base64
import json
import math
import struct
from pathlib import Path
from urllib.parse import urljoin

import numpy as np
import pytest
import reference
from conftest import run_cli, run_engine, write_exr

HEIGHT = 128
DISC = np.array([0.7, 0.3, -0.65])
DISC /= np.linalg.norm(DISC)
DISC_COS = math.cos(math.radians(12.0))
SCHEMAS = Path(__file__).parent / "data" / "gltf-schema"
EXTENSION = "EXT_lights_image_based"


def _sky() -> np.ndarray:
    """A dim, smooth sky with one bright disc (12 degrees across at radius)."""
    d = reference.equirect_directions(HEIGHT, 2 * HEIGHT)
    sky = 0.05 + 0.08 * np.clip(d, 0, None) + 0.04 * np.clip(-d[..., [2, 0, 1]], 0, None) ** 2
    disc = (d @ DISC > DISC_COS)[..., None] * np.array([9.0, 8.0, 6.5])
    return (sky + disc).astype(np.float32)


def _model(normals: np.ndarray) -> dict:
    """A glTF mesh whose vertices carry the normals (three to a triangle), as a data URI."""
    count = len(normals) + (-len(normals)) % 3
    normals = np.concatenate([normals, np.tile(normals[:1], (count - len(normals), 1))]).astype(np.float32)
    positions = np.random.default_rng(5).random((count, 3)).astype(np.float32)
    data = positions.tobytes() + normals.tobytes()
    size = positions.nbytes
    return {
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"metallicFactor": 0.0, "roughnessFactor": 1.0}}],
        "buffers": [
            {"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": size},
            {"buffer": 0, "byteOffset": size, "byteLength": size},
        ],
        "accessors": [
            {
                "bufferView": 0,
                "componentType": 5126,
                "count": count,
                "type": "VEC3",
                "min": positions.min(0).tolist(),
                "max": positions.max(0).tolist(),
            },
            {"bufferView": 1, "componentType": 5126, "count": count, "type": "VEC3"},
        ],
    }


def _with_model(light_document: dict, normals: np.ndarray) -> dict:
    """The light's file with the model added and a scene that uses both."""
    document = dict(light_document)
    document.update(_model(normals))
    document["scene"] = 0
    document["scenes"] = [{"nodes": [0], "extensions": {EXTENSION: {"light": 0}}}]
    return document


NORMALS = np.concatenate([reference.check_normals(90), DISC[None]])


@pytest.fixture(scope="module")
def exported(tmp_path_factory) -> dict:
    folder = tmp_path_factory.mktemp("gltf")
    sky = write_exr(folder / "sky.exr", _sky())
    outputs = {}
    for handedness in ("both", "left"):
        light = folder / f"light-{handedness}.json"
        result = run_cli(
            "export", sky, "--profile", "gltf", "--specular-size", "64", "--gltf-handedness", handedness, "-o", light
        )
        assert result.code == 0, result.stderr
        outputs[handedness] = light
    scene = folder / "scene.gltf"
    embedded = folder / "embedded.json"
    result = run_cli(
        "export", sky, "--profile", "gltf", "--specular-size", "64", "--specular-images", "embedded",
        "-o", embedded, "--gltf-scene", scene,
    )  # fmt: skip
    assert result.code == 0, result.stderr
    plain = folder / "plain.json"
    assert run_cli("bake", sky, "-o", plain).code == 0
    coefficients = np.array(json.loads(plain.read_text())["coefficients"])
    cases, names = [], []
    for handedness, light in outputs.items():
        document = json.loads(light.read_text())
        files = {
            image["uri"]: base64.b64encode((folder / image["uri"]).read_bytes()).decode()
            for image in document["images"]
        }
        for right in (False, True):
            cases.append({"gltf": _with_model(document, NORMALS), "files": files, "rightHanded": right})
            names.append((handedness, right))
    scene_document = json.loads(scene.read_text())
    scene_document.update(_model(NORMALS))
    scene_document["scenes"][0]["nodes"] = [0]
    cases.append({"gltf": scene_document, "files": {}, "rightHanded": False})
    names.append(("scene", False))
    answers = run_engine("babylon_gltf.mjs", {"cases": cases})["cases"]
    return {
        "folder": folder,
        "sky": sky,
        "lights": outputs,
        "scene": scene,
        "embedded": embedded,
        "coefficients": coefficients,
        "babylon": dict(zip(names, answers, strict=True)),
        "shgen": reference.evaluate(coefficients, NORMALS, "radiance"),  # E / pi at glTF normals
    }


def _peak_deviation(a: object, b: object) -> float:
    a, b = np.array(a), np.array(b)
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.mark.parametrize("right_handed", [False, True])
def test_babylons_loader_lights_the_model_by_the_map_in_both_scenes(exported, right_handed: bool) -> None:
    babylon = exported["babylon"][("both", right_handed)]
    assert babylon["defines"]["REFLECTIONMAP_OPPOSITEZ"] is right_handed
    assert babylon["defines"]["USESPHERICALFROMREFLECTIONMAP"]
    assert _peak_deviation(babylon["irradiance"], exported["shgen"]) <= 1e-5


def test_the_root_node_mirrors_x_in_the_left_handed_scene(exported) -> None:
    """What the loader itself does to a model: its world normals are (-x, y, z) of the glTF's."""
    left = np.array(exported["babylon"][("both", False)]["normals"])
    right = np.array(exported["babylon"][("both", True)]["normals"])
    assert np.abs(left - NORMALS * [-1, 1, 1]).max() < 1e-6
    assert np.abs(right - NORMALS).max() < 1e-6


def test_a_surface_facing_the_disc_gets_the_disc(exported) -> None:
    """The issue's case: the light of the one bright disc on the surface that faces it, against
    the true irradiance (brute force over the texels) and against what a light stored in
    glTF's frame without the loader's mirror (shgen's earlier export) gave."""
    truth = reference.brute_force_irradiance(_sky(), DISC[None])[0] / np.pi
    sh = exported["shgen"][-1]
    for right in (False, True):
        lit = np.array(exported["babylon"][("both", right)]["irradiance"][-1])
        assert np.abs(lit - sh).max() <= 1e-5 * np.abs(sh).max()
        assert np.abs(lit - truth).max() <= 0.05 * truth.max()
    mirrored = reference.evaluate(exported["coefficients"], (DISC * [-1, 1, 1])[None], "radiance")[0]
    opposite = reference.evaluate(exported["coefficients"], (DISC * [1, 1, -1])[None], "radiance")[0]
    assert mirrored.max() < 0.4 * truth.max() and opposite.max() < 0.4 * truth.max(), (mirrored, opposite, truth)


def test_without_the_half_turn_only_the_left_handed_scene_is_right(exported) -> None:
    """--gltf-handedness left: no rotation; a right-handed scene sees the map turned half a
    turn about +Y, (x, y, z) -> (-x, y, -z)."""
    left = exported["babylon"][("left", False)]
    right = exported["babylon"][("left", True)]
    assert _peak_deviation(left["irradiance"], exported["shgen"]) <= 1e-5
    turned = reference.evaluate(exported["coefficients"], NORMALS * [-1, 1, -1], "radiance")
    assert _peak_deviation(right["irradiance"], turned) <= 1e-5
    assert _peak_deviation(right["irradiance"], exported["shgen"]) > 0.1


# --- the specular cube, as the GPU would sample it -------------------------------------------


def _png_rgba(data: bytes) -> np.ndarray:
    import OpenImageIO as oiio

    path = Path("/dev/shm") if Path("/dev/shm").is_dir() else Path("/tmp")
    file = path / f"shgen-test-{id(data)}.png"
    file.write_bytes(data)
    try:
        config = oiio.ImageSpec()
        config.attribute("oiio:UnassociatedAlpha", 1)  # as createImageBitmap(premultiplyAlpha: "none")
        image = oiio.ImageBuf(str(file), 0, 0, config)
        pixels = image.get_pixels(oiio.UINT8)
        assert image.spec().nchannels == 4
        return np.asarray(pixels)
    finally:
        file.unlink()


def _gl_texel_direction(face: int, row: int, column: int, size: int) -> np.ndarray:
    """The direction a GL cube map reads texel (row, column) of a face's data at: s = (column +
    0.5) / N, t = (row + 0.5) / N, sc = 2 s - 1, tc = 2 t - 1, by the GL specification's
    major-axis table (OpenGL 4.6, table 8.19)."""
    sc, tc = 2 * (column + 0.5) / size - 1, 2 * (row + 0.5) / size - 1
    vector = {
        0: (1, -tc, -sc),
        1: (-1, -tc, sc),
        2: (sc, 1, tc),
        3: (sc, -1, -tc),
        4: (sc, -tc, 1),
        5: (-sc, -tc, -1),
    }[face]
    return np.array(vector, dtype=np.float64) / np.linalg.norm(vector)


def _from_rgbd(texel: np.ndarray) -> np.ndarray:
    """helperFunctions.fx: fromRGBD(rgbd) = toLinearSpace(rgbd.rgb) / rgbd.a, toLinearSpace =
    pow(c, 2.2) (LinearEncodePowerApprox, without USE_EXACT_SRGB_CONVERSIONS)."""
    values = np.asarray(texel, dtype=np.float64) / 255.0
    return values[:3] ** 2.2 / values[3]


def _ggx_prefiltered(pixels: np.ndarray, r: np.ndarray, alpha: float) -> np.ndarray:
    """sum L D(h) (n.l)+ dOmega / sum D(h) (n.l)+ dOmega with n = v = r, h = normalize(r + l),
    D(h) = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2) (Walter et al. 2007; the split-sum
    prefilter of Karis 2013); alpha 0: the texel at r."""
    height, width = pixels.shape[:2]
    if alpha == 0:
        u = 0.5 + math.atan2(r[2], r[0]) / (2 * math.pi)
        v = 0.5 - math.asin(max(-1.0, min(1.0, r[1]))) / math.pi
        return pixels[min(int(v * height), height - 1), int(u * width) % width].astype(np.float64)
    directions = reference.equirect_directions(height, width).reshape(-1, 3)
    omega = reference.equirect_solid_angles(height, width).reshape(-1)
    h = directions + r
    h /= np.linalg.norm(h, axis=1, keepdims=True)
    nh = h @ r
    distribution = alpha**2 / (np.pi * (nh**2 * (alpha**2 - 1) + 1) ** 2)
    weight = distribution * np.clip(directions @ r, 0, None) * omega
    return (weight[:, None] * pixels.reshape(-1, 3)).sum(0) / weight.sum()


@pytest.mark.parametrize("case", [("both", False), ("both", True), ("left", False), ("scene", False)])
def test_each_specular_mip_is_the_ggx_integral_of_the_map(exported, case) -> None:
    """Every mip the loader uploads, read by the GPU at a texel's centre (the data as uploaded
    with the texture's UNPACK_FLIP_Y, the GL table, RGBD decoded as Babylon's shader does), is
    the GGX prefilter of the map, for roughness mip / (mips - 1), at the glTF direction whose
    reflection the shader samples there: the loader's own lookup (fitted to its cube coordinates
    of the model's normals), inverted. Within 1% of the value plus 0.3% of the mip's brightest
    (RGBD's 8 bits alone are worth 0.2 to 1%)."""
    babylon = exported["babylon"][case]
    lookup, *_ = np.linalg.lstsq(NORMALS, np.array(babylon["lookups"]), rcond=None)  # s = n @ lookup
    assert np.abs(np.array(babylon["lookups"]) - NORMALS @ lookup).max() < 1e-6
    uploads = babylon["uploads"]
    levels = sorted({u["level"] for u in uploads})
    assert levels == [0, 1, 2] and babylon["size"] == 64
    assert babylon["defines"]["RGBDREFLECTION"] and not babylon["defines"]["USE_EXACT_SRGB_CONVERSIONS"]
    sky = _sky()
    rng = np.random.default_rng(3)
    for level in levels:
        size = 64 >> level
        faces: list[np.ndarray] = [np.zeros(0)] * 6
        for upload in (u for u in uploads if u["level"] == level):
            rgba = _png_rgba(base64.b64decode(upload["png"]))
            assert rgba.shape == (size, size, 4)
            faces[upload["face"]] = rgba[::-1] if upload["invertY"] else rgba  # UNPACK_FLIP_Y_WEBGL
        alpha = (level / (len(levels) - 1)) ** 2
        deviations, values = [], []
        texels = [(f, *rng.integers(0, size, 2)) for f in range(6) for _ in range(8)]
        linear = np.stack([_from_rgbd(faces[f].reshape(-1, 4).T).T.reshape(size, size, 3) for f in range(6)])
        texels.append(np.unravel_index(linear.max(axis=-1).argmax(), linear.shape[:3]))  # the disc's centre
        for face, row, column in texels:
            direction = _gl_texel_direction(face, row, column, size) @ np.linalg.inv(lookup)
            sampled = _from_rgbd(faces[face][row, column])
            expected = _ggx_prefiltered(sky, direction, alpha)
            deviations.append(np.abs(sampled - expected).max())
            values.append(expected.max())
        deviations, values = np.array(deviations), np.array(values)
        assert (deviations <= 0.01 * values + 0.003 * values.max()).all(), (level, (deviations / values).max())


def test_the_mips_are_the_levels_babylon_reads_for_their_roughness_with_linear_specular_lod(exported) -> None:
    """With the texture's linearSpecularLOD (LINEARSPECULARREFLECTION) Babylon reads mip k at
    roughness k / (mips - 1), the extension's mapping. The loader leaves the default,
    getLodFromAlphaG: log2(size alpha) times the scale, so with three mips of 64 a roughness-0.5
    surface reads level 4/3, not 1."""
    babylon = exported["babylon"][("both", False)]
    lods = babylon["lods"]
    assert not lods["linearSpecularLOD"]
    assert np.allclose(lods["linear"], [0.0, 1.0, 2.0], atol=1e-12)
    assert np.allclose(lods["byAlpha"][1:], [2.0 + 2.0 * math.log2(0.5) / 3.0, 2.0], atol=1e-12)


# --- the files ---------------------------------------------------------------------------------


def _validator(name: str):
    import jsonschema
    from referencing import Registry, Resource
    from referencing.jsonschema import DRAFT4

    folder = SCHEMAS / "extensions/2.0/Vendor" / EXTENSION / "schema"
    # light.schema.json's "../../../../specification/..." climbs one folder short of the
    # repository's top, and the scene schema names its references by file name alone: the core
    # schemas are found where those references point, as Khronos's own tools find them.
    climbed = urljoin((folder / "light.schema.json").as_uri(), "../../../../specification/2.0/schema/")
    resources = []
    for path in SCHEMAS.rglob("*.schema.json"):
        resource = Resource(contents=json.loads(path.read_text()), specification=DRAFT4)
        resources.append((path.as_uri(), resource))
        if "specification" in path.parts:
            resources += [((folder / path.name).as_uri(), resource), (climbed + path.name, resource)]
    registry = Registry().with_resources(resources)
    return jsonschema.Draft4Validator({"$ref": (folder / name).as_uri()}, registry=registry)


def test_the_files_validate_against_the_extensions_schema(exported) -> None:
    extension = _validator("glTF.EXT_lights_image_based.schema.json")
    scene = _validator("scene.EXT_lights_image_based.schema.json")
    for path in [*exported["lights"].values(), exported["embedded"], exported["scene"]]:
        document = json.loads(path.read_text())
        extension.validate(document["extensions"][EXTENSION])
        assert EXTENSION in document["extensionsUsed"] and document["asset"]["version"] == "2.0"
        light = document["extensions"][EXTENSION]["lights"][0]
        indices = [i for mip in light["specularImages"] for i in mip]
        assert sorted(indices) == list(range(len(document["images"])))
    scene_document = json.loads(exported["scene"].read_text())
    scene.validate(scene_document["scenes"][0]["extensions"][EXTENSION])
    broken = json.loads(exported["scene"].read_text())["extensions"][EXTENSION]
    del broken["lights"][0]["specularImageSize"]
    assert not extension.is_valid(broken)


def test_beside_and_embedded_hold_the_same_images(exported) -> None:
    beside = json.loads(exported["lights"]["both"].read_text())
    embedded = json.loads(exported["embedded"].read_text())
    scene = json.loads(exported["scene"].read_text())
    assert beside["extensions"] == embedded["extensions"] == scene["extensions"]
    for a, b in zip(beside["images"], embedded["images"], strict=True):
        assert not a["uri"].startswith("data:") and "/" not in a["uri"]
        data = (exported["folder"] / a["uri"]).read_bytes()
        assert b["uri"] == "data:image/png;base64," + base64.b64encode(data).decode()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", data[16:24])[0] in (64, 32, 16)
    assert all(image["uri"].startswith("data:image/png;base64,") for image in scene["images"])
    assert beside["extensions"][EXTENSION]["lights"][0]["specularImageSize"] == 64


def test_the_export_is_the_same_bytes_every_time(exported, tmp_path: Path) -> None:
    again = tmp_path / "light-both.json"
    result = run_cli("export", exported["sky"], "--profile", "gltf", "--specular-size", "64", "-o", again)
    assert result.code == 0, result.stderr
    assert again.read_bytes() == exported["lights"]["both"].read_bytes()
    for image in json.loads(again.read_text())["images"]:
        assert (tmp_path / image["uri"]).read_bytes() == (exported["folder"] / image["uri"]).read_bytes()


def _quaternion(axis: np.ndarray, degrees: float) -> list[float]:
    axis = axis / np.linalg.norm(axis)
    half = math.radians(degrees) / 2
    return [*(axis * math.sin(half)).tolist(), math.cos(half)]


def test_import_is_what_babylons_left_handed_scene_shows(exported, tmp_path: Path) -> None:
    """A light with its own rotation and intensity: import gives the irradiance Babylon's loader
    lights a model with, at its glTF normals, intensity once (Babylon's shader multiplies the
    irradiance by the texture's level, the intensity, a second time)."""
    document = json.loads(exported["lights"]["both"].read_text())
    light = document["extensions"][EXTENSION]["lights"][0]
    light["rotation"] = _quaternion(np.array([0.3, 1.0, -0.2]), 37.0)
    light["intensity"] = 2.0
    turned = tmp_path / "turned.json"
    turned.write_text(json.dumps(document))
    back = tmp_path / "back.json"
    result = run_cli("import", turned, "--profile", "gltf", "-o", back)
    assert result.code == 0, result.stderr
    imported = np.array(json.loads(back.read_text())["coefficients"])
    files = {
        image["uri"]: base64.b64encode((exported["folder"] / image["uri"]).read_bytes()).decode()
        for image in document["images"]
    }
    case = {"gltf": _with_model(document, NORMALS), "files": files, "rightHanded": False}
    babylon = run_engine("babylon_gltf.mjs", {"cases": [case]})["cases"][0]
    assert babylon["level"] == 2.0
    lit = reference.evaluate(imported, NORMALS, "radiance")
    assert _peak_deviation(np.array(babylon["irradiance"]) / 2.0, lit) <= 1e-5


def test_import_of_the_export_is_the_map(exported, tmp_path: Path) -> None:
    for light in exported["lights"].values():
        back = tmp_path / "back.json"
        result = run_cli("import", light, "--profile", "gltf", "-o", back)
        assert result.code == 0, result.stderr
        values = np.array(json.loads(back.read_text())["coefficients"])
        assert np.abs(values - exported["coefficients"][:9]).max() <= 1e-12 * np.abs(values).max()


@pytest.mark.parametrize(
    "rotation",
    [[0, 0, 0, 2], [0, 0, 0, "1"], [0, 0, 1], [float("nan"), 0, 0, 1], [0, 0, 0, 0], [2, 0, 0, 0]],
)
def test_a_bad_rotation_is_refused(tmp_path: Path, rotation: list) -> None:
    rows = [[0.1, 0.1, 0.1]] * 9
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"irradianceCoefficients": rows, "rotation": rotation}).replace("NaN", "NaN"))
    result = run_cli("import", path, "--profile", "gltf", "-o", tmp_path / "out.json")
    assert result.code == 2 and "rotation" in result.stderr and result.stderr.count("\n") == 1
    assert not (tmp_path / "out.json").exists()


def test_a_turned_export_is_the_export_of_the_turned_map(tmp_path: Path) -> None:
    """--rotate turns the specular cube with the irradiance: a quarter yaw of an equirect is its
    columns rolled by a quarter, so the two exports agree (to RGBD's last bit at mip 0, where a
    texel may land on the other side of a column edge, and to 1e-6 for the irradiance)."""
    pixels = _sky()
    plain = write_exr(tmp_path / "sky.exr", pixels)
    rolled = write_exr(tmp_path / "rolled.exr", np.roll(pixels, -pixels.shape[1] // 4, axis=1))
    documents = []
    for source, extra in ((plain, ["--rotate", "90,0,0"]), (rolled, [])):
        out = tmp_path / f"{source.stem}-{len(extra)}.json"
        command = ["export", source, "--profile", "gltf", "--specular-size", "32", "--specular-images", "embedded"]
        result = run_cli(*command, *extra, "-o", out)
        assert result.code == 0, result.stderr
        documents.append(json.loads(out.read_text()))
    lights = [d["extensions"][EXTENSION]["lights"][0] for d in documents]
    a, b = (np.array(light["irradianceCoefficients"]) for light in lights)
    assert np.abs(a - b).max() <= 1e-6 * np.abs(b).max()
    for first, second in zip(documents[0]["images"], documents[1]["images"], strict=True):
        decoded = [
            np.stack([_from_rgbd(px) for px in _png_rgba(base64.b64decode(d["uri"].split(",", 1)[1])).reshape(-1, 4)])
            for d in (first, second)
        ]
        assert np.abs(decoded[0] - decoded[1]).max() <= 0.01 * decoded[1].max()


def test_the_api_embeds_without_an_output_and_refuses_what_has_no_texels(tmp_path: Path) -> None:
    import shgen

    sky = write_exr(tmp_path / "sky.exr", _sky())
    text = shgen.export(sky, profile="gltf", specular_size=32, gltf_scene=tmp_path / "s.gltf")
    document = json.loads(text)
    assert [image["uri"][:22] for image in document["images"]] == ["data:image/png;base64,"] * 12
    assert json.loads((tmp_path / "s.gltf").read_text())["extensions"] == document["extensions"]
    (tmp_path / "s.gltf").unlink()
    assert list(tmp_path.iterdir()) == [sky]
    coefficients = shgen.bake(sky)
    with pytest.raises(shgen.ShgenError, match="texels"):
        shgen.export(coefficients, profile="gltf")
    with pytest.raises(shgen.ShgenError, match="specular"):
        shgen.export(sky, profile="gltf", specular_size=48)
    from shgen.commands.profiles import ExportOptions

    for unset in ("specular_size", "specular_images", "gltf_handedness"):
        options = ExportOptions(profile="gltf", **{unset: None})
        with pytest.raises(shgen.ShgenError, match="takes a value"):
            shgen.export(sky, options=options, output=tmp_path / "light.json")
    assert list(tmp_path.iterdir()) == [sky]


@pytest.mark.parametrize(
    "options",
    [
        ["--profile", "three", "--specular-size", "64"],
        ["--profile", "gltf", "--specular-size", "2048"],
        ["--profile", "gltf", "--specular-size", "16"],
        ["--profile", "gltf", "--specular-size", "x"],
        ["--profile", "gltf", "--gltf-scene", "scene.txt"],
        ["--profile", "gltf", "--gltf-scene", "OUT"],
        ["--profile", "gltf", "--lights", "1"],
    ],
)
def test_export_options_that_cannot_apply_are_refused_before_any_work(tmp_path: Path, options: list) -> None:
    sky = write_exr(tmp_path / "sky.exr", _sky())
    out = tmp_path / "light.json"
    options = [str(out) if o == "OUT" else (str(tmp_path / o) if o.startswith("scene") else o) for o in options]
    result = run_cli("export", sky, *options, "-o", out)
    assert result.code == 2 and result.stderr.count("\n") == 1, result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sky.exr"]


def test_a_map_much_finer_than_the_cube_keeps_its_energy(tmp_path: Path) -> None:
    """One bright texel of a 1024-wide map, 32 times finer than a 32 cube: mip 0 holds its
    energy (radiance times solid angle) whole, as a box filter does, not a sample's luck; and a
    map brighter than float32 sums (3e38 everywhere) gives the same, clipped, with one note."""
    height = 512
    pixels = np.zeros((height, 2 * height, 3), np.float32)
    pixels[200, 333] = 5000.0
    sky = write_exr(tmp_path / "sun.exr", pixels)
    out = tmp_path / "sun.json"
    result = run_cli("export", sky, "--profile", "gltf", "--specular-size", "32", "-o", out)
    assert result.code == 0, result.stderr
    solid = reference.equirect_solid_angles(height, 2 * height)
    energy = float(pixels[..., 0].astype(np.float64).ravel() @ solid.ravel())
    document = json.loads(out.read_text())
    faces = [_png_rgba((tmp_path / image["uri"]).read_bytes()) for image in document["images"][:6]]
    total = sum(float(_from_rgbd(face.reshape(-1, 4).T)[0] @ reference.face_solid_angles(32).ravel()) for face in faces)
    assert abs(total - energy) <= 0.01 * energy, (total, energy)  # RGBD's 8 bits there: 0.5 to 1%
    huge = write_exr(tmp_path / "huge.exr", np.full((16, 32, 3), 3e38, np.float32))
    result = run_cli("export", huge, "--profile", "gltf", "--specular-size", "32", "-o", tmp_path / "huge.json")
    assert result.code == 0 and result.stderr.count("\n") == 1 and "clipped" in result.stderr, result.stderr
    assert "inf" not in result.stderr and "Warning" not in result.stderr
