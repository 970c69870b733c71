"""WGSL through wgpu-py: naga compiles it, and a compute shader runs it on Mesa's software
Vulkan driver lavapipe (the Vulkan adapter is chosen explicitly; wgpu also offers llvmpipe
through OpenGL, which has no shader-f16).

The harness reads the normals from a storage buffer and writes one vec4 per normal per
function; each function's packed constants are a uniform buffer of its own.

The device lives in a worker process of its own (shgen.toolchain.webgpu_worker): a Vulkan
device on lavapipe in the same process as the GL context on llvmpipe makes later GL programs
fail to link, so the two drivers never share a process."""

from __future__ import annotations

import functools
import os
import pickle
import re
import struct
import subprocess
import sys
from typing import Any, BinaryIO

import numpy as np

from shgen.errors import ShgenError
from shgen.toolchain import gl
from shgen.toolchain.tools import ToolFailure, close_at_exit, quick_software_compiles

INSTALL = "pip install wgpu (and apt-get install mesa-vulkan-drivers for lavapipe)"
WORKGROUP = 64


@functools.cache
def _adapter() -> Any:
    os.environ.setdefault("XDG_RUNTIME_DIR", "/tmp")  # Mesa's Vulkan WSI asks for one
    quick_software_compiles()
    try:
        import wgpu
    except ImportError as error:
        raise ShgenError(f"wgpu is not installed ({INSTALL}): {error}") from None
    adapters = [a for a in wgpu.gpu.enumerate_adapters_sync() if a.info.get("backend_type") == "Vulkan"]
    if not adapters:
        raise ShgenError(f"no Vulkan adapter for WebGPU ({INSTALL})")
    return adapters[0]


WITHOUT_F16 = "SHGEN_WEBGPU_WITHOUT_F16"  # set to 1: behave as on an adapter without shader-f16


def describe_adapter() -> tuple[str, bool]:
    """In the worker: the adapter in words, and whether medium precision runs in f16 on it."""
    adapter = _adapter()
    info = adapter.info
    name = f"{info.get('device', 'unknown')}, Vulkan ({info.get('description', '')})"
    if "shader-f16" not in adapter.features or os.environ.get(WITHOUT_F16) == "1":
        return f"{name}; no shader-f16: medium runs at f32, half measured by emulation", False
    return name, True


def as_f32(module_text: str) -> str:
    """A module for an adapter without shader-f16: f16 types and h literals become f32."""
    lines = [line for line in module_text.splitlines() if line.strip() != "enable f16;"]
    text = "\n".join(lines) + "\n"
    text = text.replace("<f16>", "<f32>")
    text = re.sub(r"\bf16\b", "f32", text)
    return re.sub(r"(\d(?:\.\d*)?(?:[eE][+-]?\d+)?)h\b", r"\1", text)


@functools.cache
def _device(half: bool) -> Any:
    return _adapter().request_device_sync(required_features=["shader-f16"] if half else [])


def arranged(source: str) -> str:
    """A batch of snippets as one module: every `enable` directive first, once."""
    lines = source.splitlines()
    enables = list(dict.fromkeys(line.strip() for line in lines if line.strip().startswith("enable ")))
    rest = [line for line in lines if not line.strip().startswith("enable ")]
    return "\n".join([*enables, *rest]) + "\n"


@functools.cache
def _described() -> tuple[str, bool]:
    """The worker's adapter, asked once."""
    name, half = _worker().ask(("describe",))
    return str(name), bool(half)


def adapter_name() -> str:
    return _described()[0]


def has_half() -> bool:
    return _described()[1]


def run_compute(source: str, normals: np.ndarray, uploads: list[tuple[str, np.ndarray | None]]) -> list[np.ndarray]:
    """Compile and run the harness once per normal, in the worker; RGB per normal per function."""
    return list(_worker().ask(("run", source, np.asarray(normals, dtype=np.float32), uploads)))


