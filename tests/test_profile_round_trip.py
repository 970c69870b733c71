"""import(export(x)) is x for every profile and every kind of texture it takes: the coefficients
that come back from an engine's file are the ones shgen bakes from the same image."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, write_exr

from shgen.profiles import PROFILE_NAMES

TAKES = {  # the kinds of texture each engine's profile is for
    "three": ("equirect", "cube"),
    "babylon": ("equirect", "cube"),
    "unity": ("equirect", "cube"),
    "filament": ("equirect", "cube"),
    "gltf": ("equirect", "cube"),
}
EXTENSIONS = {"filament": ".txt"}
# cmgen's default window is not undone by import; glTF's specular cube is not read back.
EXTRA = {"filament": ["--window", "none"], "gltf": ["--specular-size", "32"]}


def test_every_profile_is_listed_here() -> None:
    assert set(TAKES) == set(PROFILE_NAMES)


def _inputs(folder: Path, kind: str) -> list[Path]:
    rng = np.random.default_rng(21)
    if kind == "equirect":
        pixels = rng.uniform(0.2, 1.0, (24, 48, 3)).astype(np.float32)
        pixels[3:8, 30:36] += 12.0
        return [write_exr(folder / "sky.exr", pixels)]
    faces = []
    for face in range(6):
        d = reference.face_directions(12, face)
        faces.append((0.5 + rng.uniform(0, 0.2, (12, 12, 1)) + np.clip(d, 0, None) ** 2).astype(np.float32))
    return [write_exr(folder / f"f{k}.exr", face) for k, face in enumerate(faces)]


@pytest.mark.parametrize(("profile", "kind"), [(p, k) for p in TAKES for k in TAKES[p]])
def test_import_of_export_is_the_baked_coefficients(tmp_path: Path, profile: str, kind: str) -> None:
    inputs = _inputs(tmp_path, kind)
    exported = tmp_path / f"engine{EXTENSIONS.get(profile, '.json')}"
    result = run_cli("export", *inputs, "--profile", profile, *EXTRA.get(profile, []), "-o", exported)
    assert result.code == 0, result.stderr
    back, baked = tmp_path / "back.json", tmp_path / "baked.json"
    assert run_cli("import", exported, "--profile", profile, "--texture", kind, "-o", back).code == 0
    assert run_cli("bake", *inputs, "-o", baked).code == 0
    values = np.array(json.loads(back.read_text())["coefficients"])
    expected = np.array(json.loads(baked.read_text())["coefficients"])[:9]
    assert np.abs(values - expected).max() <= 1e-6 * np.abs(expected).max()


def test_a_baked_file_remembers_what_the_engine_was_given(tmp_path: Path) -> None:
    """A coefficient file baked from faces exports as the cube texture it came from."""
    inputs = _inputs(tmp_path, "cube")
    baked = tmp_path / "baked.json"
    assert run_cli("bake", *inputs, "-o", baked).code == 0
    from_file, from_faces = tmp_path / "a.json", tmp_path / "b.json"
    assert run_cli("export", baked, "--profile", "three", "-o", from_file).code == 0
    assert run_cli("export", *inputs, "--profile", "three", "-o", from_faces).code == 0
    file_probe = json.loads(from_file.read_text())["object"]
    faces_probe = json.loads(from_faces.read_text())["object"]
    assert file_probe["userData"]["shgen"]["texture"] == "cube"
    assert file_probe["sh"] == faces_probe["sh"]
    bare = tmp_path / "bare.json"
    bare.write_text(json.dumps({"order": 3, "coefficients": [[1.0, 1.0, 1.0]] + [[0.0, 0.0, 0.0]] * 8}))
    refused = run_cli("export", bare, "--profile", "three", "-o", tmp_path / "c.json")
    assert refused.code == 2 and "export from the image itself" in refused.stderr
