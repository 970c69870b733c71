"""C++17 programs built with g++ and run on the CPU: how Metal snippets execute here. Both the
compiler and the program run in the sandbox (toolchain.sandbox): the source is a snippet, and a
snippet may come from anyone."""

from __future__ import annotations

import tempfile
from pathlib import Path

from shgen.toolchain.sandbox import COMPILE, INCLUDE, INSIDE, PROGRAM, run_sandboxed
from shgen.toolchain.tools import require


def build_and_run(source: str, include: Path, stdin: bytes) -> bytes:
    compiler = require("g++")
    with tempfile.TemporaryDirectory(prefix="shgen-") as temporary:
        workdir = Path(temporary)
        (workdir / "harness.cpp").write_text(source, encoding="utf-8")
        # -ffp-contract=off: no fused multiply-adds, each operation rounds as the snippet reads.
        # -O0: a program that runs once over a few hundred normals; optimising it took longer
        # than the run (a batch of 48 functions: 1.9 s to build at -O1, 0.9 s at -O0). On x86-64
        # every float operation is an SSE one that rounds to its type at either level.
        flags = ["-std=c++17", "-O0", "-ffp-contract=off", "-Wall", "-Werror"]
        program, harness = f"{INSIDE}/harness", f"{INSIDE}/harness.cpp"
        run_sandboxed(
            [compiler, *flags, "-I", INCLUDE, "-o", program, harness], workdir, COMPILE, processes=True, include=include
        )
        return run_sandboxed([program], workdir, PROGRAM, stdin=stdin)
