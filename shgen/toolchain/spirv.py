"""glslang (GLSL, GLSL ES and HLSL front ends), spirv-opt, spirv-dis and spirv-cross."""

from __future__ import annotations

import tempfile
from pathlib import Path

from shgen.toolchain.tools import run_tool


def check_with_glslang(source: str, suffix: str, front_end: list[str]) -> None:
    """Compile and link a fragment shader, to SPIR-V when the front end asks for it (-G, -V),
    keeping no output; ToolFailure on errors."""
    with tempfile.TemporaryDirectory(prefix="shgen-") as temporary:
        if any(flag in front_end for flag in ("-G", "-V")):
            compile_to_spirv(source, suffix, front_end, Path(temporary))
            return
        path = Path(temporary) / f"shader{suffix}"
        path.write_text(source, encoding="utf-8")
        run_tool(["glslangValidator", *front_end, "-S", "frag", str(path)])


def compile_to_spirv(source: str, suffix: str, front_end: list[str], workdir: Path) -> Path:
    """A fragment shader compiled to SPIR-V by glslang (-G for GLSL, -D -V for HLSL)."""
    path = workdir / f"shader{suffix}"
    path.write_text(source, encoding="utf-8")
    output = workdir / "shader.spv"
    mapping = ["--auto-map-locations", "--auto-map-bindings"]
    run_tool(["glslangValidator", *front_end, *mapping, "-o", str(output), "-S", "frag", str(path)])
    return output


def optimised_disassembly(source: str) -> str:
    """Desktop GLSL compiled by glslang, optimised by spirv-opt -O, disassembled."""
    with tempfile.TemporaryDirectory(prefix="shgen-") as temporary:
        workdir = Path(temporary)
        spirv = compile_to_spirv(source, ".frag", ["-G"], workdir)
        optimised = workdir / "optimised.spv"
        run_tool(["spirv-opt", "-O", str(spirv), "-o", str(optimised)])
        return run_tool(["spirv-dis", str(optimised)]).decode()


def hlsl_to_glsl(source: str) -> str:
    """HLSL through glslang's HLSL front end to SPIR-V, then spirv-cross to GLSL 330."""
    with tempfile.TemporaryDirectory(prefix="shgen-") as temporary:
        spirv = compile_to_spirv(source, ".hlsl", ["-D", "-V", "-e", "main"], Path(temporary))
        return run_tool(["spirv-cross", str(spirv), "--version", "330", "--no-es"]).decode()
