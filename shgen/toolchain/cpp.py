"""C++17 programs built with g++ and run on the CPU: how Metal snippets execute here."""

from __future__ import annotations

import tempfile
from pathlib import Path

from shgen.toolchain.tools import run_tool


def build_and_run(source: str, include: Path, stdin: bytes) -> bytes:
    with tempfile.TemporaryDirectory(prefix="shgen-") as temporary:
        workdir = Path(temporary)
        program = workdir / "harness.cpp"
        program.write_text(source, encoding="utf-8")
        binary = workdir / "harness"
        # -ffp-contract=off: no fused multiply-adds, each operation rounds as the snippet reads.
        flags = ["-std=c++17", "-O1", "-ffp-contract=off", "-Wall", "-Werror"]
        run_tool(["g++", *flags, "-I", str(include), "-o", str(binary), str(program)])
        return run_tool([str(binary)], stdin=stdin)
