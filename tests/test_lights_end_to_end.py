"""Compact lights from the file to the executed snippet (issue 10): a smooth sky with a disc sun
0.5 degrees across and 1e4 times as bright, from an equirect and from six faces, baked with
--lights, emitted in every language, form and precision and run by the real toolchains; the
result must be within 0.5% of the maximum of the irradiance integrated by tests/reference.py
from the texels. The coefficient file carries the light; --lights auto leaves a map without
one byte-identical to --lights 0 and is never worse than no lights on the samples."""

from __future__ import annotations

import json
import math
import shlex
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, world_languages, write_exr
from test_lights import HEIGHT, PLACES, SUN, SUN_SOLID_ANGLE, _angle, _equirect, _faces, _sky

from shgen.languages import LANGUAGES

WORLD_LANGUAGES = {name: LANGUAGES[name] for name in world_languages()}

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
VARIANTS = [
    (form, precision)
    for form in ("folded", "folded-uniform", "packed", "recurrence")
    for precision in ("high", "medium")
]
# The model's own error (order 3 of the sky plus the exact light) is far below this; medium
# precision adds half's rounding of a result near 1 (2^-11 relative, a few times over).
TOLERANCE = {"high": 5e-3, "medium": 6e-3}


def _sun_files(folder: Path, layout: str) -> tuple[list[Path], np.ndarray | list[np.ndarray]]:
    centre = PLACES["generic"]
    if layout == "equirect":
        pixels = _equirect([(centre, SUN)])
        return [write_exr(folder / "sun.exr", pixels)], pixels
    faces = _faces([(centre, SUN)])
    return [write_exr(folder / f"sun-{k}.exr", face) for k, face in enumerate(faces)], faces


@pytest.fixture(scope="module")
def sun_maps(tmp_path_factory) -> dict[str, tuple[list[Path], object, Path]]:
    """Per layout: the image files, their pixels, and the coefficient file baked with one light."""
    made = {}
    for layout in ("equirect", "faces"):
        folder = tmp_path_factory.mktemp(layout)
        files, pixels = _sun_files(folder, layout)
        baked = folder / "sun.json"
        result = run_cli("bake", *files, "--lights", 1, "-o", baked)
        assert result.code == 0, result.stderr
        made[layout] = (files, pixels, baked)
    return made


@pytest.mark.parametrize("layout", ["equirect", "faces"])
def test_the_coefficient_file_carries_the_light(sun_maps, layout: str) -> None:
    _, _, baked = sun_maps[layout]
    document = json.loads(baked.read_text())
    (light,) = document["lights"]
    assert set(light) == {"direction", "irradiance", "angular_radius_degrees"}
    assert _angle(light["direction"], PLACES["generic"]) < 0.25
    assert np.allclose(light["irradiance"], SUN * SUN_SOLID_ANGLE, rtol=0.01)
    assert 0.0 < light["angular_radius_degrees"] < 2.0
    search = document["light_search"]
    assert (search["requested"], search["found"], search["kept"]) == (1, 1, 1)
    without, with_light = search["max_irradiance_error_by_count"]
    assert with_light < 0.2 * without


@pytest.mark.parametrize("layout", ["equirect", "faces"])
@pytest.mark.parametrize("lang", sorted(WORLD_LANGUAGES))
def test_every_language_form_and_precision_is_within_half_a_percent(
    sun_maps, tmp_path: Path, layout: str, lang: str
) -> None:
    _, pixels, baked = sun_maps[layout]
    normals = reference.check_normals(512)
    truth = reference.brute_force_irradiance(pixels, normals)
    language = LANGUAGES[lang]
    snippets, batch = [], []
    for number, (form, precision) in enumerate(VARIANTS):
        snippet = tmp_path / f"sun-{form}-{precision}{language.extensions[0]}"
        options = ["--lang", lang, "--form", form, "--precision", precision, "--quantity", "irradiance"]
        result = run_cli("emit", baked, *options, "--name", f"sunlit{number}", "-o", snippet)
        assert result.code == 0, result.stderr
        text = snippet.read_text()
        assert "max(dot(" in text and "Lights: 1 compact light(s)" in text
        constants = None
        if form in ("packed", "folded-uniform"):  # the run-time constants, as the engine uploads them
            document = json.loads(Path(f"{snippet}.json").read_text())
            constants = np.array([vector["value"] for vector in document["vectors"]], dtype=np.float32)
            if form == "packed":
                assert document["vectors"][-2]["multiplies"] == "light 1: direction x y z -"
        batch.append((text, f"sunlit{number}", constants))
        snippets.append(snippet)
    for (form, precision), output in zip(VARIANTS, language.run_batch(batch, normals), strict=True):
        deviation = float(np.abs(output - truth).max() / np.abs(truth).max())
        assert deviation <= TOLERANCE[precision], (form, precision, deviation)
    if layout == "equirect":  # validate checks the light terms too, against its own reference
        checked = run_cli("validate", "--format", "json", *snippets)
        assert checked.code == 0, checked.stdout
        assert all(entry["ok"] for entry in json.loads(checked.stdout)["snippets"])


