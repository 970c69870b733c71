"""`shgen check`'s report, JSON and text, written out here from the files on disk: a changed
file's unified diff (its bytes read as UTF-8, a stray byte as U+FFFD), a missing one, a probe
that fails, and the command that fixes the drift; and a generated file too large to be one."""

from __future__ import annotations

import difflib
import io
import json
import os
from pathlib import Path

import pytest

from shgen.commands import build
from shgen.config import load_project
from shgen.errors import ShgenError
from shgen.reading import TEXT_LIMIT

ROOT = Path(__file__).resolve().parents[2]
HANDMADE = ROOT / "tests" / "data" / "handmade.json"


@pytest.fixture
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    folder = tmp_path / "my project"
    (folder / "out").mkdir(parents=True)
    (folder / "broken.exr").write_text("not an image")
    config = folder / "shgen.toml"
    probe = (
        '[[probe]]\ninputs = ["{0}"]\noutputs = [{{ lang = "glsl", path = "out/{1}.glsl" }},'
        ' {{ lang = "hlsl", path = "out/{1}.hlsl" }}]\n\n'
    )
    config.write_text(probe.format(HANDMADE, "a") + probe.format(HANDMADE, "b") + probe.format("broken.exr", "c"))
    assert build.run_build(str(config), {}, quiet=True, stdout=io.StringIO(), stderr=io.StringIO()) == 2
    return config


def _unified(path: Path, on_disk: bytes, regenerated: str) -> str:
    before = on_disk.decode("utf-8", errors="replace").splitlines(True)
    lines = difflib.unified_diff(before, regenerated.splitlines(True), f"{path} (on disk)", f"{path} (regenerated)")
    return "".join(lines)


def test_the_check_report_says_each_drift_and_failure(project: Path) -> None:
    out = project.parent / "out"
    regenerated = (out / "a.glsl").read_text()
    changed = regenerated.replace("vec3", "vec4", 1).encode() + b"// \xff stray byte\nno newline at the end"
    (out / "a.glsl").write_bytes(changed)
    (out / "b.hlsl").unlink()
    fix = load_project(project).fix_command()
    assert fix == f"shgen build --config '{project}'"  # quoted: the folder's name has a space

    stdout, stderr = io.StringIO(), io.StringIO()
    assert build.run_check(str(project), {}, output_format="json", stdout=stdout, stderr=stderr) == 2
    report = json.loads(stdout.getvalue())
    (failure,) = report["failed"]
    assert failure["error"] and failure["probe"] == 3
    paths = [str(out / name) for name in ("a.glsl", "b.hlsl")]
    expected = {
        "config": str(project),
        "files": 4,
        "drifted": [
            {"path": paths[0], "diff": _unified(Path(paths[0]), changed, regenerated)},
            {"path": paths[1], "diff": f"--- {paths[1]}: missing\n"},
        ],
        "failed": [{"probe": 3, "label": load_project(project).probes[2].label, "error": failure["error"]}],
        "fix": fix,
    }
    assert stdout.getvalue() == json.dumps(expected, indent=2) + "\n"
    assert "\ufffd" in expected["drifted"][0]["diff"] and not expected["drifted"][0]["diff"].endswith("\n")
    assert stderr.getvalue() == ""

    stdout, stderr = io.StringIO(), io.StringIO()
    assert build.run_check(str(project), {}, stdout=stdout, stderr=stderr) == 2
    first, second = (entry["diff"] for entry in expected["drifted"])
    assert stdout.getvalue() == first + "\n" + second + f"2 of 4 files drifted; to fix: {fix}\n"
    assert stderr.getvalue() == f"shgen: {expected['failed'][0]['label']}: error: {failure['error']}\n"


def test_a_clean_project_reports_no_fix(project: Path) -> None:
    (project.parent / "broken.exr").unlink()
    config = project.read_text().split("[[probe]]")
    project.write_text("[[probe]]".join(config[:3]))  # the two probes that build
    stdout = io.StringIO()
    assert build.run_check(str(project), {}, output_format="json", stdout=stdout, stderr=io.StringIO()) == 0
    assert json.loads(stdout.getvalue()) == {
        "config": str(project),
        "files": 4,
        "drifted": [],
        "failed": [],
        "fix": None,
    }
    stdout = io.StringIO()
    assert build.run_check(str(project), {}, stdout=stdout, stderr=io.StringIO()) == 0
    assert stdout.getvalue() == f"all 4 files match {project}\n"


def test_a_generated_file_too_large_to_read_is_said_so(project: Path) -> None:
    target = project.parent / "out" / "a.glsl"
    with open(target, "wb") as handle:
        handle.truncate(TEXT_LIMIT + 1)  # sparse: no disk taken
    with pytest.raises(ShgenError) as raised:
        build.run_check(str(project), {}, stdout=io.StringIO(), stderr=io.StringIO())
    assert str(raised.value).endswith(
        f"{TEXT_LIMIT + 1} bytes, more than shgen reads in one generated file ({TEXT_LIMIT} bytes)"
    )
    os.unlink(target)


def test_options_on_the_command_line_win_over_the_config(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from shgen.cli import main

    (project.parent / "broken.exr").unlink()
    project.write_text("[[probe]]".join(project.read_text().split("[[probe]]")[:3]))
    assert main(["build", "--config", str(project), "--quiet"]) == 0
    assert main(["check", "--config", str(project)]) == 0
    assert main(["check", "--config", str(project), "--order", "2"]) == 1  # made at the input file's own order, 3
    capsys.readouterr()


def test_check_uses_and_fills_the_projection_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import numpy as np
    from conftest import write_exr

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    (tmp_path / "out").mkdir()
    write_exr(tmp_path / "sky.exr", np.random.default_rng(6).random((16, 32, 3)).astype(np.float32))
    config = tmp_path / "shgen.toml"
    config.write_text('[[probe]]\ninputs = ["sky.exr"]\noutputs = [{ lang = "glsl", path = "out/sky.glsl" }]\n')
    assert build.run_check(str(config), {}, stdout=io.StringIO(), stderr=io.StringIO()) == 1  # nothing built yet
    assert len(list((tmp_path / "cache").rglob("*.json"))) == 1
