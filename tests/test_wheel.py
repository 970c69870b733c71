"""A built wheel, installed on its own, bakes, emits every language and validates: the package
data (templates, the Metal stand-in) travels with it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

from conftest import ROOT, SAMPLES


def test_the_wheel_carries_everything_it_needs(tmp_path) -> None:
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "-q",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            tmp_path / "dist",
            ROOT,
        ],
        check=True,
        capture_output=True,
        cwd=tmp_path,
    )
    (wheel,) = (tmp_path / "dist").glob("shgen-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for needed in (
        "shgen/templates/snippet.j2",
        "shgen/templates/snippet_wgsl.j2",
        "shgen/templates/harness/wgsl.j2",
        "shgen/templates/harness/metal_stdlib",
        "shgen/toolchain/gl.py",
    ):
        assert needed in names, needed
    # The suite writes bytecode into the checkout (scripts/test.sh): none of it may travel.
    assert not [name for name in names if "__pycache__" in name or name.endswith(".pyc")]
    site = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", site, wheel],
        check=True,
        capture_output=True,
    )
    work = tmp_path / "work"
    work.mkdir()
    shutil.copy(SAMPLES / "studio.exr", work / "studio.exr")
    env = {**os.environ, "PYTHONPATH": str(site)}

    def shgen(*words: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "shgen", *words], cwd=work, env=env, capture_output=True, text=True, check=False
        )

    where = subprocess.run(
        [sys.executable, "-c", "import shgen; print(shgen.__file__)"], cwd=work, env=env, capture_output=True, text=True
    )
    assert Path(where.stdout.strip()).is_relative_to(site), where.stdout  # the wheel, not the checkout
    assert shgen("bake", "studio.exr", "-o", "studio.json").returncode == 0
    snippets = []
    languages = (("glsl", "s.glsl"), ("glsl-es", "s_es.glsl"), ("hlsl", "s.hlsl"), ("metal", "s.metal"))
    languages += (("unity-hlsl", "s_unity.hlsl"), ("wgsl", "s.wgsl"))
    for lang, name in languages:
        result = shgen("emit", "studio.json", "--lang", lang, "-o", name)
        assert result.returncode == 0, result.stderr
        snippets.append(name)
    result = shgen("validate", *snippets)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.count(" ok") == len(languages)
