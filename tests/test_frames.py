"""--rotate and --frame (issue 11): the rotation's convention written out from its definition,
the SH rotation against mpmath's basis at turned directions, images turned texel by texel
against coefficient files turned by SH rotation (1e-9), a disc that lands where the rotation
puts it, and emitted functions that take each engine's world normals."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, write_exr
from test_basis import _mpmath_real_sh

from shgen.frames import Rotation, rotated_coefficients
from shgen.languages import LANGUAGES


def _yaw(degrees: float) -> np.ndarray:  # right-hand rule about +Y: +Z towards +X
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _pitch(degrees: float) -> np.ndarray:  # about +X: +Y towards +Z
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _roll(degrees: float) -> np.ndarray:  # about +Z: +X towards +Y
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


ANGLES = (35.0, -20.0, 50.0)
TURN = _yaw(ANGLES[0]) @ _pitch(ANGLES[1]) @ _roll(ANGLES[2])  # roll first, then pitch, then yaw


def test_the_rotation_is_the_documented_one() -> None:
    assert np.allclose(Rotation(*ANGLES).matrix, TURN, atol=1e-15)
    assert np.array_equal(Rotation(90, 0, 0).matrix @ [1, 0, 0], [0, 0, -1])  # quarter turns are exact
    assert np.array_equal(Rotation(0, 90, 0).matrix @ [0, 1, 0], [0, 0, 1])
    assert np.array_equal(Rotation(0, 0, 90).matrix @ [1, 0, 0], [0, 1, 0])
    assert str(Rotation(35, -20, 50.5)) == "35.0,-20.0,50.5"


def test_the_sh_rotation_is_the_basis_at_turned_directions() -> None:
    """Y(R d) = M Y(d): M from shgen, the left side from mpmath's spherical harmonics."""
    order = 6
    matrix = rotated_coefficients(np.eye(order * order), Rotation(*ANGLES))
    for d in reference.fibonacci(7):
        turned = TURN @ d
        expected = [_mpmath_real_sh(l, m, turned) for l in range(order) for m in range(-l, l + 1)]
        assert np.allclose(matrix @ reference.real_sh(order, d[None, :])[0], expected, rtol=0, atol=1e-12)


def _coefficients(path: Path) -> np.ndarray:
    return np.array(json.loads(path.read_text())["coefficients"])


@pytest.mark.parametrize("layout", ["equirect", "faces"])
def test_an_image_turned_texel_by_texel_is_its_coefficients_turned(tmp_path: Path, layout: str) -> None:
    rng = np.random.default_rng(4)
    if layout == "equirect":
        files = [write_exr(tmp_path / "map.exr", rng.uniform(0.0, 2.0, (48, 96, 3)))]
    else:
        files = [write_exr(tmp_path / f"f{k}.exr", rng.uniform(0.0, 2.0, (24, 24, 3))) for k in range(6)]
    words = ["--order", "8", "--rotate", ",".join(str(a) for a in ANGLES)]
    assert run_cli("bake", *files, *words, "-o", tmp_path / "turned.json").code == 0
    assert run_cli("bake", *files, "--order", "8", "-o", tmp_path / "plain.json").code == 0
    result = run_cli("bake", tmp_path / "plain.json", *words, "-o", tmp_path / "rotated.json")
    assert result.code == 0 and "no effect" not in result.stderr
    turned, rotated = (
        np.array(json.loads((tmp_path / f"{n}.json").read_text())["coefficients"]) for n in ("turned", "rotated")
    )
    assert np.abs(turned - rotated).max() <= 1e-9 * np.abs(turned).max()


def test_a_disc_lands_where_the_rotation_puts_it(tmp_path: Path) -> None:
    centre = np.array([0.2, 0.3, -0.93]) / np.linalg.norm([0.2, 0.3, -0.93])
    radius = math.cos(math.radians(12.0))
    image = write_exr(tmp_path / "disc.exr", reference.cap_map(64, centre, radius, 100.0, samples=32))
    result = run_cli("bake", image, "--order", "4", "--rotate", "35,-20,50", "-o", tmp_path / "d.json")
    assert result.code == 0, result.stderr
    red = np.array(json.loads((tmp_path / "d.json").read_text())["coefficients"])[:, 0]
    expected = reference.cap_coefficients(4, TURN @ centre, radius, 100.0)
    assert np.abs(red - expected).max() < 1e-2 * expected[0]


