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
