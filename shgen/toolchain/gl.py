"""Running GLSL 330 fragment shaders over a grid of normals in moderngl (headless EGL)."""

from __future__ import annotations

import glob
import os
from functools import lru_cache

import numpy as np

from shgen.errors import ShgenError
from shgen.toolchain.tools import ToolFailure, quick_software_compiles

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
    quick_software_compiles()
    try:
        return moderngl.create_standalone_context(require=330, backend="egl")
    except Exception as error:  # moderngl raises plain Exceptions for context failures
        raise ShgenError(
            "cannot create a headless OpenGL 3.3 context through EGL (install libegl1 libegl-mesa0"
            f" libgl1-mesa-dri): {' '.join(str(error).split())}"
        ) from None


def renderer() -> str:
    return str(context().info["GL_RENDERER"])


# The packed form's run-time constants of one function: (function name, vec4 values or None).
Upload = tuple[str, np.ndarray | None]


def grid_rows(count: int, width: int = GRID_WIDTH) -> int:
    """Rows of the normals texture for `count` normals; a batch gives each function this many."""
    return -(-count // width)


def normal_texels(normals: np.ndarray, width: int = GRID_WIDTH) -> np.ndarray:
    """The normals as RGBA float32 texels, `width` to a row, the last row padded with zeros."""
    texels = np.zeros((width * grid_rows(len(normals), width), 4), dtype=np.float32)
    texels[: len(normals), :3] = normals
    return texels


def function_blocks(pixels: np.ndarray, functions: int, count: int) -> list[np.ndarray]:
    """RGBA float results, one block per function of a batch, as RGB per normal (float64)."""
    blocks = np.asarray(pixels, dtype=np.float32).reshape(functions, -1, 4)
    return [block[:count, :3].astype(np.float64) for block in blocks]


class FragmentPass:
    """One full-screen draw: a fragment per normal, the normals in a float texture, the result
    in a float32 framebuffer. A batch of functions draws one block of rows per function, each
    over the same normals. Every GL object is released on exit."""

    def __init__(self, source: str, normals: np.ndarray, width: int, uploads: list[Upload]) -> None:
        self.ctx = context()
        self.count = len(normals)
        self.functions = max(len(uploads), 1)
        self.rows = grid_rows(self.count, width)
        self.size = (width, self.rows * self.functions)
        texels = normal_texels(normals, width)
        try:
            self.program = self.ctx.program(vertex_shader=_VERTEX_SHADER, fragment_shader=source)
        except Exception as error:  # moderngl raises plain Exceptions with the driver's log
            raise ToolFailure(f"the GL driver rejected the shader: {' '.join(str(error).split())}") from None
        self.resources: list = [self.program]  # type: ignore[type-arg]
        self.texture = self._keep(self.ctx.texture((width, self.rows), 4, texels.tobytes(), dtype="f4"))
        target = self._keep(self.ctx.texture(self.size, 4, dtype="f4"))
        self.framebuffer = self._keep(self.ctx.framebuffer(color_attachments=[target]))
        corners = self._keep(self.ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype=np.float32).tobytes()))
        self.vertex_array = self._keep(self.ctx.vertex_array(self.program, [(corners, "2f", "corner")]))
        for binding, (name, constants) in enumerate(uploads):
            if constants is not None:
                data = np.ascontiguousarray(constants, dtype=np.float32).tobytes()
                self._upload(name, data, binding, lone=len(uploads) == 1)
        for name in self.program:  # the one sampler, whatever a cross-compiler renamed it to
            member = self.program[name]
            if type(member).__name__ == "Uniform" and member.gl_type == _GL_SAMPLER_2D:
                member.value = 0

    def _keep(self, resource):
        self.resources.append(resource)
        return resource

    def _upload(self, function: str, data: bytes, binding: int, lone: bool) -> None:
        """One function's packed vec4s: to its vec4-array uniform (NAME_packed), or to the
        uniform block a cross-compiler made of its HLSL cbuffer (NAME_constants; std140: a
        vec4 each). A lone function takes the one there is, whatever it was renamed to."""
        members = [(name, self.program[name]) for name in self.program]
        ours = [m for name, m in members if lone or _holds_constants_of(name, function)]
        blocks = [m for m in ours if type(m).__name__ == "UniformBlock"]
        arrays = [m for m in ours if type(m).__name__ == "Uniform" and m.gl_type == _GL_FLOAT_VEC4]
        if blocks:
            self._keep(self.ctx.buffer(data)).bind_to_uniform_block(binding)
            blocks[0].binding = binding
        elif arrays:
            arrays[0].write(data)

    def __enter__(self) -> FragmentPass:
        return self

    def __exit__(self, *_: object) -> None:
        for resource in reversed(self.resources):
            resource.release()

    def draw(self) -> None:
        self.texture.use(location=0)
        self.framebuffer.use()
        self.ctx.viewport = (0, 0, *self.size)
        self.vertex_array.render()

    def read(self) -> list[np.ndarray]:
        """RGB per normal, one array per function."""
        pixels = np.frombuffer(self.framebuffer.read(components=4, dtype="f4"), dtype=np.float32)
        return function_blocks(pixels, self.functions, self.count)


def _holds_constants_of(member: str, function: str) -> bool:
    """Whether a program member is the function's vec4 array or (cross-compiled) uniform block
    (moderngl names an array without its [0])."""
    return member == f"{function}_packed" or member.endswith(f"{function}_constants")


def run_fragment_shader(source: str, normals: np.ndarray, uploads: list[Upload]) -> list[np.ndarray]:
    """Run a harness fragment shader once per normal (per function of a batch) and read its RGB
    back from float32."""
    with FragmentPass(source, normals, GRID_WIDTH, uploads) as draw:
        draw.draw()
        return draw.read()


SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "swiftshader", "lavapipe")


def has_hardware_gpu() -> bool:
    """Whether GL runs on a GPU. Without a render node (/dev/dri/renderD*) or NVIDIA's device
    there is none, and asking EGL would load a software driver (60 MB, 0.2 s) to say so."""
    if not glob.glob("/dev/dri/renderD*") and not os.path.exists("/dev/nvidiactl"):
        return False
    return not any(name in renderer().lower() for name in SOFTWARE_RENDERERS)


def median_draw_time(source: str, normals: np.ndarray, constants: np.ndarray | None, repeats: int) -> float:
    """Nanoseconds of one draw over the normals (GL time queries), the median of `repeats`."""
    with FragmentPass(source, normals, 1024, [("", constants)]) as draw:
        draw.draw()  # warm-up: the first draw compiles and uploads
        times = []
        for _ in range(repeats):
            query = draw.ctx.query(time=True)
            with query:
                draw.draw()
            draw.ctx.finish()
            times.append(query.elapsed)
    return float(np.median(times))