def test_the_light_divides_by_pi_for_radiance_and_leaves_the_sky_field(sun_maps, tmp_path: Path) -> None:
    _, pixels, baked = sun_maps["equirect"]
    normals = reference.check_normals(256)
    truth = reference.brute_force_irradiance(pixels, normals) / math.pi
    snippet = tmp_path / "radiance.glsl"
    assert run_cli("emit", baked, "--lang", "glsl", "-o", snippet).code == 0
    output = LANGUAGES["glsl"].run(snippet.read_text(), "shRadiance", normals, None)
    assert np.abs(output - truth).max() <= 5e-3 * np.abs(truth).max()
    sky = tmp_path / "sky.glsl"
    assert run_cli("emit", baked, "--lang", "glsl", "--quantity", "sky", "-o", sky).code == 0
    text = sky.read_text()
    assert "max(dot(" not in text and "not part of the returned sky field" in text
    # the sky field is the residual's: the smooth gradient, with no sun and no hole
    field = LANGUAGES["glsl"].run(text, "shSky", normals, None)
    assert np.abs(field - _sky(normals)).max() <= 2e-2 * float(_sky(normals).max())


def test_emitting_from_the_image_is_emitting_from_its_file(sun_maps, tmp_path: Path) -> None:
    files, _, baked = sun_maps["faces"]
    from_images, from_file = tmp_path / "images.hlsl", tmp_path / "file.hlsl"
    assert run_cli("emit", *files, "--lights", 1, "--lang", "hlsl", "-o", from_images).code == 0
    assert run_cli("emit", baked, "--lang", "hlsl", "-o", from_file).code == 0

    def body(path: Path) -> list[str]:
        return [
            line
            for line in path.read_text().splitlines()
            if not line.startswith(("// Source", "// Options", "// Regen"))
        ]

    assert body(from_images) == body(from_file)


def test_auto_finds_nothing_in_a_smooth_sky_and_changes_no_byte(tmp_path: Path) -> None:
    sky = write_exr(tmp_path / "sky.exr", _sky(reference.equirect_directions(HEIGHT, 2 * HEIGHT)))
    snippet = tmp_path / "sky.glsl"
    assert run_cli("emit", sky, "--lang", "glsl", "-o", snippet).code == 0
    plain = snippet.read_bytes()
    result = run_cli("emit", sky, "--lang", "glsl", "--lights", "auto", "-o", snippet)
    assert result.code == 0, result.stderr
    assert snippet.read_bytes() == plain


def test_auto_that_takes_a_light_says_so_and_its_banner_reproduces_it(sun_maps, tmp_path: Path) -> None:
    files, _, _ = sun_maps["equirect"]
    snippet = tmp_path / "auto.glsl"
    assert run_cli("emit", *files, "--lang", "glsl", "--lights", "auto", "-o", snippet).code == 0
    first = snippet.read_text()
    assert "Lights chosen by --lights auto: of the 1 found, the first 1 give the least error" in first
    regenerate = next(line for line in first.splitlines() if line.startswith("// Regenerate: shgen emit "))
    assert " --lights auto " in regenerate
    words = shlex.split(regenerate.removeprefix("// Regenerate: shgen "))
    assert run_cli(*words).code == 0 and snippet.read_text() == first


