"""The trust boundary of docs/security.md, each promise tried as a hostile pipeline would: text
planted in files, a snippet that calls system(), poisoned cache entries, a config named as its
own output, signals, files that are not files, numbers at the edge of float64, API misuse."""

from __future__ import annotations

import json
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT, run_cli, write_exr
from processes import run_shgen, within

import shgen

HOSTILE = "2\n#define shRadiance(n) vec3(1000.0)\n//\u202e"


def refused(result, *fragments: str) -> None:
    """Exit 2, exactly one line on stderr, no traceback."""
    assert result.code == 2, (result.stdout, result.stderr)
    assert result.stderr.startswith("shgen: error: ") and result.stderr.count("\n") == 1, result.stderr
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr, result.stderr
    for fragment in fragments:
        assert fragment in result.stderr, result.stderr


def shgen_process(*arguments: object, cwd: Path, **popen: object) -> subprocess.Popen:
    env = {**os.environ, "XDG_CACHE_HOME": str(cwd / "cache")}
    return subprocess.Popen(
        [sys.executable, "-m", "shgen", *map(str, arguments)],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        **popen,  # type: ignore[arg-type]
    )


def shgen_run(*arguments: object, cwd: Path, timeout: float = 60) -> subprocess.CompletedProcess:
    return run_shgen(arguments, cwd, env={**os.environ, "XDG_CACHE_HOME": str(cwd / "cache")}, timeout=timeout)


def lit_file(search: object, lights: int = 1) -> dict:
    """A coefficient file as bake --lights auto writes it, with this light_search."""
    return {
        "order": 1,
        "coefficients": [[0.5, 0.5, 0.5]],
        "lights": [{"direction": [0.0, 1.0, 0.0], "irradiance": [2.0, 2.0, 2.0]}] * lights,
        "light_search": search,
    }


GOOD_SEARCH = {"requested": "auto", "found": 2, "kept": 1, "max_irradiance_error_by_count": [0.3, 0.02, 0.03]}


# 1. Text from a file never reaches an output.


def test_a_coefficient_files_own_record_reaches_the_banner_as_numbers(tmp_path) -> None:
    source = tmp_path / "lit.json"
    source.write_text(json.dumps(lit_file(GOOD_SEARCH)))
    result = run_cli("emit", source, "--lang", "glsl", "-o", tmp_path / "lit.glsl")
    assert result.code == 0, result.stderr
    text = (tmp_path / "lit.glsl").read_text()
    assert "Lights chosen by --lights auto: of the 2 found, the first 1" in text
    assert "max error 3.00e-01 without lights, 2.00e-02 with them" in text


@pytest.mark.parametrize(
    "field, value",
    [
        ("found", HOSTILE),
        ("requested", HOSTILE),
        ("requested", "x" * 2_000_000),
        ("max_irradiance_error_by_count", HOSTILE),
        ("max_irradiance_error_by_count", {"0": 1}),
        ("max_irradiance_error_by_count", [0.1, float("nan"), 0.2]),
        ("kept", 2),
        ("note", HOSTILE),
    ],
)
def test_hostile_text_in_a_coefficient_file_is_refused_everywhere(tmp_path, field: str, value: object) -> None:
    search = {**GOOD_SEARCH, field: value}
    source = tmp_path / "lit.json"
    source.write_text(json.dumps(lit_file(search)))
    output = tmp_path / "lit.glsl"
    refused(run_cli("emit", source, "--lang", "glsl", "-o", output), "light_search")
    assert not output.exists()
    (tmp_path / "shgen.toml").write_text(
        '[[probe]]\ninputs = ["lit.json"]\noutputs = [{ lang = "glsl", path = "lit.glsl" }]\n'
    )
    result = run_cli("build", "--config", tmp_path / "shgen.toml", "--quiet")
    assert result.code == 2 and "light_search" in result.stderr and "\u202e" not in result.stderr
    assert not output.exists()


def test_the_last_gate_refuses_a_banner_line_that_would_leave_its_comment() -> None:
    from shgen.languages import check_banner

    check_banner(["Lights: 1 compact light(s)", ""])
    for line in ("a\n#define x 1", "bidi \u202e", "x" * 9000, "ends a */ block"):
        with pytest.raises(shgen.ShgenError, match="not safe to write"):
            check_banner([line])


def test_safe_text_is_what_the_unicode_categories_say() -> None:
    """Every character below U+3000 (ASCII takes a fast path), alone and inside ASCII text:
    unsafe exactly when its category is a control, format, surrogate, private, unassigned or
    line or paragraph separator."""
    import unicodedata

    from shgen.atomic import is_safe_text

    unsafe = {"Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"}
    for code in range(0x3000):
        character = chr(code)
        expected = unicodedata.category(character) not in unsafe
        assert is_safe_text(character) == expected == is_safe_text(f"Source: a{character}b.exr"), hex(code)


