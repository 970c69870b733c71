"""A pipeline step that loses nothing: each hostile input or misuse is run as a separate
process and must give exit code 2, one line on stderr, no traceback, and leave every file that
existed before byte for byte as it was."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest
from conftest import ROOT, SAMPLES, snapshot, write_exr
from processes import run_shgen, within

HANDMADE = ROOT / "tests" / "data" / "handmade.json"


def shgen(*arguments: object, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return run_shgen(arguments, cwd, timeout=timeout)


def refused(result: subprocess.CompletedProcess[str], *fragments: str) -> None:
    assert result.returncode == 2, (result.returncode, result.stderr)
    assert result.stderr.startswith("shgen: error: ") and result.stderr.count("\n") == 1, result.stderr
    assert "Traceback" not in result.stderr
    for fragment in fragments:
        assert fragment in result.stderr, result.stderr


@pytest.fixture
def folder(tmp_path) -> Path:
    rng = np.random.default_rng(3)
    write_exr(tmp_path / "map.exr", (1.0 + 0.3 * rng.random((16, 32, 3))).astype(np.float32))
    shutil.copy(HANDMADE, tmp_path / "c.json")
    (tmp_path / "sub").mkdir()
    return tmp_path


def test_an_output_that_is_an_input_is_refused_before_any_work(folder) -> None:
    os.link(folder / "map.exr", folder / "hard.glsl")
    os.symlink(folder / "map.exr", folder / "soft.glsl")
    before = snapshot(folder)
    cases = [
        ("bake", "c.json", "-o", "c.json"),
        ("bake", "c.json", "-o", "./sub/../c.json"),
        ("emit", "map.exr", "--lang", "glsl", "-o", "hard.glsl"),
        ("emit", "map.exr", "--lang", "glsl", "-o", "soft.glsl"),
        ("emit", "c.json", "--lang", "glsl", "--form", "packed", "--constants", "c.json", "-o", "x.glsl"),
        ("emit", "c.json", "--lang", "glsl", "--form", "packed", "--constants", "x.glsl", "-o", "x.glsl"),
        ("tradeoff", "c.json", "--json", "sub/../c.json"),
    ]
    for case in cases:
        result = shgen(*case, cwd=folder)
        refused(result)
        assert snapshot(folder) == before, case


def test_the_plot_may_not_overwrite_an_input_image(folder) -> None:
    spec = oiio.ImageSpec(32, 16, 3, oiio.UINT8)
    output = oiio.ImageOutput.create(str(folder / "map.png"))
    assert output.open(str(folder / "map.png"), spec) and output.write_image(np.full((16, 32, 3), 128, np.uint8))
    output.close()
    before = snapshot(folder)
    refused(shgen("tradeoff", "map.png", "--orders", "1-2", "--plot", "map.png", cwd=folder), "input")
    assert snapshot(folder) == before


@pytest.mark.parametrize("bad", ["a\nb", "a\rb", "a\u2028b", "a\u202eb", "tab\there"])
def test_no_path_byte_can_end_a_banner_comment(folder, bad: str) -> None:
    shutil.copy(folder / "c.json", folder / f"{bad}.json")
    before = snapshot(folder)
    refused(shgen("emit", f"{bad}.json", "--lang", "glsl", "-o", "x.glsl", cwd=folder), "U+")
    refused(shgen("emit", "c.json", "--lang", "glsl", "-o", f"{bad}.glsl", cwd=folder), "U+")
    refused(shgen("bake", "map.exr", "-o", f"{bad}.json", cwd=folder), "U+")
    assert snapshot(folder) == before


def test_undecodable_path_bytes_are_refused(folder) -> None:
    name = os.fsdecode(b"bad\xff.json")
    shutil.copy(folder / "c.json", folder / name)
    before = snapshot(folder)
    refused(shgen("emit", name, "--lang", "glsl", "-o", "x.glsl", cwd=folder), "U+DCFF")
    assert snapshot(folder) == before


def test_a_failing_run_keeps_every_existing_output(folder) -> None:
    (folder / "old.glsl").write_text("old snippet\n")
    (folder / "old.json").write_text("{}\n")
    before = snapshot(folder)
    # The constants' folder is missing: refused before the snippet is written.
    refused(
        shgen(
            "emit",
            "c.json",
            "--lang",
            "glsl",
            "--form",
            "packed",
            "--constants",
            "no/c.json",
            "-o",
            "old.glsl",
            cwd=folder,
        ),
        "does not exist",
    )
    # The plot cannot be written: the JSON beside it is not written either.
    refused(shgen("tradeoff", "c.json", "--json", "old.json", "--plot", "no/p.png", cwd=folder), "does not exist")
    refused(shgen("tradeoff", "c.json", "--json", "old.json", "--plot", "p.jpg", cwd=folder), ".png")
    assert snapshot(folder) == before
    assert not list(folder.glob(".shgen-*"))


def _write_channels(path: Path, names: tuple[str, ...], values: np.ndarray) -> Path:
    spec = oiio.ImageSpec(values.shape[1], values.shape[0], len(names), oiio.FLOAT)
    spec.channelnames = names
    output = oiio.ImageOutput.create(str(path))
    assert output.open(str(path), spec) and output.write_image(np.ascontiguousarray(values, np.float32))
    output.close()
    return path


def test_colour_is_read_by_channel_name(folder) -> None:
    rng = np.random.default_rng(4)
    rgb = 1.0 + rng.random((16, 32, 3))
    depth = 100.0 + rng.random((16, 32, 1))
    _write_channels(folder / "plain.exr", ("R", "G", "B"), rgb)
    _write_channels(
        folder / "layered.exr", ("Z", "diffuse.R", "diffuse.G", "diffuse.B"), np.concatenate([depth, rgb], 2)
    )
    both = np.concatenate([rgb, rgb * 2.0], 2)
    _write_channels(folder / "two.exr", ("diffuse.R", "diffuse.G", "diffuse.B", "spec.R", "spec.G", "spec.B"), both)
    assert shgen("bake", "plain.exr", "-o", "plain.json", cwd=folder).returncode == 0
    assert shgen("bake", "layered.exr", "-o", "layered.json", cwd=folder).returncode == 0
    assert shgen("bake", "two.exr", "--layer", "spec", "-o", "spec.json", cwd=folder).returncode == 0
    plain = np.array(json.loads((folder / "plain.json").read_text())["coefficients"])
    layered = np.array(json.loads((folder / "layered.json").read_text())["coefficients"])
    spec = np.array(json.loads((folder / "spec.json").read_text())["coefficients"])
    np.testing.assert_allclose(layered, plain, rtol=1e-12)
    np.testing.assert_allclose(spec, 2.0 * plain, rtol=1e-12)
    refused(shgen("bake", "two.exr", "-o", "x.json", cwd=folder), "several layers", "'diffuse'", "'spec'", "--layer")
    refused(shgen("bake", "two.exr", "--layer", "beauty", "-o", "x.json", cwd=folder), "no layer 'beauty'")
    _write_channels(folder / "rg.exr", ("R", "G"), rng.random((16, 32, 2)))
    _write_channels(folder / "depth.exr", ("Z",), depth)
    refused(shgen("bake", "rg.exr", "-o", "x.json", cwd=folder), "no colour channels", "R, G")
    refused(shgen("bake", "depth.exr", "-o", "x.json", cwd=folder), "no colour channels", "Z")
    grey = _write_channels(folder / "grey.exr", ("Y",), rgb[:, :, :1])
    assert shgen("bake", grey, "-o", "grey.json", cwd=folder).returncode == 0
    values = np.array(json.loads((folder / "grey.json").read_text())["coefficients"])
    np.testing.assert_allclose(values[:, 1], values[:, 0]) and np.testing.assert_allclose(values[:, 2], values[:, 0])


def _write_windows(path: Path, data: tuple[int, int, int, int], display: tuple[int, int, int, int]) -> Path:
    x, y, w, h = data
    spec = oiio.ImageSpec(w, h, 3, oiio.FLOAT)
    spec.x, spec.y = x, y
    spec.full_x, spec.full_y, spec.full_width, spec.full_height = display
    pixels = np.ones((h, w, 3), np.float32)
    pixels[: max(0, -y), :] = 50.0  # overscan rows above the display window: must be cropped away
    output = oiio.ImageOutput.create(str(path))
    assert output.open(str(path), spec) and output.write_image(pixels)
    output.close()
    return path


def test_the_display_window_is_what_maps_to_the_sphere(folder) -> None:
    _write_windows(folder / "crop.exr", (4, 0, 24, 16), (0, 0, 32, 16))
    refused(shgen("bake", "crop.exr", "-o", "x.json", cwd=folder), "data window", "display window")
    _write_windows(folder / "overscan.exr", (-2, -2, 36, 20), (0, 0, 32, 16))
    assert shgen("bake", "overscan.exr", "-o", "o.json", cwd=folder).returncode == 0
    band0 = json.loads((folder / "o.json").read_text())["coefficients"][0][0]
    assert band0 == pytest.approx(np.sqrt(4.0 * np.pi), rel=1e-9)  # a constant sky of 1, overscan cropped


def test_an_option_without_effect_is_said(folder) -> None:
    result = shgen("bake", "map.exr", "--colorspace", "srgb", "-o", "x.json", cwd=folder)
    assert result.returncode == 0 and "--colorspace srgb has no effect" in result.stderr
    result = shgen("bake", "c.json", "--layout", "hcross", "-o", "y.json", cwd=folder)
    assert result.returncode == 0 and "--layout has no effect on a coefficient file" in result.stderr


@pytest.mark.parametrize("suffix", ["png", "jpg", "tif", "exr", "hdr"])
def test_truncated_files_are_refused_in_one_line(folder, suffix: str) -> None:
    kind = oiio.FLOAT if suffix in ("exr", "hdr") else oiio.UINT8
    pixels = np.random.default_rng(5).random((64, 128, 3))
    pixels = pixels.astype(np.float32) if kind == oiio.FLOAT else (pixels * 255).astype(np.uint8)
    whole = folder / f"whole.{suffix}"
    output = oiio.ImageOutput.create(str(whole))
    assert output.open(str(whole), oiio.ImageSpec(128, 64, 3, kind)) and output.write_image(pixels)
    output.close()
    data = whole.read_bytes()
    (folder / f"cut.{suffix}").write_bytes(data[: len(data) // 2])
    result = shgen("bake", f"cut.{suffix}", "-o", "x.json", cwd=folder)
    refused(result)
    assert "libpng" not in result.stderr and not (folder / "x.json").exists()


def test_validate_passes_a_fresh_pruned_snippet(folder) -> None:
    assert (
        shgen(
            "emit", "c.json", "--lang", "glsl", "--order", "4", "--prune", "0.05", "-o", "p.glsl", cwd=folder
        ).returncode
        == 0
    )
    text = (folder / "p.glsl").read_text()
    assert "Pruned" in text and "as pruned" in text
    result = shgen("validate", "p.glsl", cwd=folder)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize(
    "name", ["main", "void", "float", "half", "cbuffer", "float3", "vec3", "sample", "kernel", "n"]
)
def test_reserved_names_are_refused(folder, name: str) -> None:
    refused(shgen("emit", "c.json", "--lang", "glsl", "--name", name, "-o", "x.glsl", cwd=folder), "reserved")


def test_extreme_values_and_malformed_files_give_one_line(folder) -> None:
    write_exr(folder / "huge.exr", np.full((16, 32, 3), 3e38, np.float32))
    refused(shgen("emit", "huge.exr", "--lang", "glsl", "-o", "x.glsl", cwd=folder), "float32")
    (folder / "big.json").write_text(json.dumps({"order": 1, "coefficients": [[1e300, 1e300, 1e300]]}))
    refused(shgen("emit", "big.json", "--lang", "glsl", "-o", "x.glsl", cwd=folder), "float32")
    (folder / "deep.json").write_text("[" * 100000 + "]" * 100000)
    refused(shgen("emit", "deep.json", "--lang", "glsl", "-o", "x.glsl", cwd=folder), "deep")
    (folder / "dir.exr").mkdir()
    refused(shgen("bake", "dir.exr", "-o", "x.json", cwd=folder), "not a file")
    refused(shgen("bake", "map.exr", "-o", "a" * 300 + ".json", cwd=folder), "too long")
    refused(shgen("bake", "map.exr", "-o", "/proc/shgen.json", cwd=folder))
    refused(shgen("tradeoff", "c.json", "--plot", "p.gif", cwd=folder), ".png")
    refused(shgen("bake", "map.exr", "--max-pixels", "100", "-o", "x.json", cwd=folder), "--max-pixels")
    assert shgen("emit", "c.json", "--lang", "glsl", "-o", "ok.glsl", cwd=folder).returncode == 0
    text = (
        (folder / "ok.glsl")
        .read_text()
        .replace("// Regenerate: shgen emit c.json", "// Regenerate: shgen emit 'c.json")
    )
    (folder / "quote.glsl").write_text(text)
    refused(shgen("validate", "quote.glsl", cwd=folder), "regenerate line")
    assert not list(folder.glob("x.*")) and not list(folder.glob(".shgen-*"))


def test_running_out_of_memory_is_one_line(folder) -> None:
    # The trade-off integrates over every texel at once: with the address space capped, it fails.
    probe = (
        "import resource, runpy, sys; resource.setrlimit(resource.RLIMIT_AS, (600_000_000, 600_000_000));"
        " sys.argv = ['shgen'] + sys.argv[1:]; runpy.run_module('shgen', run_name='__main__')"
    )
    write_exr(folder / "wide.exr", np.ones((2048, 4096, 1), np.float32))
    result = subprocess.run(
        [sys.executable, "-c", probe, "tradeoff", "wide.exr", "--orders", "1", "--forms", "folded"],
        cwd=folder,
        capture_output=True,
        text=True,
        env={**os.environ, "OPENBLAS_NUM_THREADS": "1"},
        check=False,
    )
    refused(result, "out of memory")


def test_emit_never_writes_a_snippet_its_own_measurement_calls_wrong(folder) -> None:
    sample = shutil.copy(SAMPLES / "forest.exr", folder / "forest.exr")
    started = time.perf_counter()
    refused(shgen("emit", sample, "--lang", "glsl", "--order", "50", "-o", "f.glsl", cwd=folder), "--form recurrence")
    refused(shgen("emit", sample, "--lang", "glsl", "--order", "101", "--form", "packed", "-o", "f.glsl", cwd=folder))
    assert time.perf_counter() - started < within(10.0)  # both refused at once, without expanding anything
    assert not (folder / "f.glsl").exists()


def test_a_warning_is_said_once_per_command(folder) -> None:
    pixels = np.ones((16, 32, 3), np.float32)
    pixels[3, 4] = -0.5
    write_exr(folder / "neg.exr", pixels)
    result = shgen("tradeoff", "neg.exr", "--orders", "1-2", "--forms", "folded", cwd=folder)
    assert result.returncode == 0, result.stderr
    assert result.stderr.count("negative values") == 1, result.stderr


def test_debug_may_stand_before_or_after_the_command(folder) -> None:
    for words in (("--debug", "bake", "c.json", "-o", "a.json"), ("bake", "c.json", "-o", "b.json", "--debug")):
        assert shgen(*words, cwd=folder).returncode == 0
    refused(shgen("bake", "missing.exr", "-o", "x.json", "--debug", cwd=folder), "no such file")


def test_a_map_of_nothing_but_nonfinite_texels_is_refused_in_one_line_by_every_command(folder) -> None:
    """Under --nonfinite error the map is refused after every texel is counted; no arithmetic
    on the bad texels may speak first (NumPy once warned 'invalid value encountered in matmul'
    on a line of its own before the refusal). Every command on +inf; NaN and -inf streamed
    and in memory."""
    for name, value in (("inf", np.inf), ("nan", np.nan), ("minus", -np.inf)):
        write_exr(folder / f"{name}.exr", np.full((4, 8, 3), value, np.float32))
    for k in range(6):
        write_exr(folder / f"face{k}.exr", np.full((4, 4, 3), np.inf if k == 2 else 1.0, np.float32))
    faces = [f"face{k}.exr" for k in range(6)]
    commands = [
        ("bake", "inf.exr", "-o", "a.json"),
        ("bake", *faces, "-o", "a.json"),
        ("bake", "inf.exr", "--lights", "auto", "-o", "a.json"),
        ("bake", "inf.exr", "--rotate", "10,0,0", "-o", "a.json"),
        ("emit", "inf.exr", "--lang", "glsl", "-o", "a.glsl"),
        ("tradeoff", *faces, "--orders", "1-2"),
        ("preview", "inf.exr", "-o", "p.html"),
        ("export", "inf.exr", "--profile", "gltf", "-o", "g.json"),
        *(
            ("bake", f"{name}.exr", *options, "-o", "a.json")
            for name in ("nan", "minus")
            for options in ((), ("--lights", "1"))
        ),
    ]
    before = snapshot(folder)
    for command in commands:
        refused(shgen(*command, cwd=folder), "texel(s) are NaN or infinite")
    assert snapshot(folder) == before
