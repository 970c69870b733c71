"""One runner per language: compile the snippet with the real front end, then execute it.

- GLSL / GLSL ES: glslangValidator (after #version 330 / 300 es), then moderngl.
- HLSL: glslangValidator's HLSL front end to SPIR-V, spirv-cross to GLSL 330, then moderngl.
- Metal: g++ -std=c++17 against the project's metal_stdlib stand-in, run on the CPU.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from shgen.expr import Function
from shgen.printers.glsl import GLSLPrinter
from shgen.rendering import render, template_root
from shgen.validation import gl
from shgen.validation.tools import run_tool


def harness_source(language: str, snippet: str, name: str, version: str) -> str:
    template = {"hlsl": "validation/hlsl_harness.j2", "metal": "validation/metal_harness.j2"}.get(
        language, "validation/glsl_harness.j2"
    )
    return render(template, snippet=snippet, name=name, version=version)


def plain_glsl_harness(function: Function, name: str = "shgen_function") -> str:
    """A function printed as banner-less desktop GLSL inside the fragment harness (#version 330):
    what cost counting and GPU timing compile."""
    printed = GLSLPrinter(name).print_function(function)
    snippet = render("glsl/snippet.j2", banner=[], guard=f"SHGEN_{name.upper()}", name=name, function=printed)
    return harness_source("glsl", snippet, name, "330")


def glslang_compile(source: str, suffix: str, workdir: Path, front_end: list[str]) -> Path | None:
    """Compile with glslangValidator; the SPIR-V path when the front end asks for SPIR-V
    (-G, -V), else None (a plain compile and link check). Raises ToolFailure on errors."""
    path = workdir / f"harness{suffix}"
    path.write_text(source, encoding="utf-8")
    wants_spirv = any(flag in front_end for flag in ("-G", "-V"))
    output = workdir / "harness.spv"
    spirv_flags = ["--auto-map-locations", "--auto-map-bindings", "-o", str(output)] if wants_spirv else []
    run_tool(["glslangValidator", *front_end, *spirv_flags, "-S", "frag", str(path)])
    return output if wants_spirv else None


def run_glsl(snippet: str, name: str, normals: np.ndarray, constants: np.ndarray | None, *, es: bool) -> np.ndarray:
    with tempfile.TemporaryDirectory(prefix="shgen-") as temporary:
        # GLSL ES 3.00 has no SPIR-V target: glslang checks it as ES 3.00 without one.
        version, front_end = ("300 es", []) if es else ("330", ["-G"])
        glslang_compile(harness_source("glsl", snippet, name, version), ".frag", Path(temporary), front_end)
    # llvmpipe runs desktop GL: an ES snippet runs after #version 330, where precision
    # qualifiers are accepted and have no effect (float32 throughout).
    return gl.run_fragment_shader(harness_source("glsl", snippet, name, "330"), normals, constants)


def run_hlsl(snippet: str, name: str, normals: np.ndarray, constants: np.ndarray | None) -> np.ndarray:
    with tempfile.TemporaryDirectory(prefix="shgen-") as temporary:
        workdir = Path(temporary)
        harness = harness_source("hlsl", snippet, name, "")
        spirv = glslang_compile(harness, ".hlsl", workdir, ["-D", "-V", "-e", "main"])
        assert spirv is not None
        glsl = run_tool(["spirv-cross", str(spirv), "--version", "330", "--no-es"]).decode()
    return gl.run_fragment_shader(glsl, normals, constants)


def run_metal(snippet: str, name: str, normals: np.ndarray) -> np.ndarray:
    standin = template_root() / "validation"
    with tempfile.TemporaryDirectory(prefix="shgen-") as temporary:
        workdir = Path(temporary)
        source = workdir / "harness.cpp"
        source.write_text(harness_source("metal", snippet, name, ""), encoding="utf-8")
        binary = workdir / "harness"
        # -ffp-contract=off: no fused multiply-adds, each operation rounds as the snippet reads.
        run_tool(
            [
                "g++",
                "-std=c++17",
                "-O1",
                "-ffp-contract=off",
                "-Wall",
                "-Werror",
                "-I",
                str(standin),
                "-o",
                str(binary),
                str(source),
            ]
        )
        output = run_tool([str(binary)], stdin=np.ascontiguousarray(normals, dtype=np.float32).tobytes())
    return np.frombuffer(output, dtype=np.float32).reshape(-1, 3).astype(np.float64)


def run_snippet(
    language: str, snippet: str, name: str, normals: np.ndarray, constants: np.ndarray | None = None
) -> np.ndarray:
    """Compile and run; `constants` feed a packed snippet's run-time vec4s (Metal's snippet
    carries its defaults, so Metal runs on those)."""
    if language in ("glsl", "glsl-es"):
        return run_glsl(snippet, name, normals, constants, es=language == "glsl-es")
    if language == "hlsl":
        return run_hlsl(snippet, name, normals, constants)
    return run_metal(snippet, name, normals)


def evaluates_in_half(language: str, precision: str) -> bool:
    """llvmpipe computes everything in float32; the Metal stand-in's half is IEEE binary16."""
    return language == "metal" and precision == "medium"


def backend_name(language: str) -> str:
    if language == "metal":
        return "g++ C++17, CPU"
    return gl.renderer()
