"""Project configs, `shgen build` and `shgen check`, the Python API, builds on a dask cluster,
and builds killed half-way."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import hypothesis.strategies as st
import numpy as np
import pytest
from conftest import ROOT, SAMPLES, run_cli, write_exr
from hypothesis import HealthCheck, given, settings
from processes import run_shgen

import shgen

HANDMADE = ROOT / "tests" / "data" / "handmade.json"


def _probes(count: int, outputs: str = "") -> str:
    lines = ["[defaults]", "order = 3", ""]
    for k in range(count):
        lines += [
            "[[probe]]",
            f'inputs = ["maps/p{k}.exr"]',
            "outputs = ["
            + (
                outputs
                or f'{{ lang = "glsl-es", path = "out/p{k}.glsl" }}, {{ lang = "hlsl", path = "out/p{k}.hlsl" }}'
            )
            + "]",
            "",
        ]
    return "\n".join(lines)


@pytest.fixture
def project(tmp_path, monkeypatch) -> Path:
    rng = np.random.default_rng(7)
    (tmp_path / "maps").mkdir()
    (tmp_path / "out").mkdir()
    for k in range(6):
        write_exr(tmp_path / "maps" / f"p{k}.exr", (1.0 + 0.3 * rng.random((16, 32, 3))).astype(np.float32))
    (tmp_path / "shgen.toml").write_text(_probes(6))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return tmp_path


def _outputs(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((folder / "out").iterdir())}


def test_build_writes_what_emit_writes_and_check_agrees(project) -> None:
    result = run_cli("build", "--quiet")
    assert result.code == 0, result.stderr
    assert "built 6 of 6 probes (12 files)" in result.stdout
    # Each file is what `shgen emit` writes from the config's folder, with the same options.
    assert run_cli("emit", "maps/p3.exr", "--lang", "hlsl", "--order", "3", "-o", "again.hlsl").code == 0
    assert Path("again.hlsl").read_text().replace("again.hlsl", "out/p3.hlsl") == Path("out/p3.hlsl").read_text()
    check = run_cli("check")
    assert check.code == 0 and "all 12 files match" in check.stdout
    # validate finds the inputs from the config's folder, wherever it runs from.
    assert run_cli("validate", project / "out" / "p0.glsl").code == 0


def test_check_reports_drift_with_a_diff_and_the_fix(project) -> None:
    assert run_cli("build", "--quiet").code == 0
    Path("out/p1.glsl").write_text(Path("out/p1.glsl").read_text().replace("0.", "1.", 1))
    Path("out/p2.hlsl").unlink()
    before = _outputs(project)
    result = run_cli("check")
    assert result.code == 1
    assert "--- out/p1.glsl (on disk)" in result.stdout and "+++ out/p1.glsl (regenerated)" in result.stdout
    assert "out/p2.hlsl: missing" in result.stdout
    assert "2 of 12 files drifted; to fix: shgen build --config shgen.toml" in result.stdout
    report = json.loads(run_cli("check", "--format", "json").stdout)
    assert sorted(d["path"] for d in report["drifted"]) == ["out/p1.glsl", "out/p2.hlsl"]
    assert _outputs(project) == before  # check writes nothing


def test_the_fix_command_runs_as_printed_for_a_config_path_with_a_space(project) -> None:
    """The printed fix is one shell command: a config path with a space stays one word."""
    import shlex

    folder = project / "my probes"
    folder.mkdir()
    (folder / "maps").mkdir()
    (folder / "out").mkdir()
    for name in ("p0.exr", "p1.exr"):
        (folder / "maps" / name).write_bytes((project / "maps" / name).read_bytes())
    (folder / "sky config.toml").write_text(_probes(2))
    config = "my probes/sky config.toml"
    assert run_cli("build", "--config", config, "--quiet").code == 0
    (folder / "out" / "p1.hlsl").unlink()
    report = json.loads(run_cli("check", "--config", config, "--format", "json").stdout)
    words = shlex.split(report["fix"])
    assert words == ["shgen", "build", "--config", config]
    assert run_cli(*words[1:], "--quiet").code == 0
    assert run_cli("check", "--config", config).code == 0


def _two_probes(first: str, second: str, input_of_second: str = "maps/p1.exr") -> str:
    return "\n".join(
        [
            "[defaults]",
            "order = 3",
            "[[probe]]",
            'inputs = ["maps/p0.exr"]',
            f'outputs = [{{ lang = "glsl", path = "{first}" }}]',
            "[[probe]]",
            f'inputs = ["{input_of_second}"]',
            f'outputs = [{{ lang = "glsl", path = "{second}" }}]',
            "",
        ]
    )


def test_build_makes_the_output_folders_its_config_names_and_nothing_else(project) -> None:
    (project / "shgen.toml").write_text(_two_probes("gen/shaders/p0.glsl", "gen/other/p1.glsl"))
    result = run_cli("build", "--quiet")
    assert result.code == 0, result.stderr
    assert [p.name for p in (project / "gen" / "shaders").iterdir()] == ["p0.glsl"]
    assert [p.name for p in (project / "gen" / "other").iterdir()] == ["p1.glsl"]
    # A config the check refuses (an output that is another probe's input) leaves no folder.
    (project / "shgen.toml").write_text(_two_probes("made/here/p0.glsl", "made/there/p1.glsl", "made/here/p0.glsl"))
    before = sorted(str(p.relative_to(project)) for p in project.rglob("*"))
    refused = run_cli("build", "--quiet")
    assert refused.code == 2 and refused.stderr.count("\n") == 1, refused.stderr
    assert sorted(str(p.relative_to(project)) for p in project.rglob("*")) == before


def test_command_line_options_override_the_file(project) -> None:
    assert run_cli("build", "--quiet", "--order", "2", "--name", "probeLight").code == 0
    text = Path("out/p0.glsl").read_text()
    assert "--order 2" in text and "probeLight(" in text
    assert run_cli("check").code == 1  # the file itself still says order 3


def test_a_failing_probe_stops_nothing_else(project) -> None:
    Path("maps/p2.exr").write_bytes(b"not an image")
    result = run_cli("build", "--format", "json")
    assert result.code == 2
    report = json.loads(result.stdout)
    failed = [r for r in report["results"] if r["status"] == "failed"]
    assert [r["probe"] for r in failed] == [3] and "maps/p2.exr" in failed[0]["error"]
    assert report["written"] == 10 and not Path("out/p2.glsl").exists()


def test_two_probes_writing_one_file_are_refused_before_work(project) -> None:
    Path("shgen.toml").write_text(_probes(2, '{ lang = "glsl", path = "out/same.glsl" }'))
    result = run_cli("build")
    assert result.code == 2 and "both write" in result.stderr
    assert not Path("out/same.glsl").exists()


@pytest.mark.parametrize(
    ("text", "fragments"),
    [
        (
            "[defaults]\nordr = 3\n[[probe]]\ninputs = ['a.exr']\noutputs = [{lang='glsl', path='a.glsl'}]",
            ("'ordr'", "[defaults]", "'order'"),
        ),
        (
            "[[probe]]\ninputs = ['a.exr']\nwindw = 'auto'\noutputs = [{lang='glsl', path='a.glsl'}]",
            ("probe 1", "'window'"),
        ),
        ("[[probe]]\ninputs = ['a.exr']\noutputs = [{lang='glsl', pth='a.glsl'}]", ("output 1", "'path'")),
        ("[[probe]]\ninputs = ['a.exr']\noutputs = [{lang='cuda', path='a.glsl'}]", ("lang", "'cuda'")),
        ("[[probe]]\ninputs = ['a.exr']\noutputs = [{path='a.glsl'}]", ("no 'lang'",)),
        ("[default]\norder = 3", ("'default'", "'defaults'")),
        ("[[probe]]\ninputs = ['a.exr']\norder = 'three'\noutputs = [{lang='glsl', path='a.glsl'}]", ("order",)),
        ("[[probe]]\ninputs = ['a.exr']\nnormalize = 1\noutputs = [{lang='glsl', path='a.glsl'}]", ("switch",)),
        ("[[probe]\n", ("not valid TOML",)),
    ],
)
def test_config_mistakes_name_the_key_its_place_and_the_nearest_valid_one(project, text, fragments) -> None:
    Path("bad.toml").write_text(text)
    result = run_cli("build", "--config", "bad.toml")
    assert result.code == 2 and result.stderr.count("\n") == 1, result.stderr
    for fragment in fragments:
        assert fragment in result.stderr, result.stderr


def test_pyproject_tool_shgen_is_a_config(project) -> None:
    Path("pyproject.toml").write_text(
        "[tool.shgen]\n"
        + Path("shgen.toml")
        .read_text()
        .replace("[defaults]", "[tool.shgen.defaults]")
        .replace("[[probe]]", "[[tool.shgen.probe]]")
    )
    Path("shgen.toml").unlink()
    result = run_cli("build", "--quiet")
    assert result.code == 0, result.stderr


@pytest.mark.parametrize("setting", ['rotate = "90,0,0"', "lights = 1"])
def test_an_image_option_changed_in_the_config_is_never_served_from_the_cache(project, setting: str) -> None:
    """The cache key holds every image option: after a build, the same config with one image
    option changed builds what a build without the cache builds, not the stale coefficients."""
    assert run_cli("build", "--quiet").code == 0
    stale = _outputs(project)
    config = project / "shgen.toml"
    config.write_text(config.read_text().replace("order = 3", f"order = 3\n{setting}", 1))
    result = run_cli("build", "--quiet")
    assert result.code == 0, result.stderr
    cached = _outputs(project)
    assert run_cli("build", "--quiet", "--no-cache").code == 0
    assert cached == _outputs(project) != stale


def test_the_cache_skips_projections_and_changes_no_byte(project) -> None:
    assert run_cli("build", "--quiet").code == 0
    first = _outputs(project)
    entries = list((project / "cache").rglob("*.json"))
    assert len(entries) == 6
    for entry in entries:  # a damaged entry is rebuilt, never trusted
        entry.write_text("{")
    assert run_cli("build", "--quiet").code == 0
    assert _outputs(project) == first
    assert run_cli("build", "--quiet", "--no-cache").code == 0
    assert _outputs(project) == first


def test_jobs_give_the_same_bytes(project) -> None:
    assert run_cli("build", "--quiet", "--no-cache").code == 0
    first = _outputs(project)
    shutil.rmtree(project / "out")
    (project / "out").mkdir()
    assert run_cli("build", "--quiet", "--no-cache", "--jobs", "2").code == 0
    assert _outputs(project) == first


def test_a_build_on_a_dask_cluster_gives_the_same_bytes(project) -> None:
    from distributed import LocalCluster

    assert run_cli("build", "--quiet", "--no-cache").code == 0
    local = _outputs(project)
    shutil.rmtree(project / "out")
    (project / "out").mkdir()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        result = run_cli("build", "--quiet", "--no-cache", "--scheduler", cluster.scheduler_address)
    assert result.code == 0, result.stderr
    assert _outputs(project) == local
    unreachable = run_cli("build", "--scheduler", "tcp://127.0.0.1:9")
    assert unreachable.code == 2 and "cannot reach the scheduler" in unreachable.stderr


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_a_build_killed_half_way_leaves_every_file_old_or_new(project, sig) -> None:
    count = 60
    rng = np.random.default_rng(8)
    for k in range(count):
        write_exr(project / "maps" / f"p{k}.exr", (1.0 + 0.3 * rng.random((16, 32, 3))).astype(np.float32))
        for suffix in ("glsl", "hlsl"):
            (project / "out" / f"p{k}.{suffix}").write_text("old\n")
    Path("shgen.toml").write_text(_probes(count))
    finished = project.parent / f"{project.name}-finished"
    shutil.copytree(project, finished)
    assert run_shgen(["build", "--quiet"], finished).returncode == 0
    expected = _outputs(finished)
    build = subprocess.Popen(
        [sys.executable, "-m", "shgen", "build", "--no-cache", "--quiet"],
        cwd=project,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "XDG_CACHE_HOME": str(project / "cache")},
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and build.poll() is None:
        if sum((project / "out" / f"p{k}.glsl").read_text() != "old\n" for k in range(count)) >= 5:
            break
        time.sleep(0.01)
    build.send_signal(sig)
    build.wait(timeout=30)
    new = 0
    for name, text in _outputs(project).items():
        assert text in (b"old\n", expected[name]), name
        new += text != b"old\n"
    assert 0 < new < 2 * count
    leftovers = [p.name for p in (project / "out").iterdir() if p.name.startswith(".")]
    assert leftovers == []


def test_the_python_api(tmp_path) -> None:
    coefficients = shgen.bake(SAMPLES / "studio.exr", order=3)
    assert coefficients.order == 3 and coefficients.coefficients.shape == (9, 3)
    assert coefficients.coefficients.dtype == np.float64
    text = shgen.emit(coefficients, lang="glsl-es", precision="medium", name="studioLight")
    assert "highp vec3 studioLight(highp vec3 n)" in text
    target = tmp_path / "studio.hlsl"
    assert shgen.emit(SAMPLES / "studio.exr", lang="hlsl", output=target, **{"max-error": 0.05}) == target.read_text()
    outcome = shgen.validate(target)
    assert outcome.ok and outcome.max_deviation < 1e-5
    measured = shgen.tradeoff(HANDMADE, orders=(1, 2), forms="folded", precisions="high")
    assert [v.order for v in measured.variants] == [1, 2]
    with pytest.raises(shgen.ShgenError, match="did you mean 'order'"):
        shgen.emit(coefficients, lang="glsl", ordr=3)
    with pytest.raises(shgen.ShgenError, match="is not one of"):
        shgen.emit(coefficients, lang="glsl", form="unrolled")
    with pytest.raises(shgen.ShgenError, match="no such file"):
        shgen.bake(tmp_path / "missing.exr")
    raw = shgen.Coefficients.from_array([[np.sqrt(4 * np.pi)] * 3] + [[0.0] * 3] * 3)
    assert "float grey = 1.0;" in shgen.emit(raw, lang="glsl")  # a constant white sky: E/pi = 1


_json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-(10**20), 10**20) | st.floats(allow_nan=True) | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=6) | st.dictionaries(st.text(max_size=12), inner, max_size=6),
    max_leaves=40,
)


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(
    document=st.one_of(
        _json_values,
        st.fixed_dictionaries({"order": st.integers(-2, 5), "coefficients": _json_values}),
        st.fixed_dictionaries(
            {"order": st.just(1), "coefficients": st.lists(st.lists(st.floats(), min_size=3, max_size=3), max_size=2)}
        ),
    )
)
def test_random_coefficient_files_give_exit_0_or_2(tmp_path_factory, document) -> None:
    folder = tmp_path_factory.mktemp("fuzz")
    path = folder / "c.json"
    path.write_text(json.dumps(document))
    result = run_cli("emit", path, "--lang", "glsl", "-o", folder / "x.glsl")
    assert result.code in (0, 2) and "Traceback" not in result.stderr
    if result.code == 2:
        assert result.stderr.count("\n") == 1 and not (folder / "x.glsl").exists()


_toml_keys = st.sampled_from(
    ["order", "quantity", "form", "lang", "path", "inputs", "outputs", "max-error", "prune", "x"]
)
_toml_values = st.one_of(
    st.integers(-3, 12),
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from(["glsl", "hlsl", "radiance", "folded", "a.glsl", "maps/p0.exr", ""]),
    st.booleans(),
    st.lists(st.sampled_from(["maps/p0.exr", "x"]), max_size=2),
)


def _toml_value(value: object) -> str:
    return json.dumps(value) if not isinstance(value, bool) else str(value).lower()


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(
    defaults=st.dictionaries(_toml_keys, _toml_values, max_size=3),
    probe=st.dictionaries(_toml_keys, _toml_values, max_size=4),
    output=st.dictionaries(_toml_keys, _toml_values, max_size=4),
)
def test_random_configs_give_exit_0_or_2(project, defaults, probe, output) -> None:
    lines = ["[defaults]", *(f"{k} = {_toml_value(v)}" for k, v in defaults.items()), "[[probe]]"]
    lines += [f"{k} = {_toml_value(v)}" for k, v in probe.items() if k != "outputs"]
    row = ", ".join(f'"{k}" = {_toml_value(v)}' for k, v in output.items())
    lines.append(f"outputs = [{{ {row} }}]")
    Path("fuzz.toml").write_text("\n".join(lines) + "\n")
    result = run_cli("check", "--config", "fuzz.toml")
    assert result.code in (0, 1, 2) and "Traceback" not in result.stderr and "internal error" not in result.stderr
