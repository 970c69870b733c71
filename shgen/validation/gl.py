"""Running GLSL 330 fragment shaders over a grid of normals in moderngl (headless EGL)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from shgen.errors import ShgenError
from shgen.validation.tools import ToolFailure

GRID_WIDTH = 64
_GL_SAMPLER_2D = 0x8B5E
_GL_FLOAT_VEC4 = 0x8B52

_VERTEX_SHADER = """#version 330
in vec2 corner;
void main() { gl_Position = vec4(corner, 0.0, 1.0); }
"""


@lru_cache(maxsize=1)
def context():
    try:
        import moderngl
    except ImportError as error:
        raise ShgenError(f"moderngl is not installed (pip install moderngl): {error}") from None
    try:
        return moderngl.create_standalone_context(require=330, backend="egl")
    except Exception as error:  # moderngl raises plain Exceptions for context failures
        raise ShgenError(
            "cannot create a headless OpenGL 3.3 context through EGL (install libegl1 libegl-mesa0"
            f" libgl1-mesa-dri): {' '.join(str(error).split())}"
        ) from None


def renderer() -> str:
    return str(context().info["GL_RENDERER"])


def run_fragment_shader(source: str, normals: np.ndarray, constants: np.ndarray | None = None) -> np.ndarray:
    """Draw one fragment per normal (read from a float texture), read RGB back from float32.

    `constants` are the packed form's vec4s: they go to the one vec4-array uniform, or to the
    one uniform block a cross-compiler made of an HLSL cbuffer (std140: a vec4 each)."""
    ctx = context()
    count = len(normals)
    rows = -(-count // GRID_WIDTH)
    texels = np.zeros((rows * GRID_WIDTH, 4), dtype=np.float32)
    texels[:count, :3] = normals
    try:
        program = ctx.program(vertex_shader=_VERTEX_SHADER, fragment_shader=source)
    except Exception as error:
        raise ToolFailure(f"the GL driver rejected the shader: {' '.join(str(error).split())}") from None
    texture = ctx.texture((GRID_WIDTH, rows), 4, texels.tobytes(), dtype="f4")
    target = ctx.texture((GRID_WIDTH, rows), 4, dtype="f4")
    framebuffer = ctx.framebuffer(color_attachments=[target])
    corners = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype=np.float32).tobytes())
    vertex_array = ctx.vertex_array(program, [(corners, "2f", "corner")])
    block_buffer = None
    try:
        if constants is not None:
            data = np.ascontiguousarray(constants, dtype=np.float32).tobytes()
            members = [program[name] for name in program]
            blocks = [m for m in members if type(m).__name__ == "UniformBlock"]
            arrays = [m for m in members if type(m).__name__ == "Uniform" and m.gl_type == _GL_FLOAT_VEC4]
            if blocks:
                block_buffer = ctx.buffer(data)
                block_buffer.bind_to_uniform_block(0)
                blocks[0].binding = 0
            elif arrays:
                arrays[0].write(data)
        for name in program:  # the one sampler, whatever a cross-compiler renamed it to
            member = program[name]
            if type(member).__name__ == "Uniform" and member.gl_type == _GL_SAMPLER_2D:
                member.value = 0
        texture.use(location=0)
        framebuffer.use()
        ctx.viewport = (0, 0, GRID_WIDTH, rows)
        vertex_array.render()
        pixels = np.frombuffer(framebuffer.read(components=4, dtype="f4"), dtype=np.float32)
    finally:
        for resource in (vertex_array, corners, framebuffer, target, texture, program, block_buffer):
            if resource is not None:
                resource.release()
    return pixels.reshape(-1, 4)[:count, :3].astype(np.float64)


SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "swiftshader", "lavapipe")


def has_hardware_gpu() -> bool:
    return not any(name in renderer().lower() for name in SOFTWARE_RENDERERS)


def time_per_normal(function, repeats: int = 20) -> float:
    """GPU nanoseconds per normal over a 1024 x 1024 grid, timed with GL time queries."""
    from shgen.printers.glsl import GLSLPrinter
    from shgen.rendering import render
    from shgen.validation.runners import harness_source

    name = "shgen_timed"
    printed = GLSLPrinter(name).print_function(function)
    snippet = render("glsl/snippet.j2", banner=[], guard="SHGEN_TIMED", name=name, function=printed)
    ctx = context()
    size = 1024
    rng = np.random.default_rng(0)
    normals = rng.normal(size=(size * size, 3)).astype(np.float32)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    texels = np.zeros((size * size, 4), dtype=np.float32)
    texels[:, :3] = normals
    program = ctx.program(vertex_shader=_VERTEX_SHADER, fragment_shader=harness_source("glsl", snippet, name, "330"))
    if function.uniforms and name + "_packed" in program:
        program[name + "_packed"].write(np.asarray(function.uniforms, dtype=np.float32).tobytes())
    texture = ctx.texture((size, size), 4, texels.tobytes(), dtype="f4")
    target = ctx.texture((size, size), 4, dtype="f4")
    framebuffer = ctx.framebuffer(color_attachments=[target])
    corners = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype=np.float32).tobytes())
    vertex_array = ctx.vertex_array(program, [(corners, "2f", "corner")])
    texture.use(location=0)
    framebuffer.use()
    ctx.viewport = (0, 0, size, size)
    times = []
    for _ in range(repeats):
        query = ctx.query(time=True)
        with query:
            vertex_array.render()
        ctx.finish()
        times.append(query.elapsed)
    for resource in (vertex_array, corners, framebuffer, target, texture, program):
        resource.release()
    return float(np.median(times)) / (size * size)
