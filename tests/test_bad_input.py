"""Bad input: one clear line on stderr, exit code 2, no traceback, nothing written."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import SAMPLES, run_cli, write_exr


def _assert_refused(result, *fragments: str) -> None:
    assert result.code == 2, (result.stdout, result.stderr)
    assert result.stderr.endswith("\n") and result.stderr.count("\n") == 1, result.stderr
    assert result.stderr.startswith("shgen: error: ")
    assert "Traceback" not in result.stderr
    for fragment in fragments:
        assert fragment in result.stderr, result.stderr


@pytest.fixture
def folder(tmp_path, monkeypatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _cases(folder: Path) -> dict[str, tuple[list[str], tuple[str, ...]]]:
    (folder / "corrupt.exr").write_bytes(b"\x76\x2f\x31\x01 this is not really an OpenEXR file" * 10)
    write_exr(folder / "odd.exr", np.ones((70, 100, 3)))
    for k in range(6):
        write_exr(folder / f"face{k}.exr", np.ones((16 if k != 4 else 8,) * 2 + (3,)))
    nan = np.ones((16, 32, 3), np.float32)
    nan[3, 7, 1] = np.nan
    nan[9, 2, 0] = np.inf
    write_exr(folder / "nan.exr", nan)
    (folder / "bad.json").write_text("{ order: 3 ")
    (folder / "short.json").write_text(json.dumps({"order": 3, "coefficients": [[1, 2, 3]] * 8}))
    (folder / "words.json").write_text(json.dumps({"order": 1, "coefficients": [["a", 2, 3]]}))
    (folder / "order0.json").write_text(json.dumps({"order": 0, "coefficients": []}))
    faces = [f"face{k}.exr" for k in range(6)]
    return {
        "missing": (["missing.exr"], ("missing.exr", "no such file")),
        "folder": ([str(folder)], ("not a file",)),
        "corrupt": (["corrupt.exr"], ("corrupt.exr",)),
        "no layout": (["odd.exr"], ("100x70", "fits no layout")),
        "face sizes": (faces, ("differ in size",)),
        "nan": (["nan.exr"], ("2 texel(s)", "row 3, column 7", "--nonfinite")),
        "json syntax": (["bad.json"], ("bad.json", "not valid JSON")),
        "json count": (["short.json"], ("needs 9 coefficients, found 8",)),
        "json values": (["words.json"], ("three finite numbers",)),
        "json order": (["order0.json"], ("'order' must be an integer",)),
        "order zero": ([str(SAMPLES / "studio.exr"), "--order", "0"], ("order must be at least 1",)),
        "order too high": (["short.json", "--order", "9"], ("needs 9",)),
        "five images": (faces[:5], ("six cube faces",)),
        "wrong layout": (
            [str(SAMPLES / "studio.exr"), "--layout", "hcross"],
            ("does not fit the hcross layout",),
        ),
    }


@pytest.mark.parametrize("command", ["bake", "emit"])
def test_each_bad_input_is_refused_cleanly(folder, command: str) -> None:
    for name, (arguments, fragments) in _cases(folder).items():
        output = folder / f"{command}-{name.replace(' ', '_')}.{'json' if command == 'bake' else 'glsl'}"
        extra = ["--lang", "glsl"] if command == "emit" else []
        result = run_cli(command, *arguments, *extra, "-o", output)
        _assert_refused(result, *fragments)
        assert not output.exists(), name
    assert not list(folder.glob(".shgen-*")), "no temporary file is left behind"


def test_a_failed_run_leaves_the_old_output_untouched(folder) -> None:
    output = folder / "keep.glsl"
    output.write_text("precious\n")
    _assert_refused(run_cli("emit", "missing.exr", "--lang", "glsl", "-o", output))
    assert output.read_text() == "precious\n"


def test_usage_errors_are_one_line(folder) -> None:
    _assert_refused(run_cli("emit", str(SAMPLES / "studio.exr"), "--lang", "cuda", "-o", "x"), "invalid choice")
    _assert_refused(run_cli("emit", str(SAMPLES / "studio.exr"), "-o", "x"), "--lang")
    _assert_refused(run_cli("emit", str(SAMPLES / "studio.exr"), "--lang", "glsl", "--name", "1bad", "-o", "x"))
    _assert_refused(
        run_cli("emit", str(SAMPLES / "studio.exr"), "--lang", "glsl", "-o", "nowhere/x.glsl"),
        "does not exist",
    )


def test_nonfinite_texels_can_be_accepted(folder) -> None:
    pixels = np.ones((16, 32, 3), np.float32)
    pixels[3, 7] = np.nan
    write_exr(folder / "nan.exr", pixels)
    zero = run_cli("bake", "nan.exr", "--nonfinite", "zero", "-o", "zero.json")
    assert zero.code == 0, zero.stderr
    values = json.loads(Path("zero.json").read_text())["coefficients"]
    assert np.all(np.isfinite(values))
    assert values[0][0] < np.sqrt(4 * np.pi)  # the one texel counts as black


def test_main_module_reports_errors_without_traceback(folder) -> None:
    import subprocess
    import sys

    completed = subprocess.run(
        [sys.executable, "-m", "shgen", "bake", "missing.exr", "-o", "x.json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert completed.returncode == 2
    assert completed.stderr == "shgen: error: missing.exr: no such file\n"