class _Worker:
    """The worker process, started on first use and kept for the rest of this one."""

    def __init__(self) -> None:
        self.process = subprocess.Popen(
            [sys.executable, "-m", "shgen.toolchain.webgpu_worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
        )
        close_at_exit(self.close)

    def ask(self, request: tuple[object, ...]) -> Any:
        assert self.process.stdin is not None and self.process.stdout is not None
        try:
            send(self.process.stdin, request)
            status, value = receive(self.process.stdout)
        except (BrokenPipeError, EOFError, ConnectionError):
            raise ShgenError(f"the WebGPU worker stopped (exit status {self.process.poll()})") from None
        if status == "error":
            raise ShgenError(str(value))
        if status == "failure":
            raise ToolFailure(str(value))
        return value

    def close(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


@functools.cache
def _worker() -> _Worker:
    return _Worker()


def send(stream: BinaryIO, message: object) -> None:
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(struct.pack("<Q", len(data)) + data)
    stream.flush()


def receive(stream: BinaryIO) -> Any:
    header = stream.read(8)
    if len(header) < 8:
        raise EOFError
    (size,) = struct.unpack("<Q", header)
    return pickle.loads(stream.read(size))  # only ever our own worker and its parent


def run_here(source: str, normals: np.ndarray, uploads: list[tuple[str, np.ndarray | None]]) -> list[np.ndarray]:
    """In the worker: compile and run the harness on the device."""
    import wgpu

    module_text = arranged(source)
    half = "enable f16;" in module_text
    if half and not describe_adapter()[1]:
        module_text, half = as_f32(module_text), False  # the same expression, at f32
    constants = [(name, values) for name, values in uploads if values is not None]
    for binding, (name, _) in enumerate(constants):  # each function's uniforms get a binding of their own
        module_text = module_text.replace(
            f"@group(0) @binding(0) var<uniform> {name}_packed:",
            f"@group(0) @binding({binding}) var<uniform> {name}_packed:",
        )
    device = _device(half)
    try:
        module = device.create_shader_module(code=module_text)
        pipeline = device.create_compute_pipeline(
            layout="auto", compute={"module": module, "entry_point": "shgen_main"}
        )
    except wgpu.GPUError as error:
        raise ToolFailure(f"naga: {_first_lines(str(error))}") from None
    count, functions = len(normals), max(len(uploads), 1)
    usage = wgpu.BufferUsage

    def resource(data: np.ndarray, kind: int) -> dict[str, object]:
        return {
            "buffer": device.create_buffer_with_data(data=np.ascontiguousarray(data, np.float32).tobytes(), usage=kind)
        }

    inputs = resource(gl.normal_texels(normals, 1), usage.STORAGE)
    outputs = device.create_buffer(size=16 * count * functions, usage=usage.STORAGE | usage.COPY_SRC)
    encoder = device.create_command_encoder()
    compute = encoder.begin_compute_pass()
    compute.set_pipeline(pipeline)
    entries = [{"binding": 0, "resource": inputs}, {"binding": 1, "resource": {"buffer": outputs}}]
    compute.set_bind_group(1, device.create_bind_group(layout=pipeline.get_bind_group_layout(1), entries=entries))
    if constants:  # group 0: one uniform buffer per packed function
        entries = [
            {"binding": k, "resource": resource(values, usage.UNIFORM)} for k, (_, values) in enumerate(constants)
        ]
        compute.set_bind_group(0, device.create_bind_group(layout=pipeline.get_bind_group_layout(0), entries=entries))
    compute.dispatch_workgroups(-(-count // WORKGROUP))
    compute.end()
    device.queue.submit([encoder.finish()])
    return gl.function_blocks(np.frombuffer(device.queue.read_buffer(outputs), dtype=np.float32), functions, count)


def _first_lines(message: str) -> str:
    """naga's own error and where it is (line:column of the module), without wgpu's wrapping."""
    lines = [line.strip() for line in message.splitlines() if line.strip()]
    error = next((line for line in lines if " error: " in line or line.startswith("error")), lines[-1] if lines else "")
    error = re.sub(r"^Shader '[^']*' ", "", error)
    where = next((line.split("─", 1)[1].strip() for line in lines if line.startswith("┌─")), None)
    return f"{error} (at {where})" if where else error
