"""What `shgen import` writes besides the numbers: the engine's file as the one source, with no
sha256 (an engine's file is not a map shgen read), the layout "coefficients" and the texture
kind the profile recorded; and an engine file that is not JSON refused in one line that says
where."""

from __future__ import annotations

import json
from pathlib import Path

from conftest import run_cli

FOREST = Path(__file__).resolve().parents[2] / "samples" / "forest.exr"


def test_an_imported_three_probe_names_its_file_and_its_texture(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert run_cli("export", FOREST, "--profile", "three", "-o", "three.json").code == 0
    result = run_cli("import", "three.json", "--profile", "three", "-o", "imported.json")
    assert result.code == 0, result.stderr
    document = json.loads(Path("imported.json").read_text())
    assert document["sources"] == [{"path": "three.json", "sha256": ""}]
    assert (document["layout"], document["texture"], document["order"]) == ("coefficients", "equirect", 3)


def test_an_engine_file_that_is_not_json(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("bad.json").write_text('{"a": }\n')
    result = run_cli("import", "bad.json", "--profile", "three", "-o", "x.json")
    assert (result.code, result.stderr) == (2, "shgen: error: bad.json: not valid JSON: Expecting value at line 1\n")
    assert not Path("x.json").exists()


def test_a_bare_coefficient_file_cannot_say_which_texture_the_engine_gets(tmp_path, monkeypatch) -> None:
    """Only the order and the numbers: no layout, so no texture kind, and the frames of an
    engine's texture differ by kind."""
    monkeypatch.chdir(tmp_path)
    rows = [[0.5, 0.4, 0.3]] + [[0.0, 0.0, 0.0]] * 8
    Path("bare.json").write_text(json.dumps({"order": 3, "coefficients": rows}))
    result = run_cli("export", "bare.json", "--profile", "three", "-o", "three.json")
    assert (result.code, result.stderr) == (
        2,
        "shgen: error: the coefficients do not say whether the engine gets an equirect or a cube texture;"
        " export from the image itself\n",
    )
