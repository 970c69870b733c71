"""What `shgen export` plans before any work, and what it refuses: the files a glTF export
writes beside the light file (named, mip by mip and face by face, as docs/integration.md says:
STEM-specular-MIP-FACE.png, mips from --specular-size halving down to 16), the scene file, and
one clear line for coefficients an engine cannot take."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from shgen.atomic import Output
from shgen.coefficients import CoefficientSet
from shgen.commands.profiles import ExportOptions, ImportOptions, export_files, import_set
from shgen.errors import ShgenError
from shgen.lights import Light
from shgen.reading import TEXT_LIMIT

FACES = ("px", "nx", "py", "ny", "pz", "nz")


def _beside(folder: str, stem: str, mips: int) -> list[Output]:
    return [
        Output(Path(folder) / f"{stem}-specular-{mip}-{face}.png", "the specular image beside -o")
        for mip in range(mips)
        for face in FACES
    ]


def test_a_gltf_export_plans_each_mip_and_face_beside_the_light_file() -> None:
    options = ExportOptions(profile="gltf", specular_size=64)  # mips 64, 32 and 16
    assert options.outputs(Path("out/probe.json")) == _beside("out", "probe", 3)
    scene = ExportOptions(profile="gltf", specular_size=32, gltf_scene="scene.gltf")
    assert scene.outputs(Path("probe.json")) == [
        *_beside(".", "probe", 2),
        Output(Path("scene.gltf"), "--gltf-scene", (".gltf",)),
    ]


@pytest.mark.parametrize(
    "options",
    [ExportOptions(profile="gltf", specular_images="embedded"), ExportOptions(profile="three")],
    ids=["embedded", "three"],
)
def test_nothing_is_planned_beside_a_file_that_holds_its_images_or_has_none(options: ExportOptions) -> None:
    assert options.outputs(Path("probe.json")) == []
    assert ExportOptions(profile="gltf").outputs(None) == []


def _set(order: int, lights: tuple[Light, ...] = ()) -> CoefficientSet:
    values = np.zeros((order * order, 3))
    values[0] = (1.0, 0.8, 0.6)
    values[1:] = 0.01 * np.arange(1, order * order)[:, None]
    return CoefficientSet(order, values, (), {"layout": "equirect"}, lights)


def test_coefficients_with_lights_are_refused_by_an_sh_only_engine() -> None:
    sun = Light(direction=(0.0, 1.0, 0.0), irradiance=(3.0, 3.0, 3.0), angular_radius=0.01)
    with pytest.raises(ShgenError) as refused:
        export_files([], ExportOptions(profile="unity"), None, _set(3, (sun,)))
    assert str(refused.value) == "--profile unity stores SH only: export coefficients without lights"


def test_given_coefficients_are_cut_to_the_engines_order_and_gltf_wants_the_texels() -> None:
    text, files = export_files([], ExportOptions(profile="three"), None, _set(5))
    assert files == [] and text == export_files([], ExportOptions(profile="three"), None, _set(3))[0]
    with pytest.raises(ShgenError) as refused:
        export_files([], ExportOptions(profile="gltf"), None, _set(3))
    assert str(refused.value) == "--profile gltf bakes a specular cube from the texels: export from the image files"


def test_an_engine_file_that_is_missing_or_malformed_is_named(tmp_path) -> None:
    big = tmp_path / "big.json"
    with big.open("wb") as sparse:  # its size, without writing 64 MiB
        sparse.truncate(TEXT_LIMIT + 1)
    with pytest.raises(ShgenError) as refused:
        import_set(str(big), ImportOptions(profile="three"))
    wanted = f"{big}: {TEXT_LIMIT + 1} bytes, more than shgen reads in one engine file ({TEXT_LIMIT} bytes)"
    assert str(refused.value) == wanted
    bad = tmp_path / "bad.json"
    bad.write_text('{"a": }\n')
    with pytest.raises(ShgenError) as malformed:
        import_set(str(bad), ImportOptions(profile="three"))
    assert str(malformed.value).startswith(f"{bad}: not valid JSON")


def test_a_coefficient_file_of_a_higher_order_is_windowed_as_cmgen_at_the_engines(tmp_path) -> None:
    """Filament stores order 3: a file of order 5 is read at order 3 before cmgen's window,
    whose factors are for bands 0-2, so it exports what the file's first nine numbers do."""
    rows = [[1.0, 0.8, 0.6]] + [[0.01 * k, 0.02, -0.01 * k] for k in range(1, 25)]
    files = []
    for order in (5, 3):
        path = tmp_path / f"order{order}.json"
        path.write_text(json.dumps({"order": order, "layout": "equirect", "coefficients": rows[: order * order]}))
        files.append(path)
    options = ExportOptions(profile="filament", window="cmgen")
    texts = [export_files([str(path)], options, None)[0] for path in files]
    assert texts[0] == texts[1]
