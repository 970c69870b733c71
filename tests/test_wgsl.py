"""WGSL: the function's signature, f16 for medium precision, the banner's note on pasting,
naga's own words for invalid WGSL, and execution on lavapipe's Vulkan adapter, where f16 is
real binary16 (the medium snippet matches the float16 emulation, not float32)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, write_exr


@pytest.fixture(scope="module")
def sky(tmp_path_factory) -> tuple[Path, np.ndarray]:
    folder = tmp_path_factory.mktemp("wgsl")
    pixels = np.random.default_rng(31).uniform(0.2, 2.0, (32, 64, 3)).astype(np.float32)
    pixels[4:10, 20:30] += 25.0
    return write_exr(folder / "sky.exr", pixels), pixels


def test_the_function_and_its_module(sky, tmp_path: Path) -> None:
    image, _ = sky
    high, medium = tmp_path / "high.wgsl", tmp_path / "medium.wgsl"
    assert run_cli("emit", image, "--lang", "wgsl", "-o", high).code == 0
    assert run_cli("emit", image, "--lang", "wgsl", "--precision", "medium", "-o", medium).code == 0
    high_text, medium_text = high.read_text(), medium.read_text()
    assert "fn shRadiance(n: vec3<f32>) -> vec3<f32>" in high_text
    code = "\n".join(line for line in high_text.splitlines() if not line.lstrip().startswith("//"))
    assert "enable f16;" not in high_text and "f16" not in code  # the banner's digests may hold "f16"
    assert medium_text.startswith("enable f16;\n")  # above every declaration, as WGSL requires
    assert "vec3<f16>" in medium_text
    assert not [line for line in medium_text.splitlines() if line.startswith("#")]  # no preprocessor lines
    assert "paste this text into your module, or concatenate the" in medium_text


def test_invalid_wgsl_fails_with_nagas_own_message(sky, tmp_path: Path) -> None:
    image, _ = sky
    snippet = tmp_path / "bad.wgsl"
    assert run_cli("emit", image, "--lang", "wgsl", "-o", snippet).code == 0
    # shgen's own text but for one constant, given a suffix WGSL does not have (it has f and
    # h): validate passes it to naga, which must reject it with its own message.
    text = snippet.read_text()
    literal = next(word for word in text.split("(")[-1].replace(",", " ").split() if "." in word)
    snippet.write_text(text.replace(literal, literal.rstrip("fh") + "F", 1))
    result = run_cli("validate", "--format", "json", snippet)
    assert result.code == 1  # a snippet that fails validation, as for every language
    report = json.loads(result.stdout)["snippets"][0]
    assert not report["ok"] and report["max_deviation"] is None
    assert report["problem"].startswith("naga: parsing error"), report["problem"]


def test_without_shader_f16_medium_runs_at_f32_and_says_so(sky, tmp_path: Path) -> None:
    image, _ = sky
    snippet = tmp_path / "medium.wgsl"
    assert (
        run_cli("emit", image, "--lang", "wgsl", "--precision", "medium", "--form", "packed", "-o", snippet).code == 0
    )
    shgen = Path(sys.executable).with_name("shgen")
    env = {**os.environ, "SHGEN_WEBGPU_WITHOUT_F16": "1"}
    checked = subprocess.run(
        [shgen, "validate", "--format", "json", snippet], env=env, capture_output=True, text=True, check=False
    )
    assert checked.returncode == 0, checked.stdout + checked.stderr
    report = json.loads(checked.stdout)["snippets"][0]
    assert report["ran_on"].endswith("no shader-f16: medium runs at f32, half measured by emulation")
    assert report["compared_with"] == "float64" and report["max_deviation"] <= 1e-5


def test_it_runs_on_lavapipe_and_matches_the_reference(sky, tmp_path: Path) -> None:
    image, pixels = sky
    snippet = tmp_path / "sky.wgsl"
    assert run_cli("emit", image, "--lang", "wgsl", "--quantity", "irradiance", "-o", snippet).code == 0
    result = run_cli("validate", "--format", "json", snippet)
    assert result.code == 0, result.stderr
    report = json.loads(result.stdout)["snippets"][0]
    assert "llvmpipe" in report["ran_on"] and "Vulkan" in report["ran_on"]
    from shgen.languages import LANGUAGES

    normals = reference.check_normals(512)
    output = LANGUAGES["wgsl"].run(snippet.read_text(), "shIrradiance", normals, None)
    expected = reference.evaluate(reference.project(pixels, 3), normals, "irradiance")
    assert np.abs(output - expected).max() <= 1e-5 * np.abs(expected).max()


def test_medium_precision_is_real_half(sky, tmp_path: Path) -> None:
    image, _ = sky
    from shgen.languages import LANGUAGES

    normals = reference.check_normals(512)
    outputs = {}
    for precision in ("high", "medium"):
        snippet = tmp_path / f"{precision}.wgsl"
        assert run_cli("emit", image, "--lang", "wgsl", "--precision", precision, "-o", snippet).code == 0
        outputs[precision] = LANGUAGES["wgsl"].run(snippet.read_text(), "shRadiance", normals, None)
        if precision == "medium":
            report = json.loads(run_cli("validate", "--format", "json", snippet).stdout)["snippets"][0]
            assert report["compared_with"] == "float16" and report["ok"], report
    peak = np.abs(outputs["high"]).max()
    difference = np.abs(outputs["medium"] - outputs["high"]).max() / peak
    assert 1e-5 < difference < 2e-3  # half's rounding shows; float32 would agree to 1e-7


def test_a_wgsl_word_is_not_a_function_name(sky, tmp_path: Path) -> None:
    image, _ = sky
    result = run_cli("emit", image, "--lang", "glsl", "--name", "f16", "-o", tmp_path / "a.glsl")
    assert result.code == 2 and "reserved or built-in name in wgsl" in result.stderr


def test_every_order_runs(sky, tmp_path: Path) -> None:
    """Orders 1 to 9 folded and packed, and recurrence up to 16, in one compute program each."""
    image, pixels = sky
    from shgen.languages import LANGUAGES

    normals = reference.check_normals(256)
    cases = [(order, form) for order in range(1, 10) for form in ("folded", "packed")]
    cases += [(order, "recurrence") for order in (2, 6, 11, 16)]
    batch, expected = [], []
    for order, form in cases:
        name = f"sh_{form}_{order}"
        snippet = tmp_path / f"{name}.wgsl"
        words = ["--lang", "wgsl", "--order", str(order), "--form", form, "--quantity", "sky", "--name", name]
        assert run_cli("emit", image, *words, "-o", snippet).code == 0
        constants = None
        if form == "packed":
            document = json.loads(Path(f"{snippet}.json").read_text())
            constants = np.array([vector["value"] for vector in document["vectors"]])
        batch.append((snippet.read_text(), name, constants))
        expected.append(reference.evaluate(reference.project(pixels, order), normals, "sky"))
    for start in range(0, len(batch), 10):  # a compute stage takes at most 12 uniform buffers
        part = batch[start : start + 10]
        outputs = LANGUAGES["wgsl"].run_batch(part, normals)
        for (_, name, _), output, truth in zip(part, outputs, expected[start : start + 10], strict=True):
            assert np.abs(output - truth).max() <= 1e-5 * np.abs(truth).max(), name