def test_the_lights_turn_with_the_map(tmp_path: Path) -> None:
    from test_lights import PLACES, SUN, _angle, _equirect

    image = write_exr(tmp_path / "sun.exr", _equirect([(PLACES["generic"], SUN)]))
    result = run_cli("bake", image, "--lights", "1", "--rotate", "35,-20,50", "-o", tmp_path / "s.json")
    assert result.code == 0, result.stderr
    (light,) = json.loads((tmp_path / "s.json").read_text())["lights"]
    assert _angle(light["direction"], TURN @ PLACES["generic"]) < 0.25


# Each engine's axes in shgen's frame (d_shgen = F d_engine), from the engines' own documents:
# Unity and Unreal are left-handed (Unity +Y up, +Z forward; Unreal +Z up, +X forward, +Y
# right), Blender right-handed +Z up with +Y forward, Godot as OpenGL (+Y up, -Z forward).
ENGINE_TO_SHGEN = {
    "gl": np.eye(3),
    "godot": np.eye(3),
    "unity": np.diag([1.0, 1.0, -1.0]),
    "unreal": np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]),
    "blender": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),
}


@pytest.mark.parametrize("frame", sorted(ENGINE_TO_SHGEN))
def test_a_function_in_an_engines_frame_takes_that_worlds_normals(tmp_path: Path, frame: str) -> None:
    from test_lights import PLACES, SUN, _equirect

    pixels = _equirect([(PLACES["generic"], 1e-2 * SUN)])
    image = write_exr(tmp_path / "map.exr", pixels)
    snippet = tmp_path / "f.glsl"
    words = ["--lang", "glsl", "--order", "4", "--frame", frame, "--quantity", "irradiance", "--lights", "1"]
    result = run_cli("emit", image, *words, "-o", snippet)
    assert result.code == 0, result.stderr
    normals = reference.check_normals(256)  # in the engine's world
    truth = reference.brute_force_irradiance(pixels, normals @ ENGINE_TO_SHGEN[frame].T)
    output = LANGUAGES["glsl"].run(snippet.read_text(), "shIrradiance", normals, None)
    assert np.abs(output - truth).max() <= 0.02 * np.abs(truth).max()  # order 4 + the light
    assert run_cli("validate", snippet).code == 0


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["--rotate", "10,20"], "expected YAW,PITCH,ROLL in degrees (three numbers), got '10,20'"),
        (["--rotate", "a,b,c"], "expected YAW,PITCH,ROLL in degrees"),
        (["--rotate", "1,inf,0"], "expected YAW,PITCH,ROLL in degrees"),
    ],
)
def test_a_bad_rotation_is_refused(tmp_path: Path, words: list[str], message: str) -> None:
    image = write_exr(tmp_path / "m.exr", np.ones((8, 16, 3), np.float32))
    result = run_cli("bake", image, *words, "-o", tmp_path / "o.json")
    assert result.code == 2 and message in result.stderr and len(result.stderr.splitlines()) == 1


@pytest.mark.parametrize("lights", ["0", "1"])
def test_a_turned_map_measures_as_accurately_as_the_map(tmp_path: Path, lights: str) -> None:
    """tradeoff measures a turned map against its turned texels: the errors are the unturned
    map's (up to where the accuracy normals fall), not those of a map compared with another."""
    pixels = np.random.default_rng(14).uniform(0.2, 1.0, (48, 96, 3)).astype(np.float32)
    pixels[6:9, 60:63] += 400.0  # a small bright source, for the light
    image = write_exr(tmp_path / "sun.exr", pixels)
    errors = []
    for turn in ([], ["--rotate", "90,30,10"]):
        table = tmp_path / "t.json"
        words = ["--orders", "2,3", "--forms", "folded", "--precisions", "high", "--lights", lights]
        assert run_cli("tradeoff", image, *words, *turn, "--json", table).code == 0
        variants = json.loads(table.read_text())["variants"]
        errors.append({(v["order"], v["lights"]): v["max_error"] for v in variants})
    assert errors[0].keys() == errors[1].keys()
    for key, plain in errors[0].items():
        assert abs(errors[1][key] - plain) <= 0.25 * plain, (key, plain, errors[1][key])  # a 7x gap, unfixed
