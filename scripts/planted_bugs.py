"""Plant each known bug in a fresh copy of the checkout and run the tests that must catch it.

    .venv/bin/python scripts/planted_bugs.py [NAME ...]

Each bug is one text replacement in one file; a bug counts as caught when the named tests fail
with it planted (and they pass without it: run the suite for that). Prints one line per bug
and exits 1 if any survives. The list is the one issue 9 measured the suite against."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Bug:
    name: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]


BUGS = (
    Bug(
        "mirrored equirect azimuth (u = 0.75 looks at -Z)",
        "shgen/sphere.py",
        "return 2.0 * np.pi * ((np.arange(width) + 0.5) / width - 0.5)",
        "return -2.0 * np.pi * ((np.arange(width) + 0.5) / width - 0.5)",
        ("tests/test_orientation.py", "tests/test_matrix.py"),
    ),
    Bug(
        "Condon-Shortley phase in the basis",
        "shgen/basis.py",
        "            scaled = q[l, m] * SQRT2  # type: ignore[operator]",
        "            scaled = q[l, m] * (SQRT2 * (-1) ** m)  # type: ignore[operator]",
        ("tests/test_orientation.py", "tests/test_matrix.py"),
    ),
    Bug(
        "wrong sign of the Lambert factor A_2",
        "shgen/kernels.py",
        "    sign = -1.0 if (l // 2 - 1) % 2 else 1.0",
        "    sign = 1.0 if (l // 2 - 1) % 2 else -1.0",
        ("tests/test_orientation.py", "tests/test_matrix.py"),
    ),
    Bug(
        "+Z and -Z swapped in the horizontal cross",
        "shgen/layouts.py",
        "HCROSS_CELLS = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (1, 3))",
        "HCROSS_CELLS = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 3), (1, 1))",
        ("tests/test_orientation.py::test_cube_disc",),
    ),
    Bug(
        "HLSL --normalize with the select operands swapped",
        "shgen/printers/hlsl.py",
        'select = "{condition} ? {value} : {fallback}"',
        'select = "{condition} ? {fallback} : {value}"',
        ("tests/test_matrix.py",),
    ),
    Bug(
        "sRGB exponent 2.2 instead of 2.4",
        "shgen/images.py",
        "high = ((values + 0.055) / 1.055) ** 2.4",
        "high = ((values + 0.055) / 1.055) ** 2.2",
        ("tests/test_published_values.py",),
    ),
    Bug(
        "--nonfinite clamp maps +Inf to 0",
        "shgen/images.py",
        'fixed[np.isposinf(pixels)] = 0.0 if self.nonfinite == "zero" else (self.ceiling or 0.0)',
        "fixed[np.isposinf(pixels)] = 0.0",
        ("tests/test_published_values.py",),
    ),
    Bug(
        "Lanczos window replaced by sinc squared",
        "shgen/windows.py",
        "        return np.where(inside, sinc, 0.0)",
        "        return np.where(inside, sinc**2, 0.0)",
        ("tests/test_published_values.py", "tests/test_matrix.py"),
    ),
    Bug(
        "the templates' package data emptied",
        "pyproject.toml",
        '"shgen.templates" = ["*.j2", "*.js"]\n"shgen.templates.harness" = ["*.j2", "*.js", "metal_stdlib"]',
        '"shgen.templates" = []\n"shgen.templates.harness" = []',
        ("tests/test_wheel.py",),
    ),
    Bug(
        "an extra multiply in the order-3 folded form (cost 27 instead of 24)",
        "shgen/forms/colour.py",
        "    if prepared.colour is None:\n        return result",
        "    if prepared.colour is None:\n        return Mul(result, Const((1.0,)))",
        ("tests/test_variants.py::test_exact_costs",),
    ),
)


def _copy(destination: Path) -> None:
    listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    for name in listed.decode().split("\0"):
        if name and (ROOT / name).is_file():
            target = destination / name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, target)


def plant(bug: Bug) -> tuple[bool, str]:
    """Whether the tests catch the bug, and the first test that failed."""
    with tempfile.TemporaryDirectory(prefix="shgen-planted-") as temporary:
        copy = Path(temporary)
        _copy(copy)
        path = copy / bug.path
        text = path.read_text()
        if text.count(bug.old) != 1:
            raise SystemExit(f"{bug.name}: the text to replace is not in {bug.path} exactly once")
        path.write_text(text.replace(bug.old, bug.new))
        environment = dict(os.environ, PYTHONPATH=str(copy))  # the copy's shgen, not the checkout's
        command = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *bug.tests]
        completed = subprocess.run(command, cwd=copy, env=environment, capture_output=True, text=True, check=False)
        failed = [line.split()[1] for line in completed.stdout.splitlines() if line.startswith(("FAILED", "ERROR"))]
        # Test failures, not a usage error (rc 2 or more).
        return completed.returncode == 1, failed[0] if failed else ""


def main(names: list[str]) -> int:
    chosen = [bug for bug in BUGS if not names or any(name in bug.name for name in names)]
    survivors = 0
    for bug in chosen:
        caught, first = plant(bug)
        survivors += not caught
        print(f"{'caught  ' if caught else 'SURVIVED'}  {bug.name}: {first or ' '.join(bug.tests)}", flush=True)
    return 1 if survivors else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
