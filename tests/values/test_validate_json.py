"""validate --format json, field by field: what each snippet is (from its banner), where it ran,
what it was compared with, its deviations and tolerance, whether it passed and why not; a
snippet whose code was edited is refused without running, and the report says so."""

from __future__ import annotations

import json
from pathlib import Path

from conftest import run_cli

FOREST = Path(__file__).resolve().parents[2] / "samples" / "forest.exr"
FIELDS = [
    "path", "lang", "order", "form", "precision", "quantity", "ran_on", "compared_with",
    "max_deviation", "rms_deviation", "tolerance", "ok", "problem",
]  # fmt: skip


def test_the_json_report_of_a_good_and_an_edited_snippet(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert run_cli("emit", FOREST, "--lang", "glsl-es", "--precision", "medium", "-o", "good.glsl").code == 0
    edited_words = ("--lang", "hlsl", "--order", "2", "--quantity", "irradiance", "-o", "e.hlsl")
    assert run_cli("emit", FOREST, *edited_words).code == 0
    text = Path("e.hlsl").read_text()
    Path("e.hlsl").write_text(text.replace("return ", "return 2.0 * ", 1))
    result = run_cli("validate", "--format", "json", "good.glsl", "e.hlsl")
    assert result.code == 1, result.stderr
    report = json.loads(result.stdout)
    good, edited = report["snippets"]
    assert report["ok"] is False and list(good) == FIELDS and list(edited) == FIELDS
    assert {k: good[k] for k in FIELDS[:6]} == {
        "path": "good.glsl", "lang": "glsl-es", "order": 3, "form": "folded", "precision": "medium",
        "quantity": "radiance",
    }  # fmt: skip
    assert good["ran_on"].startswith("llvmpipe") and good["compared_with"] == "float64"
    assert 0.0 < good["rms_deviation"] <= good["max_deviation"] <= good["tolerance"] == 1e-05
    assert good["ok"] is True and good["problem"] is None
    assert {k: edited[k] for k in FIELDS[:6]} == {
        "path": "e.hlsl", "lang": "hlsl", "order": 2, "form": "folded", "precision": "high",
        "quantity": "irradiance",
    }  # fmt: skip
    assert (edited["max_deviation"], edited["rms_deviation"], edited["ok"]) == (None, None, False)
    line = next(n for n, code in enumerate(text.split("\n"), 1) if code.lstrip().startswith("return "))
    assert edited["problem"] == (
        f"line {line}: not what shgen writes for this banner's options (only constants may be edited); not compiled"
    )
