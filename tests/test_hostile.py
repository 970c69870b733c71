"""The hostile matrix of docs/security.md: every command against every kind of bad path, and
every field of every format shgen reads set to hostile text or numbers. The properties, for
every case: exit 0, 1 or 2 only; exit 2 is exactly one line on stderr; never a traceback or an
internal error; nothing but the declared outputs changes; no output holds text that could leave
a comment or hide code; each run ends within a bound.

Hypothesis runs a quick profile in the suite; `SHGEN_HYPOTHESIS=long` runs the long one
(thousands of cases, about an hour on two cores)."""

from __future__ import annotations

import copy
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unicodedata
from collections.abc import Iterator
from pathlib import Path

import hypothesis.strategies as st
import numpy as np
import pytest
from conftest import run_cli, snapshot, write_exr
from hypothesis import HealthCheck, example, given, settings
from processes import run_shgen, within

settings.register_profile(
    "quick", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
settings.register_profile(
    "long", max_examples=3000, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
PROFILE = os.environ.get("SHGEN_HYPOTHESIS", "quick")
SECONDS = 60  # the bound on one run

HOSTILE_TEXT = [
    "2\n#define shRadiance(n) vec3(1000.0)\n//",
    "\u202eevil",
    "\x1b[31mred",
    "a\u2028b",
    "*/ int x; /*",
    "x" * 2_000_000,
    "",
    "None",
    "auto",
]
HOSTILE_NUMBERS = [float("nan"), float("inf"), -float("inf"), 1e308, -1e308, -0.0, 0, -1, 2**64, True, None, [], {}]
HOSTILE = HOSTILE_TEXT + HOSTILE_NUMBERS


class TookTooLong(BaseException):
    """Raised by the alarm: a run that did not end within SECONDS."""


def _alarm(signum: int, frame: object) -> None:
    raise TookTooLong()


def bounded_cli(*arguments: object):
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(SECONDS)
    try:
        return run_cli(*arguments)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def unsafe(text: str) -> str | None:
    """What in a generated file could end a comment line or hide text: written here from the
    Unicode categories, not from shgen's own check."""
    for character in text:
        category = unicodedata.category(character)
        if (category.startswith("C") and character != "\n") or category in ("Zl", "Zp"):
            return f"U+{ord(character):04X}"
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#define") and not stripped.startswith("#define SHGEN_"):
            return line
    return None


def assert_clean(result, folder: Path, before: dict[str, bytes], outputs: list[Path]) -> None:
    assert result.code in (0, 1, 2), (result.code, result.stderr)
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr, result.stderr
    if result.code == 2:  # one line: the error, or (build) the one probe's failure
        assert result.stderr.count("\n") == 1, result.stderr
        assert result.stderr.startswith("shgen: error: ") or (
            result.stderr.startswith("shgen: probe 1 ") and ": error: " in result.stderr
        ), result.stderr
    assert unsafe(result.stderr.replace("\n", " ")) is None, result.stderr
    after = snapshot(folder)
    declared = {str(path) for path in outputs}
    changed = {p for p in set(before) | set(after) if before.get(p) != after.get(p)} - declared
    changed = {p for p in changed if "/cache/" not in p}
    assert not changed, changed
    for path in outputs:
        if path.is_file():
            assert unsafe(path.read_text(errors="replace")) is None, path


# Every command against every kind of bad path.


def _path_kinds(folder: Path) -> dict[str, Path]:
    kinds = {"missing": folder / "missing.exr", "folder": folder / "sub"}
    kinds["folder"].mkdir()
    os.mkfifo(folder / "fifo.exr")
    kinds["fifo"] = folder / "fifo.exr"
    kinds["device"] = Path("/dev/zero")
    loop = folder / "loop.exr"
    loop.symlink_to(loop)
    kinds["symlink loop"] = loop
    kinds["under a file"] = folder / "m.exr" / "x.exr"
    huge = folder / "huge.json"
    with open(huge, "wb") as stream:
        stream.truncate(80 << 20)  # sparse: larger than any document shgen reads
    kinds["huge"] = huge
    truncated = folder / "truncated.exr"
    truncated.write_bytes((folder / "m.exr").read_bytes()[:300])
    kinds["truncated"] = truncated
    garbage = folder / "garbage.json"
    garbage.write_bytes(b"\xff\xfe{\x00")
    kinds["not text"] = garbage
    return kinds


COMMANDS = {
    "bake": lambda p, o: ("bake", p, "-o", o / "b.json"),
    "emit": lambda p, o: ("emit", p, "--lang", "glsl", "-o", o / "e.glsl"),
    "export": lambda p, o: ("export", p, "--profile", "three", "-o", o / "x.json"),
    # glTF reads the whole map in memory (the specular cube), not a strip at a time.
    "export gltf": lambda p, o: ("export", p, "--profile", "gltf", "--specular-size", "32", "-o", o / "g.json"),
    "import": lambda p, o: ("import", p, "--profile", "three", "-o", o / "i.json"),
    "tradeoff": lambda p, o: ("tradeoff", p, "--orders", "1-2", "--forms", "folded"),
    "preview": lambda p, o: ("preview", p, "--orders", "1", "--forms", "folded", "-o", o / "p.html"),
    "validate": lambda p, o: ("validate", p),
    "build": lambda p, o: ("build", "--config", p, "--quiet"),
    "check": lambda p, o: ("check", "--config", p),
}


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_refuses_every_bad_path_in_one_line(tmp_path, monkeypatch, command: str) -> None:
    write_exr(tmp_path / "m.exr", (1.0 + np.random.default_rng(1).random((16, 32, 3))).astype(np.float32))
    (tmp_path / "out").mkdir()
    unreadable = tmp_path / "unreadable.exr"
    unreadable.write_bytes((tmp_path / "m.exr").read_bytes())
    real_open = os.open

    def refuse(name: object, *arguments: object) -> int:  # the tests run as root, who reads anything
        if str(name) == str(unreadable):
            raise PermissionError(13, "Permission denied", str(name))
        return real_open(name, *arguments)  # type: ignore[arg-type]

    monkeypatch.setattr(os, "open", refuse)
    for kind, path in {**_path_kinds(tmp_path), "unreadable": unreadable}.items():
        before = snapshot(tmp_path)
        result = bounded_cli(*COMMANDS[command](path, tmp_path / "out"))
        assert result.code == 2, (command, kind, result.stdout, result.stderr)
        assert_clean(result, tmp_path, before, [])


# Every field of every format shgen reads, set to hostile values.


def _leaves(value: object, path: tuple = ()) -> Iterator[tuple]:
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _leaves(item, (*path, key))
    elif isinstance(value, list) and value:
        yield path  # the whole list, then each item
        for index, item in enumerate(value):
            yield from _leaves(item, (*path, index))
    else:
        yield path


def _set(document: object, path: tuple, value: object) -> object:
    if not path:
        return value
    changed = copy.deepcopy(document)
    holder = changed
    for key in path[:-1]:
        holder = holder[key]  # type: ignore[index]
    holder[path[-1]] = value  # type: ignore[index]
    return changed


COEFFICIENT_FILE = {
    "shgen": "0.1.0",
    "sources": [{"path": "m.exr", "sha256": "0" * 64}],
    "layout": "equirect",
    "texture": "equirect",
    "order": 2,
    "coefficients": [[0.9, 0.8, 0.7], [0.1, 0.1, 0.1], [0.2, 0.2, 0.2], [0.05, 0.05, 0.05]],
    "lights": [{"direction": [0.0, 1.0, 0.0], "irradiance": [2.0, 2.0, 2.0], "angular_radius_degrees": 1.0}],
    "light_search": {"requested": "auto", "found": 1, "kept": 1, "max_irradiance_error_by_count": [0.3, 0.02]},
}
ENGINE_FILES = {
    "three": {"object": {"type": "LightProbe", "sh": [0.5] * 27, "userData": {"shgen": {"texture": "equirect"}}}},
    "unity": {"SphericalHarmonicsL2": [0.1] * 27, "texture": "equirect"},
    "babylon": {"harmonics": [[0.3, 0.3, 0.3]] * 9, "texture": "cube"},
    "gltf": {
        "extensions": {
            "EXT_lights_image_based": {
                "lights": [
                    {"intensity": 1.0, "rotation": [0, 0, 0, 1], "irradianceCoefficients": [[0.4, 0.4, 0.4]] * 9}
                ]
            }
        }
    },
}
FORMATS = {"coefficients": COEFFICIENT_FILE, **ENGINE_FILES}
CASES = [(name, leaf) for name, document in FORMATS.items() for leaf in _leaves(document)]


def _json(value: object) -> str:
    return json.dumps(value, allow_nan=True)


@settings(settings.get_profile(PROFILE))
@given(case=st.sampled_from(CASES), value=st.sampled_from(HOSTILE) | st.text(max_size=40) | st.floats())
def test_every_field_of_every_format_set_to_hostile_values(tmp_path, case, value) -> None:
    name, leaf = case
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    source = folder / f"{name}.json"
    source.write_text(_json(_set(FORMATS[name], leaf, value)))
    before = snapshot(folder)
    if name == "coefficients":
        outputs = [folder / "e.glsl"]
        result = bounded_cli("emit", source, "--lang", "glsl", "-o", outputs[0])
    else:
        outputs = [folder / "i.json"]
        result = bounded_cli("import", source, "--profile", name, "-o", outputs[0])
    assert_clean(result, folder, before, outputs)
    if result.code == 0 and name != "coefficients":  # an imported file must emit in turn
        snippet = folder / "i.glsl"
        before = snapshot(folder)
        emitted = bounded_cli("emit", outputs[0], "--lang", "glsl", "-o", snippet)
        assert_clean(emitted, folder, before, [snippet])


FILAMENT_LINE = "( 0.500000000000000,  0.400000000000000,  0.300000000000000); // L00, irradiance, pre-scaled base"


@settings(settings.get_profile(PROFILE))
@given(line=st.integers(0, 8), value=st.sampled_from([*HOSTILE_TEXT[:6], "nan", "inf", "1e308", "-0.0", "(", ")"]))
def test_every_line_of_a_filament_file_set_to_hostile_text(tmp_path, line: int, value: str) -> None:
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    lines = [FILAMENT_LINE] * 9
    lines[line] = lines[line].replace("0.400000000000000", value, 1)
    source = folder / "sh.txt"
    source.write_text("\n".join(lines) + "\n")
    before = snapshot(folder)
    output = folder / "i.json"
    assert_clean(bounded_cli("import", source, "--profile", "filament", "-o", output), folder, before, [output])


BANNER_FIELDS = ("// Source: ", "// Options: ", "// Regenerate: ", "// Measured: ")


@settings(settings.get_profile(PROFILE))
@given(field=st.sampled_from(BANNER_FIELDS), value=st.sampled_from(HOSTILE_TEXT) | st.text(max_size=30))
def test_every_banner_field_of_a_snippet_given_to_validate_set_to_hostile_text(
    tmp_path, field: str, value: str
) -> None:
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    image = write_exr(folder / "m.exr", np.full((16, 32, 3), 0.5, np.float32))
    snippet = folder / "m.glsl"
    assert bounded_cli("emit", image, "--lang", "glsl", "-o", snippet).code == 0
    lines = snippet.read_text().split("\n")
    index = next(k for k, line in enumerate(lines) if line.startswith(field))
    lines[index] = field + value
    snippet.write_text("\n".join(lines))
    before = snapshot(folder)
    assert_clean(bounded_cli("validate", snippet), folder, before, [])


CACHE_FIELDS = ("key", "content_sha256", "content")


@settings(settings.get_profile(PROFILE))
@given(field=st.sampled_from(CACHE_FIELDS), value=st.sampled_from(HOSTILE))
def test_every_field_of_a_cache_entry_set_to_hostile_values(tmp_path, monkeypatch, field: str, value: object) -> None:
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    monkeypatch.setenv("XDG_CACHE_HOME", str(folder / "cache"))
    write_exr(folder / "m.exr", np.full((16, 32, 3), 0.5, np.float32))
    config = folder / "shgen.toml"
    config.write_text('[[probe]]\ninputs = ["m.exr"]\noutputs = [{ lang = "glsl", path = "m.glsl" }]\n')
    assert bounded_cli("build", "--config", config, "--quiet").code == 0
    clean = (folder / "m.glsl").read_bytes()
    entry = next((folder / "cache").rglob("*.json"))
    document = json.loads(entry.read_text())
    document[field] = value
    entry.write_text(_json(document))
    before = snapshot(folder)
    result = bounded_cli("build", "--config", config, "--quiet")
    assert_clean(result, folder, before, [folder / "m.glsl"])
    assert result.code == 0 and (folder / "m.glsl").read_bytes() == clean


CONFIG_VALUES = [*HOSTILE_TEXT[:5], "1e308", "nan", "-0.0"]


@settings(settings.get_profile(PROFILE))
@given(
    key=st.sampled_from(
        ["order", "lang", "name", "layer", "precision", "form", "lights", "max-error", "path", "inputs"]
    ),
    value=st.sampled_from(CONFIG_VALUES) | st.integers() | st.floats(allow_nan=True),
)
# Found by the search: build read the map (which warned of too few texels for order 21) before
# it checked the probe's options (the folded form stops at 20), so its refusal was two lines.
@example(key="order", value=21)
def test_every_config_field_set_to_hostile_values(tmp_path, key: str, value: object) -> None:
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    write_exr(folder / "m.exr", np.full((16, 32, 3), 0.5, np.float32))
    output = {"lang": "glsl", "path": "m.glsl"}
    probe: dict[str, object] = {"inputs": ["m.exr"]}
    if key in ("lang", "path"):
        output[key] = value  # type: ignore[assignment]
    else:
        probe[key] = value
    config = folder / "shgen.toml"
    lines = ["[[probe]]"] + [f"{k} = {_toml(v)}" for k, v in probe.items()]
    lines.append("outputs = [{ " + ", ".join(f"{k} = {_toml(v)}" for k, v in output.items()) + " }]")
    config.write_text("\n".join(lines) + "\n")
    before = snapshot(folder)
    result = bounded_cli("build", "--config", config, "--quiet", "--no-cache")
    produced = [folder / str(output["path"])] if isinstance(output["path"], str) and output["path"] else []
    assert_clean(result, folder, before, produced)


def _toml(value: object) -> str:
    if isinstance(value, float):
        return (
            "nan"
            if value != value
            else ("inf" if value == float("inf") else "-inf" if value == -float("inf") else repr(value))
        )
    if isinstance(value, int):
        return str(value)
    return json.dumps(value)  # a basic string: JSON's escapes are TOML's


# Signals at any moment of a build.

SIGNAL_PROBES = 12


@pytest.fixture(scope="module")
def signal_project(tmp_path_factory) -> tuple[Path, dict[str, bytes]]:
    """A project with old outputs, and the bytes a finished build gives each output."""
    folder = tmp_path_factory.mktemp("signalled")
    (folder / "out").mkdir()
    rng = np.random.default_rng(9)
    lines = []
    for k in range(SIGNAL_PROBES):
        write_exr(folder / f"m{k}.exr", (0.5 + rng.random((32, 64, 3))).astype(np.float32))
        (folder / "out" / f"m{k}.glsl").write_text("old\n")
        lines += [
            "[[probe]]",
            f'inputs = ["m{k}.exr"]',
            "order = 7",
            f'outputs = [{{ lang = "glsl", path = "out/m{k}.glsl" }}]',
        ]
    (folder / "shgen.toml").write_text("\n".join(lines) + "\n")
    finished = tmp_path_factory.mktemp("finished")
    shutil.copytree(folder, finished, dirs_exist_ok=True)
    done = run_shgen(["build", "--quiet", "--no-cache"], finished)
    assert done.returncode == 0
    return folder, {p.name: p.read_bytes() for p in (finished / "out").iterdir()}


def _catching(pid: int, number: int) -> bool:
    """Whether the process has a handler for the signal (its SigCgt mask in /proc)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    mask = next((int(line.split()[1], 16) for line in status.splitlines() if line.startswith("SigCgt:")), 0)
    return bool(mask >> (number - 1) & 1)


def _wait_until_shgen_catches(build: subprocess.Popen) -> None:
    """Until shgen's __main__ has set its handlers, or the process has ended: before that the
    interpreter itself is starting (on a loaded machine that can pass any fixed delay), and a
    signal then is Python's to handle, not shgen's. Python catches SIGINT from its start, so
    SIGTERM tells: __main__ sets it last."""
    deadline = time.monotonic() + 30
    while build.poll() is None and not _catching(build.pid, signal.SIGTERM) and time.monotonic() < deadline:
        time.sleep(0.002)


@settings(settings.get_profile(PROFILE), max_examples=4 if PROFILE == "quick" else 200)
@given(
    delay=st.floats(0.0, 1.7),  # from when shgen's handlers are set (the build starts about 0.3 s later)
    stop=st.sampled_from([signal.SIGTERM, signal.SIGINT]),
    jobs=st.sampled_from(["1", "2"]),
)
def test_a_signal_at_any_moment_leaves_every_file_old_or_new(signal_project, tmp_path_factory, delay, stop, jobs):
    template, expected = signal_project
    folder = tmp_path_factory.mktemp("run")
    shutil.copytree(template, folder, dirs_exist_ok=True)
    build = subprocess.Popen(
        [sys.executable, "-m", "shgen", "build", "--quiet", "--no-cache", "--jobs", jobs],
        cwd=folder,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    _wait_until_shgen_catches(build)
    time.sleep(delay)
    sent = time.monotonic()
    try:
        if stop == signal.SIGINT:
            os.killpg(build.pid, stop)  # Ctrl-C reaches the whole group
        else:
            build.send_signal(stop)
    except ProcessLookupError:
        pass  # it finished first
    _, stderr = build.communicate(timeout=30)
    assert time.monotonic() - sent < within(2.0)
    assert build.returncode in (0, 128 + stop), (build.returncode, stderr)
    assert b"Traceback" not in stderr and b"internal error" not in stderr, stderr
    for path in (folder / "out").iterdir():
        assert not path.name.startswith("."), path  # no temporary left
        assert path.read_bytes() in (b"old\n", expected[path.name]), path
