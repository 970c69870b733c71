"""The WebGPU worker (shgen.toolchain.webgpu_worker) spoken to directly: modules written here by
hand, run on lavapipe, against NumPy's float32 and float16 of the same arithmetic; and the
worker's text helpers on inputs whose answers are written out.

The worker is started as shgen starts it, a process of its own (tests/processes.module_process:
under mutmut it runs the mutated code, its main() included, and reports what it called)."""

from __future__ import annotations

import os
import re
from typing import Any

import numpy as np
import pytest
from processes import module_process

from shgen.toolchain import webgpu

WORKER = "shgen.toolchain.webgpu_worker"
COUNT = 100  # more than one workgroup of 64, not a multiple of it
NO_HALF = "; no shader-f16: medium runs at f32, half measured by emulation"

HARNESS = """
@group(1) @binding(0) var<storage, read> shgen_normals: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> shgen_colours: array<vec4<f32>>;

@compute @workgroup_size(64)
fn shgen_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let count = arrayLength(&shgen_normals);
    if (id.x >= count) {
        return;
    }
    let n = shgen_normals[id.x].xyz;
"""


def _module(snippets: str, names: list[str]) -> str:
    stores = "".join(
        f"    shgen_colours[{k}u * count + id.x] = vec4<f32>({name}(n), 1.0);\n" for k, name in enumerate(names)
    )
    return snippets + HARNESS + stores + "}\n"


def _normals() -> np.ndarray:
    rng = np.random.default_rng(22)
    normals = rng.normal(size=(COUNT, 3))
    return (normals / np.linalg.norm(normals, axis=1, keepdims=True)).astype(np.float32)


def _ask(worker: Any, request: tuple[object, ...]) -> tuple[str, Any]:
    webgpu.send(worker.stdin, request)
    return webgpu.receive(worker.stdout)


def _environment(without_half: bool) -> dict[str, str]:
    environment = dict(os.environ)
    environment.pop(webgpu.WITHOUT_F16, None)
    if without_half:
        environment[webgpu.WITHOUT_F16] = "1"
    return environment


NAME = r"llvmpipe \(LLVM [^)]*\), Vulkan \(Mesa [^)]*\)\)"

CONSTANT_SNIPPETS = """
@group(0) @binding(0) var<uniform> first_packed: array<vec4<f32>, 2>;
fn first(n: vec3<f32>) -> vec3<f32> {
    return first_packed[0].xyz + n * first_packed[1].x;
}
fn plain(n: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(n.z, n.y * 2.0, -n.x);
}
@group(0) @binding(0) var<uniform> second_packed: array<vec4<f32>, 2>;
fn second(n: vec3<f32>) -> vec3<f32> {
    return second_packed[0].xyz * n.y + vec3<f32>(second_packed[1].w);
}
"""


HALF_SNIPPETS = """
enable f16;
fn scaled(n: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(vec3<f16>(n) * 1.5h);
}
enable f16;
fn fifth(n: vec3<f32>) -> vec3<f32> {
    let h: f16 = f16(n.x);
    return vec3<f32>(vec3<f16>(h, f16(n.y), f16(n.z)) * 2e-1h);
}
"""

NO_CONSTANTS = [("scaled", None), ("fifth", None)]  # every function is listed, with or without


def _constant_runs(worker: Any) -> None:
    normals = _normals()
    first = np.array([[0.5, -1.25, 3.0, 0.0], [2.0, 0.0, 0.0, 0.0]], np.float32)
    second = np.array([[1.5, 0.25, -4.0, 0.0], [0.0, 0.0, 0.0, 0.75]], np.float32)
    uploads = [("first", first), ("plain", None), ("second", second)]
    module = _module(CONSTANT_SNIPPETS, ["first", "plain", "second"])
    status, blocks = _ask(worker, ("run", module, normals, uploads))
    assert status == "ok" and len(blocks) == 3
    expected = [
        first[0, :3] + normals * first[1, 0],
        np.stack([normals[:, 2], normals[:, 1] * 2, -normals[:, 0]], axis=1),
        second[0, :3] * normals[:, 1:2] + second[1, 3],
    ]
    for block, want in zip(blocks, expected, strict=True):
        assert block.dtype == np.float64 and block.shape == (COUNT, 3)
        np.testing.assert_allclose(block, want, rtol=2e-7, atol=2e-7)


def _half_runs(worker: Any, without_half: bool) -> None:
    normals = _normals()
    status, blocks = _ask(worker, ("run", _module(HALF_SNIPPETS, ["scaled", "fifth"]), normals, NO_CONSTANTS))
    assert status == "ok" and len(blocks) == 2
    if without_half:
        expected = [normals * np.float32(1.5), normals * np.float32(0.2)]
        tolerance = 2e-7
    else:
        halves = normals.astype(np.float16)
        expected = [(halves * np.float16(1.5)).astype(np.float32), (halves * np.float16(0.2)).astype(np.float32)]
        tolerance = 0.0
    for block, want in zip(blocks, expected, strict=True):
        np.testing.assert_allclose(block, want.astype(np.float64), rtol=tolerance, atol=tolerance)
    # the two precisions differ here, so the comparison above tells them apart
    assert np.abs(normals * np.float32(0.2) - (normals.astype(np.float16) * np.float16(0.2))).max() > 1e-5


