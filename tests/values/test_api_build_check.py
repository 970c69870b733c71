"""shgen.build and shgen.check as a pipeline script calls them: a config in another folder than
the working one, overrides by option name, keyword settings that change what is said, and each
refusal's exact words."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import shgen

ROOT = Path(__file__).resolve().parents[2]
HANDMADE = ROOT / "tests" / "data" / "handmade.json"
BUILD_KNOWN = "jobs, scheduler, scheduler_timeout, use_cache, output_format, quiet"


@pytest.fixture
def config(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    project = tmp_path / "project"
    (project / "out").mkdir(parents=True)
    path = project / "shgen.toml"
    path.write_text(
        f'[defaults]\norder = 2\n\n[[probe]]\ninputs = ["{HANDMADE}"]\n'
        'outputs = [{ lang = "glsl", path = "out/sky.glsl" }]\n'
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # no config here: only the path given finds one
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return path


def test_build_then_check_a_config_given_by_path_with_json_reports(
    config: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    capsys.readouterr()
    assert shgen.build(config, output_format="json", quiet=True) == 0
    built = capsys.readouterr()
    report = json.loads(built.out)
    assert isinstance(report, dict) and built.err == ""
    written = (config.parent / "out" / "sky.glsl").read_text()
    assert "vec3" in written
    assert shgen.check(str(config), output_format="json") == 0
    assert isinstance(json.loads(capsys.readouterr().out), dict)
    assert shgen.check(config) == 0
    text = capsys.readouterr().out
    assert text.strip() != ""
    with pytest.raises(json.JSONDecodeError):
        json.loads(text)  # text by default, not JSON


def test_overrides_win_over_the_config(config: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert shgen.build(config, quiet=True) == 0
    order_two = (config.parent / "out" / "sky.glsl").read_text()
    assert shgen.check(config, {"order": 3}) == 1  # the file was made at order 2
    assert shgen.build(config, {"order": 3}, quiet=True) == 0
    order_three = (config.parent / "out" / "sky.glsl").read_text()
    assert order_three != order_two
    assert shgen.check(config, {"order": 3}) == 0 and shgen.check(config) == 1
    capsys.readouterr()


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda c: shgen.build(c, verbose=True), f"shgen.build: unknown setting 'verbose' (known: {BUILD_KNOWN})"),
        (lambda c: shgen.check(c, jobs=2), "shgen.check: unknown setting 'jobs' (known: output_format)"),
        (lambda c: shgen.build(c, ["order", 3]), "overrides must be a mapping of option names to values"),
        (lambda c: shgen.check(c, {"ordr": 3}), "overrides: unknown key 'ordr'"),
        (lambda c: shgen.build(""), "config must be a non-empty path of text with no NUL character"),
        (lambda c: shgen.check(3), "config must be a path (str or os.PathLike), got int"),
    ],
)
def test_each_refusal_says_where(config: Path, call, message: str) -> None:
    with pytest.raises(shgen.ShgenError) as raised:
        call(config)
    assert str(raised.value).startswith(message)


def test_without_a_config_path_the_working_folder_is_searched(config: Path, monkeypatch) -> None:
    with pytest.raises(shgen.ShgenError):
        shgen.check()  # nothing here
    monkeypatch.chdir(config.parent)
    assert shgen.build(quiet=True) == 0 and shgen.check(None, None) == 0
