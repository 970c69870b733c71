"""--max-error with lights, for a snippet written in an engine's world (--lang unity-hlsl, a
--profile): the variants are measured in that world, which depends on whether the engine gets
the map as an equirect or a cube, so the coefficient sets measured say which; the snippet
chosen is the one its own regenerate line writes, and it validates."""

from __future__ import annotations

import shlex
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli, write_exr


@pytest.mark.parametrize(
    ("words", "name"),
    [(["--lang", "unity-hlsl"], "chosen.hlsl")],  # Unity's include takes Unity's world, as --profile unity
    ids=["unity-hlsl"],
)
def test_max_error_with_lights_in_an_engines_world(tmp_path, monkeypatch, words: list[str], name: str) -> None:
    monkeypatch.chdir(tmp_path)
    pixels = np.zeros((64, 128, 3), dtype=np.float32)
    pixels[:32] = [0.3, 0.5, 1.0]
    pixels[14:16, 40:42] = 3e4  # a sun
    write_exr(tmp_path / "sun.exr", pixels)
    result = run_cli("emit", "sun.exr", *words, "--max-error", "0.5", "--lights", "1", "-o", name)
    assert result.code == 0, result.stderr
    text = Path(name).read_text()
    regenerate = shlex.split(
        next(line for line in text.splitlines() if "Regenerate: " in line).split("Regenerate: ")[1]
    )
    assert regenerate[:2] == ["shgen", "emit"] and "--max-error" not in regenerate
    again = [word if word != name else "rewritten" + Path(name).suffix for word in regenerate[1:]]
    assert run_cli(*again).code == 0
    chosen = "".join(line for line in text.splitlines(keepends=True) if not line.startswith("// Chosen by: "))
    assert Path("rewritten" + Path(name).suffix).read_text().replace("rewritten", "chosen") == chosen
    assert run_cli("validate", name).code == 0