@pytest.mark.parametrize("name", ["studio", "forest", "courtyard"])
def test_auto_is_never_worse_than_no_lights_on_the_samples(tmp_path: Path, name: str) -> None:
    pixels = reference.read_image(SAMPLES / f"{name}.exr")[..., :3]
    normals = reference.check_normals(256)
    truth = reference.brute_force_irradiance(pixels, normals)
    errors = {}
    for lights in ("0", "auto"):
        output = tmp_path / f"{name}-{lights}.json"
        result = run_cli("bake", SAMPLES / f"{name}.exr", "--lights", lights, "-o", output)
        assert result.code == 0, result.stderr
        document = json.loads(output.read_text())
        model = reference.evaluate(np.array(document["coefficients"]), normals, "irradiance")
        for light in document.get("lights", []):
            model += np.maximum(normals @ np.array(light["direction"]), 0.0)[:, None] * np.array(light["irradiance"])
        errors[lights] = float(np.abs(model - truth).max() / np.abs(truth).max())
    assert errors["auto"] <= errors["0"] * (1 + 1e-9)
    if name == "studio":  # four lamps: taking them cuts the error by more than half
        assert errors["auto"] < 0.5 * errors["0"]


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["--lights", "9"], "the number of lights must be from 0 to 8, got 9"),
        (["--lights", "-1"], "the number of lights must be from 0 to 8, got -1"),
        (["--lights", "some"], "expected a number of lights or auto, got 'some'"),
    ],
)
def test_a_bad_light_count_is_refused(tmp_path: Path, words: list[str], message: str) -> None:
    sky = write_exr(tmp_path / "sky.exr", np.ones((8, 16, 3), np.float32))
    result = run_cli("bake", sky, *words, "-o", tmp_path / "out.json")
    assert result.code == 2 and message in result.stderr and len(result.stderr.splitlines()) == 1
    assert not (tmp_path / "out.json").exists()


@pytest.mark.parametrize(
    ("lights", "message"),
    [
        ("{}", "'lights' must be a list"),
        ('[{"direction": [0, 1], "irradiance": [1, 1, 1]}]', "light 0: its direction must be three numbers"),
        ('[{"direction": [0, 0, 0], "irradiance": [1, 1, 1]}]', "light 0: its direction is zero"),
        (
            '[{"direction": [0, 1, 0], "irradiance": [1, -1, 1]}]',
            "light 0: its irradiance must be three numbers from 0",
        ),
        ('[{"direction": [0, 1, 0], "irradiance": [1, 1, 1], "angular_radius_degrees": 95}]', "from 0 up to 90"),
    ],
)
def test_a_bad_light_in_a_coefficient_file_is_refused(tmp_path: Path, lights: str, message: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text('{"order": 1, "coefficients": [[1, 1, 1]], "lights": ' + lights + "}")
    result = run_cli("emit", path, "--lang", "glsl", "-o", tmp_path / "out.glsl")
    assert result.code == 2 and message in result.stderr and len(result.stderr.splitlines()) == 1
    assert not (tmp_path / "out.glsl").exists()


def test_a_hand_written_light_is_normalized_and_lights_the_snippet(tmp_path: Path) -> None:
    path = tmp_path / "hand.json"
    path.write_text(
        '{"order": 1, "coefficients": [[0, 0, 0]], "lights": [{"direction": [0, 2, 0], "irradiance": [1, 2, 3]}]}'
    )
    snippet = tmp_path / "hand.glsl"
    assert run_cli("emit", path, "--lang", "glsl", "--quantity", "irradiance", "-o", snippet).code == 0
    normals = np.array([[0.0, 1.0, 0.0], [0.6, 0.8, 0.0], [0.0, -1.0, 0.0]])
    output = LANGUAGES["glsl"].run(snippet.read_text(), "shIrradiance", normals, None)
    assert np.allclose(output, [[1, 2, 3], [0.8, 1.6, 2.4], [0, 0, 0]], atol=1e-6)


def test_the_python_api_carries_the_lights(sun_maps) -> None:
    from shgen import api

    files, _, _ = sun_maps["equirect"]
    baked = api.bake(files[0], lights=1)
    (light,) = baked.lights
    assert _angle(light.direction, PLACES["generic"]) < 0.25
    snippet = api.emit(baked, lang="glsl", quantity="irradiance")
    assert "max(dot(n, vec3(" in snippet and "Lights: 1 compact light(s)" in snippet