def test_a_worker_on_an_adapter_with_shader_f16() -> None:
    # one worker for every request, as shgen keeps one: it goes on after naga refuses a module
    broken = "fn plain(n: vec3<f32>) -> vec3<f32> {\n    return n +;\n}\n"
    with module_process(WORKER, _environment(False)) as worker:
        status, (name, half) = _ask(worker, ("describe",))
        assert status == "ok" and half is True  # lavapipe offers shader-f16
        assert re.fullmatch(NAME, name), name
        _constant_runs(worker)
        _half_runs(worker, without_half=False)
        reply = _ask(worker, ("run", _module(broken, ["plain"]), _normals(), [("plain", None)]))
        assert reply == ("failure", 'naga: parsing error: expected expression, found ";" (at wgsl:2:15)')
        _constant_runs(worker)
    assert worker.returncode == 0  # end of input is a clean exit


def test_a_worker_told_the_adapter_has_no_shader_f16() -> None:
    with module_process(WORKER, _environment(True)) as worker:
        status, (name, half) = _ask(worker, ("describe",))
        assert status == "ok" and half is False
        assert name.endswith(NO_HALF) and re.fullmatch(NAME, name.removesuffix(NO_HALF)), name
        _half_runs(worker, without_half=True)
    assert worker.returncode == 0


def test_as_f32_turns_every_half_spelling_into_single() -> None:
    text = (
        "enable f16;\n  enable f16;  \nlet a: vec3<f16> = vec3<f16>(1.5h, 2e-1h, 3h);\n"
        "let b: f16 = f16(12.25h) * 1E+2h;\nlet f16x = 1;\n"
    )
    assert webgpu.as_f32(text) == (
        "let a: vec3<f32> = vec3<f32>(1.5, 2e-1, 3);\nlet b: f32 = f32(12.25) * 1E+2;\nlet f16x = 1;\n"
    )


def test_arranged_puts_each_enable_first_once() -> None:
    source = "fn a() {}\n  enable f16;\nfn b() {}\nenable f16;\nenable subgroups;\n"
    assert webgpu.arranged(source) == "enable f16;\nenable subgroups;\nfn a() {}\nfn b() {}\n"
    assert webgpu.arranged("fn a() {}") == "fn a() {}\n"


VALIDATION = (
    "Validation Error\n\nCaused by:\n  In wgpuDeviceCreateShaderModule\n\n"
    "Shader validation error: Function [0] 'f' is invalid\n  ┌─ :1:1\n  │\n"
    "2 │ │   return n + 1u;\n  │ │          ^^^^^^ naga::ir::Expression [3]\n\n"
    "      Expression [3] is invalid\n"
)


@pytest.mark.parametrize(
    ("message", "expected"),
    [
        (VALIDATION, "Shader validation error: Function [0] 'f' is invalid (at :1:1)"),
        (
            "Shader 'x' parsing error: expected expression\n  ┌─ wgsl:2:13\n",
            "parsing error: expected expression (at wgsl:2:13)",
        ),
        ("error: no place given\n", "error: no place given"),
        ("error: the first line says it\nthen a detail\n", "error: the first line says it"),
        ("Shader validation error: bad\n  \u250c\u2500wgsl:4:2\n", "Shader validation error: bad (at wgsl:4:2)"),
        ("x error: y\n  \u250c\u2500 shader\u25001.wgsl:3:4\n", "x error: y (at shader\u25001.wgsl:3:4)"),
        ("something went wrong\n\n  at the end  \n", "at the end"),
        ("", ""),
    ],
)
def test_first_lines_keeps_nagas_error_and_its_place(message: str, expected: str) -> None:
    assert webgpu._first_lines(message) == expected


def test_a_worker_with_no_vulkan_adapter_answers_the_reason_as_an_error() -> None:
    """No Vulkan driver to load (VK_ICD_FILENAMES names none): the worker answers ("error", the
    one line shgen prints) to every request and goes on reading requests."""
    environment = _environment(without_half=False)
    environment["VK_ICD_FILENAMES"] = "/nonexistent/icd.json"
    environment["VK_DRIVER_FILES"] = "/nonexistent/icd.json"
    with module_process(WORKER, environment) as worker:
        for _ in range(2):
            status, message = _ask(worker, ("describe",))
            assert status == "error"
            assert message.startswith("no Vulkan adapter for WebGPU") and webgpu.INSTALL in message