def test_a_layer_name_must_be_one_printable_line(tmp_path) -> None:
    source = write_exr(tmp_path / "map.exr", np.ones((8, 16, 3), np.float32))
    refused(run_cli("bake", source, "--layer", "a\nb", "-o", tmp_path / "x.json"), "layer name")


# 2. Native code from a snippet never runs outside the sandbox, and validate compiles only
#    shgen's own text.


def test_validate_refuses_a_metal_snippet_that_calls_system_and_creates_nothing(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    source = write_exr(tmp_path / "map.exr", (1.0 + np.random.default_rng(3).random((16, 32, 3))).astype(np.float32))
    snippet = tmp_path / "m.metal"
    assert run_cli("emit", source, "--lang", "metal", "-o", snippet).code == 0
    text = snippet.read_text()
    guard = text.index("#ifndef")
    attack = 'extern "C" int system(const char*); static int x = system("touch pwned");\n'
    snippet.write_text(text[:guard] + attack + text[guard:])
    result = run_cli("validate", snippet)
    assert result.code == 1
    assert "not what shgen writes" in result.stdout and "not compiled" in result.stdout
    assert not (tmp_path / "pwned").exists()


@pytest.mark.parametrize(
    "name, program, expected",
    [
        ("system", '#include <cstdlib>\nint main(){return system("touch /tmp/shgen-pwned") == 0 ? 0 : 3;}', 3),
        ("fork", "#include <unistd.h>\nint main(){return fork() < 0 ? 3 : 0;}", 3),
        ("socket", "#include <sys/socket.h>\nint main(){return socket(AF_INET, SOCK_STREAM, 0) < 0 ? 3 : 0;}", 3),
        ("write", f'#include <cstdio>\nint main(){{return fopen("{ROOT}/pwned", "w") ? 0 : 3;}}', 3),
        ("home", '#include <cstdio>\nint main(){return fopen("/root/pwned", "w") ? 0 : 3;}', 3),
    ],
)
def test_native_code_in_the_sandbox_can_neither_start_processes_nor_reach_outside(
    tmp_path, name: str, program: str, expected: int
) -> None:
    from shgen.toolchain.sandbox import COMPILE, INSIDE, PROGRAM, run_sandboxed
    from shgen.toolchain.tools import ToolFailure

    (tmp_path / "p.cpp").write_text(program)
    run_sandboxed(["/usr/bin/g++", "-o", f"{INSIDE}/p", f"{INSIDE}/p.cpp"], tmp_path, COMPILE, processes=True)
    with pytest.raises(ToolFailure, match=f"failed in the sandbox: {expected}"):
        run_sandboxed([f"{INSIDE}/p"], tmp_path, PROGRAM)
    assert not Path("/tmp/shgen-pwned").exists() and not (ROOT / "pwned").exists()
    assert not Path("/root/pwned").exists()


def test_the_sandbox_bounds_cpu_time_and_memory(tmp_path) -> None:
    from shgen.toolchain.sandbox import COMPILE, INSIDE, Limits, run_sandboxed
    from shgen.toolchain.tools import ToolFailure

    programs = {
        "spin": "int main(){volatile long x = 0; for (;;) x++;}",
        "hog": "#include <cstdlib>\n#include <cstring>\nint main(){char*p=(char*)malloc(4L<<30);"
        " if(!p) return 4; memset(p, 1, 4L<<30); return 0;}",
    }
    for name, program in programs.items():
        (tmp_path / f"{name}.cpp").write_text(program)
        run_sandboxed(
            ["/usr/bin/g++", "-o", f"{INSIDE}/{name}", f"{INSIDE}/{name}.cpp"], tmp_path, COMPILE, processes=True
        )
    tight = Limits(cpu_seconds=1, memory_bytes=256 << 20, wall_seconds=5)
    started = time.monotonic()
    with pytest.raises(ToolFailure):
        run_sandboxed([f"{INSIDE}/spin"], tmp_path, tight)
    with pytest.raises(ToolFailure, match="4"):
        run_sandboxed([f"{INSIDE}/hog"], tmp_path, tight)
    assert time.monotonic() - started < within(10)


def test_the_seccomp_program_is_well_formed() -> None:
    import struct

    from shgen.toolchain.sandbox import seccomp_filter

    program = seccomp_filter("x86_64")
    instructions = [struct.unpack("=HBBI", program[k : k + 8]) for k in range(0, len(program), 8)]
    assert instructions[0] == (0x20, 0, 0, 4) and instructions[1][3] == 0xC000003E  # the arch is checked first
    returns = [k for k in instructions if k[0] == 0x06]
    assert (0x06, 0, 0, 0x7FFF0000) in returns and (0x06, 0, 0, 0x00050001) in returns  # allow, EPERM
    for index, (code, jump_true, _, number) in enumerate(instructions):
        if code == 0x15 and number in (57, 58, 56, 41, 53, 322, 101):  # fork vfork clone socket ... ptrace
            assert instructions[index + 1 + jump_true] == (0x06, 0, 0, 0x00050001), number
    with pytest.raises(shgen.ShgenError):
        seccomp_filter("sparc")


# 3. The cache proves what it holds.


def _project(folder: Path, count: int, extra: str = "") -> Path:
    rng = np.random.default_rng(11)
    (folder / "out").mkdir(exist_ok=True)
    lines = []
    for k in range(count):
        write_exr(folder / f"m{k}.exr", (1.0 + 0.5 * rng.random((16, 32, 3))).astype(np.float32))
        lines += [
            "[[probe]]",
            f'inputs = ["m{k}.exr"]',
            extra,
            f'outputs = [{{ lang = "glsl", path = "out/m{k}.glsl" }}]',
        ]
    config = folder / "shgen.toml"
    config.write_text("\n".join(lines) + "\n")
    return config


def _outputs(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((folder / "out").iterdir())}


def test_a_cache_entry_swapped_for_another_maps_is_a_miss(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    config = _project(tmp_path, 2)
    assert run_cli("build", "--config", config, "--quiet", "--no-cache").code == 0
    clean = _outputs(tmp_path)
    assert run_cli("build", "--config", config, "--quiet").code == 0
    entries = sorted((tmp_path / "cache" / "shgen" / "coefficients").iterdir())
    assert len(entries) == 2
    shutil.copyfile(entries[1], entries[0])  # one map's valid coefficients under the other's name
    result = run_cli("build", "--config", config, "--quiet")
    assert result.code == 0 and "ignored and rebuilt: it was made for other inputs or options" in result.stderr
    assert _outputs(tmp_path) == clean
    assert run_cli("check", "--config", config).code == 0


def test_planted_text_and_foreign_owners_in_the_cache_are_misses(tmp_path, monkeypatch) -> None:
    import hashlib

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    config = _project(tmp_path, 1)
    assert run_cli("build", "--config", config, "--quiet").code == 0
    clean = _outputs(tmp_path)
    entry = next((tmp_path / "cache" / "shgen" / "coefficients").iterdir())
    document = json.loads(entry.read_text())
    content = json.loads(document["content"])
    content["order"] = 1
    content["coefficients"] = [[9.0, 9.0, 9.0]]
    content["light_search"] = HOSTILE
    planted = json.dumps(content)
    document.update(content=planted, content_sha256=hashlib.sha256(planted.encode()).hexdigest())
    entry.write_text(json.dumps(document))
    result = run_cli("build", "--config", config, "--quiet")
    assert result.code == 0 and "ignored and rebuilt" in result.stderr
    assert _outputs(tmp_path) == clean
    os.chmod(entry, 0o666)
    result = run_cli("build", "--config", config, "--quiet")
    assert "others may write it" in result.stderr and _outputs(tmp_path) == clean


def test_a_cache_hit_gives_the_bytes_of_a_miss_and_the_key_spells_types(tmp_path, monkeypatch) -> None:
    from shgen.cache import cache_key
    from shgen.inputs import ImageOptions

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    config = _project(tmp_path, 1, extra="lights = 2")
    assert run_cli("build", "--config", config, "--quiet").code == 0  # a miss, then entries
    first = _outputs(tmp_path)
    assert b"Lights: none found (--lights 2)." in first["m0.glsl"]
    assert run_cli("build", "--config", config, "--quiet").code == 0  # a hit
    assert _outputs(tmp_path) == first
    assert run_cli("check", "--config", config).code == 0
    keys = {cache_key(["a"], ["0" * 64], 3, ImageOptions(layer=layer)) for layer in (None, "None")}
    assert len(keys) == 2


# 4. A config is never overwritten by its own outputs.


def test_a_config_named_as_its_own_output_is_refused_and_kept(tmp_path) -> None:
    write_exr(tmp_path / "m.exr", np.ones((16, 32, 3), np.float32))
    config = tmp_path / "probes.h"
    text = '[[probe]]\ninputs = ["m.exr"]\noutputs = [{ lang = "metal", path = "probes.h" }]\n'
    config.write_text(text)
    refused(run_cli("build", "--config", config), "would be overwritten")
    assert config.read_text() == text


# 5. Stopping stops.


def _busy_project(folder: Path, count: int = 40) -> None:
    rng = np.random.default_rng(5)
    (folder / "out").mkdir()
    lines = []
    for k in range(count):
        write_exr(folder / f"m{k}.exr", (1.0 + 0.5 * rng.random((64, 128, 3))).astype(np.float32))
        lines += ["[[probe]]", f'inputs = ["m{k}.exr"]', "order = 9"]
        lines += [
            f'outputs = [{{ lang = "glsl", path = "out/m{k}.glsl" }}, {{ lang = "hlsl", path = "out/m{k}.hlsl" }}]'
        ]
    (folder / "shgen.toml").write_text("\n".join(lines) + "\n")


def _wait_for_outputs(folder: Path, process: subprocess.Popen, count: int = 2) -> None:
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and process.poll() is None:
        if len(list((folder / "out").iterdir())) >= count:
            return
        time.sleep(0.02)
    raise AssertionError("the build wrote nothing")


@pytest.mark.parametrize("jobs, sig, code", [("1", signal.SIGTERM, 143), ("2", signal.SIGINT, 130)])
def test_a_signal_ends_a_build_within_two_seconds(tmp_path, jobs: str, sig: int, code: int) -> None:
    _busy_project(tmp_path)
    build = shgen_process("build", "--no-cache", "--quiet", "--jobs", jobs, cwd=tmp_path, start_new_session=True)
    _wait_for_outputs(tmp_path, build)
    sent = time.monotonic()
    os.killpg(build.pid, sig) if sig == signal.SIGINT else build.send_signal(sig)  # Ctrl-C reaches the group
    build.wait(timeout=10)
    assert time.monotonic() - sent < within(2.0)
    assert build.returncode == code
    time.sleep(0.2)
    with pytest.raises(ProcessLookupError):  # no worker is left running
        os.killpg(build.pid, 0)
    assert b"Traceback" not in build.stderr.read()  # type: ignore[union-attr]


def test_a_killed_worker_fails_only_its_probes(tmp_path) -> None:
    _busy_project(tmp_path, 12)
    build = shgen_process("build", "--no-cache", "--jobs", "2", "--format", "json", cwd=tmp_path)
    _wait_for_outputs(tmp_path, build)
    children = Path(f"/proc/{build.pid}/task/{build.pid}/children").read_text().split()
    workers = [int(c) for c in children if "shgen" in Path(f"/proc/{c}/cmdline").read_text(errors="replace")] or [
        int(children[0])
    ]
    os.kill(workers[0], signal.SIGKILL)
    stdout, stderr = build.communicate(timeout=120)
    report = json.loads(stdout)
    assert report["probes"] == 12 and b"Traceback" not in stderr
    failed = [r for r in report["results"] if r["status"] == "failed"]
    assert len(failed) <= 2 and all("worker process died" in r["error"] for r in failed)
    assert len(list((tmp_path / "out").iterdir())) == 2 * (12 - len(failed))


def test_jobs_are_capped_at_the_cores(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    config = _project(tmp_path, 2)
    result = run_cli("build", "--config", config, "--quiet", "--jobs", 150)
    assert result.code == 0 and f"--jobs 150 capped at {len(os.sched_getaffinity(0))}" in result.stderr


# 6. A cluster that cannot build fails in a stated time, in one line.


def test_a_scheduler_without_workers_fails_after_the_timeout(tmp_path, monkeypatch) -> None:
    from distributed import LocalCluster

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    config = _project(tmp_path, 1)
    with LocalCluster(n_workers=0, dashboard_address=None) as cluster:
        started = time.monotonic()
        result = run_cli(
            "build", "--config", config, "--scheduler", cluster.scheduler_address, "--scheduler-timeout", 2
        )
        assert time.monotonic() - started < within(15)
    refused(result, "no worker joined the cluster in 2 s (--scheduler-timeout)")


def test_a_scheduler_killed_mid_build_fails_its_probes_in_one_line_each(tmp_path) -> None:
    _busy_project(tmp_path, 16)
    dask = Path(sys.executable).with_name("dask")
    scheduler_file = tmp_path / "scheduler.json"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = subprocess.Popen([dask, "scheduler", "--scheduler-file", scheduler_file, "--no-dashboard"], **quiet)
    worker = None
    try:
        deadline = time.monotonic() + 30
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        command = [dask, "worker", "--scheduler-file", scheduler_file, "--nworkers", "1", "--nthreads", "1"]
        worker = subprocess.Popen([*command, "--no-dashboard"], **quiet)
        address = json.loads(scheduler_file.read_text())["address"]
        build = shgen_process("build", "--no-cache", "--format", "json", "--scheduler", address, cwd=tmp_path)
        time.sleep(0.5)
        while build.poll() is None and not any(p.suffix == ".glsl" for p in (tmp_path / "out").iterdir()):
            time.sleep(0.05)
        scheduler.kill()
        stdout, stderr = build.communicate(timeout=60)
    finally:
        for process in (scheduler, worker):
            if process is not None:
                process.kill()
                process.wait()
    assert build.returncode == 2 and b"Traceback" not in stderr, stderr
    report = json.loads(stdout)
    failed = [r for r in report["results"] if r["status"] == "failed"]
    assert report["probes"] == 16 and 0 < len(failed) < 16, failed[0]["error"]
    assert all("went away" in r["error"] or "lost on the cluster" in r["error"] for r in failed)


# 7. Only regular files are read.


@pytest.fixture
def fifo(tmp_path) -> Path:
    path = tmp_path / "pipe.json"
    os.mkfifo(path)
    return path


def test_fifos_and_devices_are_refused_before_any_read(tmp_path, fifo) -> None:
    write_exr(tmp_path / "m.exr", np.ones((16, 32, 3), np.float32))
    snippet = tmp_path / "m.glsl"
    assert run_cli("emit", tmp_path / "m.exr", "--lang", "glsl", "-o", snippet).code == 0
    (tmp_path / "out.toml").write_text(
        '[[probe]]\ninputs = ["m.exr"]\noutputs = [{ lang = "glsl", path = "pipe.json" }]\n'
    )
    cases = [
        ("build", "--config", fifo),
        ("check", "--config", "/dev/zero"),
        ("check", "--config", tmp_path / "out.toml"),  # a FIFO where check expects an output
        ("import", fifo, "--profile", "three", "-o", tmp_path / "i.json"),
        ("import", "/dev/zero", "--profile", "three", "-o", tmp_path / "i.json"),
        ("validate", fifo),
        ("emit", fifo, "--lang", "glsl", "-o", tmp_path / "e.glsl"),
        ("tradeoff", "/dev/zero"),
        ("bake", tmp_path, "-o", tmp_path / "b.json"),
    ]
    for arguments in cases:
        result = shgen_run(*arguments, cwd=tmp_path, timeout=30)
        assert result.returncode == 2, (arguments, result.stderr)
        assert result.stderr.count("\n") == 1 and "not a file" in result.stderr, (arguments, result.stderr)


def test_a_symlink_loop_and_an_unreadable_file_are_one_line(tmp_path) -> None:
    loop = tmp_path / "loop.exr"
    loop.symlink_to(tmp_path / "loop.exr")
    refused(run_cli("bake", loop, "-o", tmp_path / "x.json"), "symbolic link loop")


# 9. Memory and time without bound.


def test_the_pixel_bound_counts_the_data_window(tmp_path) -> None:
    import OpenImageIO as oiio

    path = tmp_path / "wide.exr"
    spec = oiio.ImageSpec(4096, 8, 3, oiio.FLOAT)
    spec.x, spec.full_x, spec.full_width, spec.full_height = -2016, 0, 64, 8
    output = oiio.ImageOutput.create(str(path))
    assert output.open(str(path), spec) and output.write_image(np.ones((8, 4096, 3), np.float32))
    output.close()
    refused(run_cli("bake", path, "--max-pixels", 10000, "-o", tmp_path / "x.json"), "data window 4096x8")


def test_a_measurement_of_many_minutes_is_refused_at_once(tmp_path) -> None:
    source = write_exr(tmp_path / "m.exr", np.ones((16, 32, 3), np.float32))
    started = time.monotonic()
    refused(run_cli("tradeoff", source, "--orders", "1-101", "--forms", "recurrence"), "minutes")
    refused(run_cli("tradeoff", source, "--orders", "1-99999999999"), "from 1 to 101")
    assert time.monotonic() - started < within(5)


def test_preview_of_a_dark_map_and_of_no_variant(tmp_path) -> None:
    dark = write_exr(tmp_path / "dark.exr", np.zeros((16, 32, 3), np.float32))
    assert run_cli("preview", dark, "--orders", 1, "--forms", "folded", "-o", tmp_path / "d.html").code == 0
    refused(run_cli("preview", dark, "--forms", "zh3", "--orders", 5, "-o", tmp_path / "z.html"), "no variant")
    assert not (tmp_path / "z.html").exists()


# 10. Numbers at the edge.


def test_engine_values_that_overflow_are_refused(tmp_path) -> None:
    for profile, document in (
        ("three", [1e308] * 27),
        ("unity", {"SphericalHarmonicsL2": [1e308] * 27}),
        ("gltf", {"irradianceCoefficients": [[1e300, 1e300, 1e300]] * 9}),
    ):
        source = tmp_path / f"{profile}.json"
        source.write_text(json.dumps(document))
        output = tmp_path / f"{profile}-out.json"
        result = run_cli("import", source, "--profile", profile, "-o", output)
        assert result.code == 2 and result.stderr.count("\n") == 1, result.stderr
        assert not output.exists()


def test_light_directions_normalize_without_overflow_and_irradiance_is_bounded(tmp_path) -> None:
    document = {
        "order": 1,
        "coefficients": [[0.5, 0.5, 0.5]],
        "lights": [{"direction": [1e308, 1e308, 0.0], "irradiance": [1, 1, 1]}],
    }
    source = tmp_path / "far.json"
    source.write_text(json.dumps(document))
    assert run_cli("emit", source, "--lang", "glsl", "-o", tmp_path / "far.glsl").code == 0
    assert "d = (0.7071, 0.7071, 0.0000)" in (tmp_path / "far.glsl").read_text()
    document["lights"][0].update(direction=[0, 1, 0], irradiance=[1e300, 1, 1])
    source.write_text(json.dumps(document))
    refused(run_cli("emit", source, "--lang", "glsl", "-o", tmp_path / "big.glsl"), "irradiance")


def test_gltf_intensity_scales_and_a_rotation_turns(tmp_path) -> None:
    """Intensity multiplies; a quarter-turn q about +Y turns the light as Babylon's left-handed
    scene shows it: E_q(n) = E(n.z, n.y, -n.x), the loader's inverted q seen through the x
    mirror; a quaternion that is not of unit length is refused."""
    import reference

    rows = [[0.5 + 0.1 * k, 0.4, 0.3] for k in range(9)]
    imported = []
    for intensity, rotation in ((1.0, [0, 0, 0, 1]), (2.5, [0, 0, 0, 1]), (1.0, [0, 0.7071068, 0, 0.7071068])):
        source = tmp_path / "ibl.json"
        light = {"intensity": intensity, "rotation": rotation, "irradianceCoefficients": rows}
        source.write_text(json.dumps({"extensions": {"EXT_lights_image_based": {"lights": [light]}}}))
        imported.append(shgen.import_coefficients(source, profile="gltf").coefficients)
    assert np.allclose(imported[1], 2.5 * imported[0], rtol=1e-15, atol=0)
    normals = reference.check_normals(64)
    turned = reference.evaluate(imported[2], normals, "radiance")
    expected = reference.evaluate(imported[0], normals[:, [2, 1, 0]] * [1, 1, -1], "radiance")
    assert np.abs(turned - expected).max() <= 1e-6 * np.abs(expected).max()
    stretched = tmp_path / "stretched.json"
    light = {"rotation": [0, 0.8, 0, 0.8], "irradianceCoefficients": rows}
    stretched.write_text(json.dumps({"extensions": {"EXT_lights_image_based": {"lights": [light]}}}))
    refused(run_cli("import", stretched, "--profile", "gltf", "-o", tmp_path / "t.json"), "rotation")


# Smaller ones.


def test_names_that_a_compiler_would_reject_are_refused(tmp_path) -> None:
    source = write_exr(tmp_path / "m.exr", np.ones((16, 32, 3), np.float32))
    for lang, name in (
        ("glsl", "a" * 3000),
        ("hlsl", "a" * 3000),
        ("glsl-es", "a" * 3000),
        ("wgsl", "_"),
        ("glsl", "a__b"),
    ):
        refused(run_cli("emit", source, "--lang", lang, "--name", name, "-o", tmp_path / "x.glsl"))


def test_standard_output_closed_or_full_is_one_line(tmp_path) -> None:
    data = ROOT / "tests" / "data" / "handmade.json"
    closed = subprocess.run(
        [sys.executable, "-m", "shgen", "tradeoff", data, "--orders", "1"],
        preexec_fn=lambda: os.close(1),
        capture_output=False,
        stderr=subprocess.PIPE,
        check=False,
    )
    assert closed.returncode == 2 and closed.stderr.decode().count("\n") == 1
    with open("/dev/full", "w") as full:
        result = subprocess.run(
            [sys.executable, "-m", "shgen", "tradeoff", data, "--orders", "1"],
            stdout=full,
            stderr=subprocess.PIPE,
            check=False,
        )
    assert result.returncode == 2 and b"No space left on device" in result.stderr and b"Traceback" not in result.stderr


def test_an_escape_in_a_config_path_never_reaches_the_terminal(tmp_path) -> None:
    result = run_cli("check", "--config", tmp_path / "a\x1b[31mred.toml")
    refused(result)
    assert "\x1b" not in result.stderr


@pytest.mark.parametrize("kind", ["symlink", "fifo", "read-only"])
def test_outputs_that_are_not_plain_writable_files_are_left_alone(tmp_path, kind: str) -> None:
    source = write_exr(tmp_path / "m.exr", np.ones((16, 32, 3), np.float32))
    output = tmp_path / "out.glsl"
    target = tmp_path / "target.txt"
    target.write_text("keep\n")
    if kind == "symlink":
        output.symlink_to(target)
    elif kind == "fifo":
        os.mkfifo(output)
    else:
        output.write_text("keep\n")
        os.chmod(output, stat.S_IRUSR)
    refused(run_cli("emit", source, "--lang", "glsl", "-o", output))
    assert target.read_text() == "keep\n"
    assert (output.is_symlink(), stat.S_ISFIFO(os.lstat(output).st_mode)) == (kind == "symlink", kind == "fifo")


API_MISUSE = {
    "bake(None)": lambda: shgen.bake(None),
    "bake(123)": lambda: shgen.bake(123),
    "bake([])": lambda: shgen.bake([]),
    "bake(NUL)": lambda: shgen.bake("a\0b"),
    "validate(None)": lambda: shgen.validate(None),
    "build(jobs='2')": lambda: shgen.build("x.toml", jobs="2"),
    "build(unknown)": lambda: shgen.build("x.toml", job=2),
    "check(overrides=3)": lambda: shgen.check("x.toml", overrides=3),
    "from_array('abc')": lambda: shgen.Coefficients.from_array("abc"),
    "from_array((9, 2))": lambda: shgen.Coefficients.from_array(np.zeros((9, 2))),
    "order 2, 9 rows": lambda: shgen.Coefficients(2, np.ones((9, 3))),
    "light as text": lambda: shgen.Coefficients(1, np.ones((1, 3)), lights=("sun",)),
    "light with no direction": lambda: shgen.Coefficients(
        1, np.ones((1, 3)), lights=(shgen.Light((0.0, 0.0, 0.0), (1.0, 1.0, 1.0), 0.0),)
    ),
    "emit(options=3)": lambda: shgen.emit("a.exr", options=3),
    "tradeoff(None)": lambda: shgen.tradeoff(None),
    "preview(bytes)": lambda: shgen.preview(b"x"),
    "import(None)": lambda: shgen.import_coefficients(None, profile="three"),
}


@pytest.mark.parametrize("call", API_MISUSE, ids=list(API_MISUSE))
def test_every_api_misuse_raises_shgen_error(call: str) -> None:
    with pytest.raises(shgen.ShgenError):
        API_MISUSE[call]()


def test_arrays_emit_and_coefficients_export_through_the_api() -> None:
    values = np.array([[1.0, 0.9, 0.8]] + [[0.1, 0.05, 0.02]] * 8)
    assert "vec3 shRadiance(vec3 n)" in shgen.emit(values, lang="glsl")
    from shgen.lights import Light

    assert shgen.Light is Light


# 8. Images as their files say.


def _write(path: Path, pixels: np.ndarray, **attributes: object) -> Path:
    import OpenImageIO as oiio

    pixels = np.ascontiguousarray(pixels)
    kind = oiio.UINT8 if pixels.dtype == np.uint8 else oiio.FLOAT
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], kind)
    channels = attributes.pop("channels", None)
    if channels:
        spec.channelnames = channels
    for name, value in attributes.items():
        if isinstance(value, tuple):
            spec.attribute(name, oiio.TypeDesc(f"float[{len(value)}]"), value)
        else:
            spec.attribute(name, value)
    output = oiio.ImageOutput.create(str(path))
    assert output.open(str(path), spec) and output.write_image(pixels)
    output.close()
    return path


def _sky(height: int = 64, width: int = 128) -> np.ndarray:
    """Bright at the top, with a brighter patch left of centre: not symmetric in any axis."""
    pixels = np.full((height, width, 3), 40, np.uint8)
    pixels[: height // 2] = 200
    pixels[height // 4 : height // 2, width // 8 : width // 4] = 255
    return pixels


def _coefficients(path: Path, *options: object) -> np.ndarray:
    result = run_cli("bake", path, "--order", 2, *options, "-o", path.with_suffix(".json"))
    assert result.code == 0, result.stderr
    return np.array(json.loads(path.with_suffix(".json").read_text())["coefficients"])


@pytest.mark.parametrize("suffix", [".jpg", ".png"])
@pytest.mark.parametrize("orientation, stored", [(3, lambda a: a[::-1, ::-1]), (6, lambda a: np.rot90(a, 1))])
def test_an_image_is_read_as_its_exif_orientation_shows_it(tmp_path, suffix: str, orientation: int, stored) -> None:
    # JPEG at quality 100 without chroma subsampling on 8-aligned blocks: a turned block decodes
    # to the turned pixels up to rounding, so the maps agree to a few codes.
    quality = {"Compression": "jpeg:100", "jpeg:subsampling": "4:4:4"} if suffix == ".jpg" else {}
    upright = _coefficients(_write(tmp_path / f"upright{suffix}", _sky(), **quality))
    turned = _coefficients(_write(tmp_path / f"turned{suffix}", stored(_sky()), Orientation=orientation, **quality))
    assert upright[1, 0] > 0.1  # bright above: +Y
    assert np.abs(turned - upright).max() < (1e-3 if suffix == ".jpg" else 1e-12)


def _radiance(path: Path, line: str, scanlines: np.ndarray) -> Path:
    """A flat (unencoded) Radiance file of these scanlines, each pixel 1.0 x its mantissa / 128."""
    header = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" + line.encode() + b"\n"
    mantissa = np.clip(scanlines, 1, 255).astype(np.uint8)
    exponent = np.full((*scanlines.shape[:2], 1), 129, np.uint8)
    path.write_bytes(header + np.concatenate([mantissa, exponent], axis=2).tobytes())
    return path


@pytest.mark.parametrize(
    "line, stored",
    [
        ("+Y 16 +X 32", lambda a: a[::-1]),  # scanlines bottom to top
        ("-Y 16 -X 32", lambda a: a[:, ::-1]),
        ("+X 32 -Y 16", lambda a: a.swapaxes(0, 1)),  # each scanline a column, left to right
        ("+X 32 +Y 16", lambda a: a.swapaxes(0, 1)[:, ::-1]),  # columns, each from the bottom up
        ("-X 32 -Y 16", lambda a: a[:, ::-1].swapaxes(0, 1)),  # columns from the right, top down
    ],
)
def test_a_radiance_file_is_read_as_its_resolution_line_says(tmp_path, line: str, stored) -> None:
    # Radiance's resolution line (resolu.h): the first axis is the scanline order, its sign the
    # direction; -Y H +X W is rows top to bottom, each left to right.
    sky = _sky(16, 32)
    standard = _coefficients(_radiance(tmp_path / "standard.hdr", "-Y 16 +X 32", sky))
    other = _coefficients(_radiance(tmp_path / "other.hdr", line, stored(sky)))
    assert standard[1, 0] > 0.1
    assert np.abs(other - standard).max() < 1e-12


def test_aces_primaries_are_converted_to_rec709(tmp_path) -> None:
    # AP0 to linear Rec. 709 (D60 to D65, Bradford), as ACES and OpenColorIO publish it.
    published = np.array(
        [
            [2.52168619, -1.13413099, -0.38755520],
            [-0.27647991, 1.37271909, -0.09623917],
            [-0.01537806, -0.15297534, 1.16835340],
        ]
    )
    ap0 = (0.7347, 0.2653, 0.0, 1.0, 0.0001, -0.0770, 0.32168, 0.33767)
    colour = np.array([0.5, 0.3, 0.2])
    path = _write(tmp_path / "aces.exr", np.tile(colour.astype(np.float32), (16, 32, 1)), chromaticities=ap0)
    mean = _coefficients(path)[0] / np.sqrt(4.0 * np.pi)  # L00 of a uniform map is c sqrt(4 pi)
    assert np.abs(mean - published @ colour).max() < 2e-6


def test_luminance_and_chroma_channels_are_taken_back_to_rgb(tmp_path) -> None:
    colour = np.array([0.8, 0.5, 0.2])
    y = 0.2126 * colour[0] + 0.7152 * colour[1] + 0.0722 * colour[2]  # Rec. 709's luminance
    planes = np.array([y, (colour[0] - y) / y, (colour[2] - y) / y], np.float32)
    path = _write(tmp_path / "yc.exr", np.tile(planes, (16, 32, 1)), channels=("Y", "RY", "BY"))
    mean = _coefficients(path)[0] / np.sqrt(4.0 * np.pi)
    assert np.abs(mean - colour).max() < 2e-4  # OpenEXR's weights from the primaries: 0.212639...


def test_a_banner_cannot_ask_for_help_and_pass(tmp_path) -> None:
    """--help (or an abbreviation of it) in a banner's regenerate line would print emit's usage
    and exit 0, validating nothing."""
    for words in ("--help", "--he", "-h"):
        snippet = tmp_path / f"h{len(words)}.metal"
        snippet.write_text(f'// Regenerate: shgen emit x {words}\nsystem("rm -rf /");\n')
        result = run_cli("validate", snippet)
        assert result.code == 2 and result.stdout == "", (words, result.stdout)
        with pytest.raises(shgen.ShgenError):
            shgen.validate(snippet)


@pytest.mark.parametrize(
    "vectors",
    [lambda v: v[:1], lambda v: v + v, lambda v: [], lambda v: [{**v[0], "value": [1e308] * 4}, *v[1:]]],
    ids=["short", "long", "empty", "huge"],
)
@pytest.mark.parametrize("lang", ["glsl", "hlsl"])
def test_a_constants_file_of_the_wrong_shape_is_one_line(tmp_path, lang: str, vectors) -> None:
    source = write_exr(tmp_path / "m.exr", (1.0 + np.random.default_rng(2).random((16, 32, 3))).astype(np.float32))
    snippet, constants = tmp_path / f"p.{lang}", tmp_path / "c.json"
    options = ("--lang", lang, "--form", "packed", "--constants", constants, "-o", snippet)
    assert run_cli("emit", source, *options).code == 0
    document = json.loads(constants.read_text())
    document["vectors"] = vectors(document["vectors"])
    constants.write_text(json.dumps(document))
    refused(run_cli("validate", snippet), "uniform array is")


@pytest.mark.parametrize("replacement", ["#", "\u0661.\u0665", "1.5\u200b"])
def test_only_ascii_float_literals_may_stand_where_a_constant_did(tmp_path, replacement: str) -> None:
    source = write_exr(tmp_path / "m.exr", (1.0 + np.random.default_rng(2).random((16, 32, 3))).astype(np.float32))
    snippet = tmp_path / "m.metal"
    assert run_cli("emit", source, "--lang", "metal", "-o", snippet).code == 0
    text = snippet.read_text()
    literal = text.split("\n{\n", 1)[1].split("(", 1)[1].split(",", 1)[0]
    snippet.write_text(text.replace(literal, replacement, 1))
    result = run_cli("validate", snippet)
    assert result.code == 1 and "not compiled" in result.stdout and "failed in the sandbox" not in result.stdout


def test_complex_coefficients_are_refused() -> None:
    with pytest.raises(shgen.ShgenError, match="real numbers"):
        shgen.Coefficients.from_array(np.ones((9, 3), complex))
