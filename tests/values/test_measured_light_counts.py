"""tradeoff --lights N measures 0 .. N lights taken out, no more, even where the map holds more
compact sources; --lights auto measures as many as it finds."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import run_cli, write_exr


@pytest.mark.parametrize(("lights", "counts"), [("1", {0, 1}), ("auto", {0, 1, 2})])
def test_tradeoff_measures_the_light_counts_asked_for(tmp_path, lights: str, counts: set[int]) -> None:
    pixels = np.zeros((64, 128, 3), dtype=np.float32)
    pixels[:32] = [0.3, 0.5, 1.0]
    pixels[14:16, 40:42] = 3e4  # two suns, far apart
    pixels[20:22, 100:102] = 2e4
    write_exr(tmp_path / "suns.exr", pixels)
    report = tmp_path / "t.json"
    words = ("--orders", "2", "--forms", "folded", "--precisions", "high", "--gpu", "spirv", "--json", report)
    result = run_cli("tradeoff", tmp_path / "suns.exr", "--lights", lights, *words)
    assert result.code == 0, result.stderr
    assert {v["lights"] for v in json.loads(report.read_text())["variants"]} == counts
