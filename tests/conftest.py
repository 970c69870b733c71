"""Shared fixtures: the sample maps, in-process CLI runs, synthetic maps, golden files."""

from __future__ import annotations

import difflib
import io
import json
import shutil
import subprocess
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from shgen.cli import main

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
SAMPLE_MAPS = ("forest", "courtyard", "studio")
GOLDEN = Path(__file__).resolve().parent / "golden"
REQUIRED_PROGRAMS = {
    "glslangValidator": "glslang-tools",
    "spirv-cross": "spirv-cross",
    "spirv-opt": "spirv-tools",
    "g++": "g++",
    "bwrap": "bubblewrap",
}


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--update", action="store_true", help="rewrite the golden files in tests/golden")


# The test functions a --durations run measured over half a second (scripts/slow_tests.py
# writes the list): marked slow, so that `pytest -m "not slow"` is the quick subset.
SLOW = frozenset(
    line
    for line in (Path(__file__).parent / "slow.txt").read_text(encoding="utf-8").splitlines()
    if line and not line.startswith("#")
)


# The modules that take longest, by their wall time on two workers (set-ups, and tests that
# wait on a cluster or a browser, included), run first: scripts/test.sh turns off
# pytest-xdist's own reordering (by number of tests), so each worker takes the next whole file
# in this order and the last files to start are short ones.
LONGEST_FIRST = (
    "test_matrix.py",
    "test_fitted_forms.py",
    "test_variants.py",
    "test_security.py",
    "test_build.py",
    "test_lights_end_to_end.py",
    "test_pipeline_safety.py",
    "test_validation.py",
    "test_golden_outputs.py",
    "test_plot_picture.py",
    "test_projection.py",
    "test_extremes.py",
    "test_hostile.py",
    "test_wheel.py",
    "test_zh3.py",
    "test_max_error_worlds.py",
    "test_gltf_light.py",
    "test_orientation.py",
    "test_mobile.py",
    "test_preview.py",
    "test_properties.py",
    "test_webgpu_worker.py",
    "test_emit.py",
    "test_wgsl.py",
    "test_printed_grouping.py",
)


def _start_rank(item: pytest.Item) -> int:
    name = item.path.name
    return LONGEST_FIRST.index(name) if name in LONGEST_FIRST else len(LONGEST_FIRST)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if item.nodeid.split("[", 1)[0] in SLOW:
            item.add_marker(pytest.mark.slow)
    items.sort(key=_start_rank)  # stable: each file keeps its own order


def pytest_sessionstart(session: pytest.Session) -> None:
    # The checks are the point of the suite: a missing tool fails it loudly, never skips.
    missing = [
        f"{tool} (Debian package {package})" for tool, package in REQUIRED_PROGRAMS.items() if not shutil.which(tool)
    ]
    if missing:
        raise pytest.UsageError(
            "missing programs the tests need: " + ", ".join(missing) + "; run scripts/setup.sh as root"
        )
    from shgen.toolchain import mobile

    unusable = mobile.missing_reason()  # Mesa's Adreno and Mali compilers, which setup builds
    if unusable:
        raise pytest.UsageError(f"the tests count cost on mobile GPUs: {unusable}")
    # The software drivers' settings, as shgen makes them, from the user's own cache folder:
    # made at the first GL or WebGPU context otherwise, which may come inside a test that moved
    # XDG_CACHE_HOME, and would send Mesa's shader cache (for the rest of the worker and its
    # children) to that test's temporary folder.
    from shgen.toolchain.tools import quick_software_compiles

    quick_software_compiles()


@dataclass
class CliResult:
    code: int
    stdout: str
    stderr: str


def run_cli(*arguments: object) -> CliResult:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main([str(a) for a in arguments])
    return CliResult(code, out.getvalue(), err.getvalue())


def baked(output: Path, *arguments: object) -> np.ndarray:
    """`shgen bake ARGUMENTS -o OUTPUT`, which must succeed: the coefficients it wrote."""
    import json

    result = run_cli("bake", *arguments, "-o", output)
    assert result.code == 0, result.stderr
    return np.array(json.loads(Path(output).read_text())["coefficients"])


@pytest.fixture
def cli():
    return run_cli


@pytest.fixture
def golden(request: pytest.FixtureRequest):
    """Compare text with tests/golden/NAME; --update rewrites it. Drift shows as a diff."""
    update = request.config.getoption("--update")

    def check(name: str, text: str) -> None:
        path = GOLDEN / name
        if update:
            path.write_text(text, encoding="utf-8")
            return
        assert path.exists(), f"no golden file {path}; run pytest --update to create it"
        expected = path.read_text(encoding="utf-8")
        if text != expected:
            diff = "".join(
                difflib.unified_diff(expected.splitlines(True), text.splitlines(True), str(path), "generated")
            )
            pytest.fail(f"{name} drifted from its golden file (pytest --update refreshes it):\n{diff}")

    return check


LARGE = 1 << 20  # files above this are compared by identity, not by content


def snapshot(folder: Path) -> dict[str, object]:
    """Every path below folder and what it holds, to tell whether a command changed anything:
    a file's bytes, or for a large one (a sparse 80 MB file, say, which reading on every
    comparison made a test seconds slower) its inode, size and change times, one of which any
    write, truncation or replacement changes; a link (dangling or not) as a marker."""
    found: dict[str, object] = {}
    for path in sorted(folder.rglob("*")):
        if path.is_symlink() or not path.exists():
            found[str(path)] = b"<link>"
        elif path.is_file():
            status = path.stat()
            if status.st_size > LARGE:
                found[str(path)] = (status.st_ino, status.st_size, status.st_mtime_ns, status.st_ctime_ns)
            else:
                found[str(path)] = path.read_bytes()
    return found


def write_exr(path: Path, pixels: np.ndarray) -> Path:
    import OpenImageIO as oiio

    pixels = np.ascontiguousarray(pixels, dtype=np.float32)
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], oiio.FLOAT)
    output = oiio.ImageOutput.create(str(path))
    assert output is not None and output.open(str(path), spec)
    assert output.write_image(pixels)
    output.close()
    return path


def unit_vectors(count: int, seed: int = 0) -> np.ndarray:
    v = np.random.default_rng(seed).normal(size=(count, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def run_snippet(
    lang: str, snippet: str, name: str, normals: np.ndarray, constants: np.ndarray | None = None
) -> np.ndarray:
    """Compile and run a snippet with the language's own runner (glslang + GL, g++ for Metal)."""
    from shgen.languages import LANGUAGES

    return LANGUAGES[lang].run(snippet, name, normals, constants)


def world_languages() -> list[str]:
    """The languages whose functions take normals in shgen's own frame (unity-hlsl takes
    Unity's, and is run at Unity's directions in tests/test_profile_unity.py)."""
    from shgen.languages import LANGUAGES

    return [name for name, language in LANGUAGES.items() if language.profile is None]


ENGINES = Path(__file__).resolve().parent / "engines"  # the engines' own code, from package-lock.json


def run_engine(script: str, payload: dict) -> dict:
    """Run one of tests/engines' Node scripts on a JSON payload (stdin); its JSON answer."""
    completed = subprocess.run(
        ["node", str(ENGINES / script)],
        input=json.dumps(payload).encode(),
        capture_output=True,
        check=False,
        cwd=ENGINES,
    )
    assert completed.returncode == 0, completed.stderr.decode()
    return json.loads(completed.stdout)
