"""One runner per way of executing a snippet: compile it with the real front end, then run it.

Each takes the harness source for a `#version` line (the language's own template around one
snippet, or a batch of them), the normals and each function's packed run-time constants, and
returns RGB per normal for each function: a batch compiles once and runs once.

- GLSL / GLSL ES: glslangValidator (after #version 330 / 300 es), then moderngl.
- HLSL: glslangValidator's HLSL front end to SPIR-V, spirv-cross to GLSL 330, then moderngl.
- Metal: g++ -std=c++17 against the project's metal_stdlib stand-in, run on the CPU.
- WGSL: naga inside wgpu-py, then a compute shader on lavapipe (Vulkan).
- GLSL ES in a browser (validate --browser): glslangValidator as ES 3.00, then WebGL2 in
  headless Chromium, the harness verbatim after #version 300 es.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from shgen.toolchain import browser, cpp, gl, spirv, webgpu

Harness = Callable[[str], str]  # the harness source, given the #version it starts with
Runner = Callable[[Harness, np.ndarray, list[gl.Upload]], list[np.ndarray]]


def run_glsl(harness: Harness, normals: np.ndarray, uploads: list[gl.Upload]) -> list[np.ndarray]:
    spirv.check_with_glslang(harness("330"), ".frag", ["-G"])
    return gl.run_fragment_shader(harness("330"), normals, uploads)


def run_glsl_es(harness: Harness, normals: np.ndarray, uploads: list[gl.Upload]) -> list[np.ndarray]:
    # GLSL ES 3.00 has no SPIR-V target: glslang checks it as ES 3.00 without one. llvmpipe
    # runs desktop GL, so the snippet then runs after #version 330, where precision qualifiers
    # are accepted and have no effect (float32 throughout).
    spirv.check_with_glslang(harness("300 es"), ".frag", [])
    return gl.run_fragment_shader(harness("330"), normals, uploads)


def run_glsl_es_in_browser(harness: Harness, normals: np.ndarray, uploads: list[gl.Upload]) -> list[np.ndarray]:
    spirv.check_with_glslang(harness("300 es"), ".frag", [])
    return browser.run_fragment_shader(harness("300 es"), normals, uploads)


def run_hlsl(harness: Harness, normals: np.ndarray, uploads: list[gl.Upload]) -> list[np.ndarray]:
    return gl.run_fragment_shader(spirv.hlsl_to_glsl(harness("")), normals, uploads)


def run_wgsl(harness: Harness, normals: np.ndarray, uploads: list[gl.Upload]) -> list[np.ndarray]:
    return webgpu.run_compute(harness(""), normals, uploads)


def run_metal(standin: Path, harness: Harness, normals: np.ndarray, uploads: list[gl.Upload]) -> list[np.ndarray]:
    """Metal as C++ against the stand-in header in `standin` (a language binds it with
    functools.partial); the snippet carries its packed defaults, so the constants are not passed."""
    stdin = np.ascontiguousarray(normals, dtype=np.float32).tobytes()
    output = cpp.build_and_run(harness(""), standin, stdin)
    values = np.frombuffer(output, dtype=np.float32).reshape(max(len(uploads), 1), -1, 3)
    return [block.astype(np.float64) for block in values]
