"""The forked `python -m shgen` (tests/processes.py) is what a fresh interpreter is: the same exit
code, output and errors, and a run past its time is stopped."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import SAMPLES
from processes import run_shgen

COMMANDS = [
    ("bake", SAMPLES / "studio.exr", "-o", "c.json"),  # a warning on stderr, a file written
    ("emit", "missing.exr", "--lang", "glsl", "-o", "x.glsl"),  # a refusal
    ("emit", SAMPLES / "studio.exr", "--lang", "glsl", "--order", "21"),  # a rule, before any work
    ("--version",),
    (),  # no command: argparse's usage and exit code 2
]


@pytest.mark.parametrize("arguments", COMMANDS, ids=lambda a: " ".join(map(str, a[:1])) or "none")
def test_a_forked_run_is_a_fresh_interpreters_run(tmp_path, arguments) -> None:
    (tmp_path / "forked").mkdir()
    (tmp_path / "fresh").mkdir()
    forked = run_shgen(arguments, tmp_path / "forked")
    fresh = subprocess.run(
        [sys.executable, "-m", "shgen", *map(str, arguments)],
        cwd=tmp_path / "fresh",
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        check=False,
    )
    assert (forked.returncode, forked.stdout, forked.stderr) == (fresh.returncode, fresh.stdout, fresh.stderr)
    written = sorted(p.name for p in (tmp_path / "forked").iterdir())
    assert written == sorted(p.name for p in (tmp_path / "fresh").iterdir())
    for name in written:
        assert (tmp_path / "forked" / name).read_bytes() == (tmp_path / "fresh" / name).read_bytes()


def test_a_run_past_its_time_is_stopped(tmp_path) -> None:
    with pytest.raises(subprocess.TimeoutExpired):
        run_shgen(["tradeoff", SAMPLES / "studio.exr", "--orders", "1-9"], tmp_path, timeout=0.3)
    assert run_shgen(["--version"], tmp_path).returncode == 0  # the server goes on
