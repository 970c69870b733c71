"""Every command's output for one small map (tests/data/golden_sky.exr, 32 x 16), pinned in
tests/golden/ (refreshed only by `pytest --update`): the coefficient file, each engine's export,
the trade-off table and its JSON, and the preview page. Binary parts (the page's embedded
arrays and images, glTF's PNG faces) are pinned by their SHA-256, so each golden file is text a
reviewer can diff. The numbers in them are held to independent references by the other tests;
these hold every other byte, and the numbers against drift."""

from __future__ import annotations

import hashlib
import re
import shutil
from pathlib import Path

import pytest

from shgen.cli import main

ROOT = Path(__file__).resolve().parents[2]
MAP = ROOT / "tests" / "data" / "golden_sky.exr"
BLOB = re.compile(r"[A-Za-z0-9+/]{200,}={0,2}")


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    shutil.copyfile(MAP, tmp_path / "sky.exr")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return tmp_path


def _run(capsys: pytest.CaptureFixture[str], *words: str) -> str:
    capsys.readouterr()
    assert main(list(words)) == 0
    return capsys.readouterr().out


def _digested(text: str) -> str:
    return BLOB.sub(lambda m: "sha256:" + hashlib.sha256(m.group(0).encode("ascii")).hexdigest(), text)


def test_the_coefficient_file(here: Path, capsys, golden) -> None:
    _run(capsys, "bake", "sky.exr", "--order", "3", "-o", "sky.json")
    golden("values-bake.json", (here / "sky.json").read_text())


@pytest.mark.parametrize(
    ("profile", "name"),
    [("three", "probe.json"), ("babylon", "probe.json"), ("unity", "probe.json"), ("filament", "sh.txt")],
)
def test_each_engine_export(here: Path, capsys, golden, profile: str, name: str) -> None:
    _run(capsys, "export", "sky.exr", "--profile", profile, "-o", name)
    golden(f"values-export-{profile}-{name}", (here / name).read_text())


def test_the_gltf_export_and_its_faces(here: Path, capsys, golden) -> None:
    _run(capsys, "export", "sky.exr", "--profile", "gltf", "--specular-size", "32", "-o", "light.json")
    faces = sorted(here.glob("light-specular-*.png"))
    assert len(faces) == 12  # two levels of six faces: 32 and 16
    listing = "".join(f"{p.name} sha256:{hashlib.sha256(p.read_bytes()).hexdigest()}\n" for p in faces)
    golden("values-export-gltf.json", (here / "light.json").read_text())
    golden("values-export-gltf-faces.txt", listing)


def test_the_tradeoff_table_and_json(here: Path, capsys, golden) -> None:
    table = _run(capsys, "tradeoff", "sky.exr", "--json", "tradeoff.json")
    golden("values-tradeoff.txt", table)
    golden("values-tradeoff.json", (here / "tradeoff.json").read_text())


def test_the_preview_page(here: Path, capsys, golden) -> None:
    _run(capsys, "preview", "sky.exr", "-o", "preview.html")
    golden("values-preview.html.txt", _digested((here / "preview.html").read_text()))


def test_a_normalized_medium_recurrence_and_its_measured_error(here: Path, capsys, golden) -> None:
    # the measured error is the float16 evaluation's, the fallback and the band-0 offset included
    shutil.copyfile(ROOT / "samples" / "forest.exr", here / "forest.exr")
    words = ["--lang", "glsl-es", "--form", "recurrence", "--order", "3", "--precision", "medium", "--normalize"]
    _run(capsys, "emit", "forest.exr", *words, "-o", "normalized.glsl")
    golden("values-normalized-medium-recurrence.glsl", (here / "normalized.glsl").read_text())


def test_the_preview_page_of_six_faces(here: Path, capsys, golden) -> None:
    faces = []
    for k in range(6):
        shutil.copyfile(ROOT / "tests" / "data" / "golden_faces" / f"face{k}.exr", here / f"face{k}.exr")
        faces.append(f"face{k}.exr")
    _run(capsys, "preview", *faces, "-o", "faces.html")
    golden("values-preview-faces.html.txt", _digested((here / "faces.html").read_text()))


def test_the_preview_page_of_a_turned_map_finer_than_its_sphere(here: Path, capsys, golden) -> None:
    # forest.exr is finer than the sphere's reference: the page states how far that reference is
    # from the measurement's integration, here with the map turned
    shutil.copyfile(ROOT / "samples" / "forest.exr", here / "forest.exr")
    _run(capsys, "preview", "forest.exr", "--rotate", "30,0,0", "-o", "forest.html")
    golden("values-preview-forest.html.txt", _digested((here / "forest.html").read_text()))


def test_the_gltf_scene_with_embedded_images(here: Path, capsys, golden) -> None:
    words = ["--profile", "gltf", "--specular-size", "32", "--specular-images", "embedded"]
    _run(capsys, "export", "sky.exr", *words, "--gltf-scene", "scene.gltf", "-o", "light.json")
    assert not list(here.glob("*.png"))  # every image inside the documents
    golden("values-export-gltf-embedded.json.txt", _digested((here / "light.json").read_text()))
    golden("values-export-gltf-scene.gltf.txt", _digested((here / "scene.gltf").read_text()))
