"""Small pieces whose every word or boundary reaches a user or a machine: the build's JSON
report, a layer name's limits, how a path is shown in a message, and what is kept of a mobile
compiler's output."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from shgen.atomic import Output, shown
from shgen.commands import build
from shgen.config import load_project
from shgen.inputs import LAYER_NAME_MOST, layer_name
from shgen.toolchain import mobile
from shgen.toolchain.tools import ToolFailure

ROOT = Path(__file__).resolve().parents[2]
HANDMADE = ROOT / "tests" / "data" / "handmade.json"


def test_the_build_report_names_each_probe_its_files_and_its_failure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    (tmp_path / "out").mkdir()
    (tmp_path / "broken.exr").write_text("not an image")
    config = tmp_path / "shgen.toml"
    config.write_text(
        f'[[probe]]\ninputs = ["{HANDMADE}"]\noutputs = [{{ lang = "glsl", path = "out/a.glsl" }},'
        ' { lang = "hlsl", path = "out/a.hlsl" }]\n\n'
        '[[probe]]\ninputs = ["broken.exr"]\noutputs = [{ lang = "glsl", path = "out/b.glsl" }]\n\n'
        f'[[probe]]\ninputs = ["{HANDMADE}"]\noutputs = [{{ lang = "metal", path = "out/c.metal" }}]\n'
    )
    clock = iter([100.0])
    monkeypatch.setattr(build.time, "perf_counter", lambda: next(clock, 100.23456))
    out, err = io.StringIO(), io.StringIO()
    code = build.run_build(str(config), {}, output_format="json", stdout=out, stderr=err)
    assert code == 2
    report = json.loads(out.getvalue())
    first, second, third = report["results"]
    assert isinstance(second["error"], str) and second["error"].strip() and "\n" not in second["error"]
    labels = [probe.label for probe in load_project(config).probes]
    assert report == {
        "config": str(config),
        "probes": 3,
        "failed": 1,
        "written": 3,
        "seconds": 0.235,
        "results": [
            {
                "probe": 1,
                "label": labels[0],
                "status": "ok",
                "files": first["files"],
                "error": None,
                "warnings": [],
            },
            {"probe": 2, "label": labels[1], "status": "failed", "files": [], "error": second["error"], "warnings": []},
            {"probe": 3, "label": labels[2], "status": "ok", "files": third["files"], "error": None, "warnings": []},
        ],
    }
    assert [Path(path).name for path in first["files"]] == ["a.glsl", "a.hlsl"]


@pytest.mark.parametrize("text", ["a", "beauty.R", "é" * LAYER_NAME_MOST])
def test_a_layer_name_of_one_to_the_most_safe_characters_is_taken(text: str) -> None:
    assert layer_name(text) == text


@pytest.mark.parametrize("text", ["", "a" * (LAYER_NAME_MOST + 1), "beauty\x1b[2J", "rgb\u202e"])
def test_any_other_layer_name_is_refused_with_the_limits(text: str) -> None:
    import argparse

    with pytest.raises(argparse.ArgumentTypeError) as raised:
        layer_name(text)
    assert str(raised.value) == "a layer name is 1 to 256 characters with no control or format character"


def test_a_path_is_shown_quoted_and_escaped_only_when_unsafe() -> None:
    assert shown("sky map.glsl") == "'sky map.glsl'"
    assert shown("ciel d'été.glsl") == '"ciel d\'été.glsl"'  # safe: as Python writes it
    assert shown("été\x1b[31m.glsl") == "'\\xe9t\\xe9\\x1b[31m.glsl'"  # unsafe: all in ASCII
    assert Output(Path("out/sky map.glsl"), "-o").describe() == "-o 'out/sky map.glsl'"


def test_a_tools_last_lines_are_the_last_three_said_within_400_characters() -> None:
    text = "\n  first\n\nsecond  \nthird\n   \nfourth\nfifth\n"
    assert mobile._last_lines(text) == "third / fourth / fifth"
    long = "\n".join(["x" * 300] * 4)
    assert mobile._last_lines(long) == ("x" * 300 + " / " + "x" * 300)[:400]
    assert len(mobile._last_lines(long)) == 400
    assert mobile._last_lines("\n \n") == ""


@pytest.mark.parametrize("name", list(mobile.GPUS))
def test_the_fragment_stage_is_what_follows_the_last_fragment_marker(name: str, monkeypatch) -> None:
    gpu = mobile.GPUS[name]
    own = "; FRAG: NIR compiler" if gpu.family == "ir3" else "shader: MESA_SHADER_FRAGMENT"
    other = "shader: MESA_SHADER_FRAGMENT" if gpu.family == "ir3" else "; FRAG: NIR compiler"
    printed = f"vertex things\n{own}\nearly pass\n{other}\nnir\n{own}\nthe code\n{other}\ntail\n"
    monkeypatch.setattr(mobile, "run_compiler", lambda gpu, vertex, fragment, debug: (printed, ""))
    assert mobile.disassembly(gpu, "v", "f") == f"\nthe code\n{other}\ntail\n"
    monkeypatch.setattr(mobile, "run_compiler", lambda gpu, vertex, fragment, debug: (f"only\n{other}\n", ""))
    with pytest.raises(ToolFailure) as raised:
        mobile.disassembly(gpu, "v", "f")
    assert str(raised.value) == f"{gpu.tool} printed no fragment-stage code for {gpu.title}"
