"""`shgen preview`: a self-contained page, loaded in headless Chromium with no console error,
whose lit sphere's pixels are the snippet's own values at the page's normals, tone-mapped as
the page says, to 1/255; and the picker redraws with another variant (packed, medium)."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, write_exr

from shgen.commands.preview import display, sphere_normals
from shgen.languages import LANGUAGES
from shgen.toolchain import browser


def _srgb_encode(c: np.ndarray) -> np.ndarray:  # IEC 61966-2-1, written here on its own
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


@pytest.fixture(scope="module")
def page(tmp_path_factory) -> tuple[Path, dict]:
    folder = tmp_path_factory.mktemp("preview")
    d = reference.equirect_directions(32, 64)
    pixels = (0.3 + 0.6 * np.clip(d, 0, None) + 0.4 * np.clip(-d[..., [1, 2, 0]], 0, None) ** 2).astype(np.float32)
    image = write_exr(folder / "sky.exr", pixels)
    output = folder / "preview.html"
    words = ["--orders", "1-3", "--forms", "folded,packed", "-o", output]
    result = run_cli("preview", image, *words)
    assert result.code == 0, result.stderr
    text = output.read_text()
    data = json.loads(re.search(r"const SHGEN = (.*);\n", text).group(1))
    return output, data


def test_the_page_reaches_nothing_outside_itself(page) -> None:
    output, data = page
    text = output.read_text()
    assert "http://" not in text and "https://" not in text and 'src="//' not in text
    assert data["environment"].startswith("data:image/png;base64,")
    assert len(data["variants"]) == 3 * 2 * 2  # orders 1-3 x folded, packed x high, medium


def test_the_tone_mapping_is_srgb_of_the_exposed_value() -> None:
    values = np.array([0.0, 0.001, 0.01, 0.2, 0.5, 2.0])
    assert np.allclose(display(values, 1.5), _srgb_encode(np.clip(values * 1.5, 0, 1)), atol=1e-12)


def test_the_lit_sphere_is_the_snippets_values(page) -> None:
    output, data = page
    errors = browser.open_page(output, "window.shgenPreview && window.shgenPreview.ready")
    assert errors == [], errors
    normals = sphere_normals(data["size"])
    inside = normals[..., 3] > 0.5
    for index in (data["initial"], _index(data, 2, "packed", "medium")):
        browser.run_script(f"window.shgenPreview.show({index});")
        variant = data["variants"][index]
        assert browser.run_script("return window.shgenPreview.shown;") == index
        shown = np.frombuffer(base64.b64decode(browser.run_script("return window.shgenPreview.litPixels();")), np.uint8)
        shown = shown.reshape(*normals.shape[:2], 4)[..., :3].astype(float)
        constants = None
        if variant["uniforms"]:
            constants = np.frombuffer(base64.b64decode(variant["uniforms"]), np.float32).reshape(-1, 4)
        values = LANGUAGES["glsl-es"].run(variant["snippet"], data["function"], normals[inside][:, :3], constants)
        expected = _srgb_encode(np.clip(values * data["exposure"], 0, 1)) * 255.0
        assert np.abs(shown[inside] - expected).max() <= 1.0, variant["label"]


def _index(data: dict, order: int, form: str, precision: str) -> int:
    return next(
        k
        for k, v in enumerate(data["variants"])
        if (v["order"], v["form"], v["precision"], v["lights"]) == (order, form, precision, 0)
    )


def test_coefficients_are_refused_with_what_to_give(tmp_path: Path) -> None:
    coefficients = tmp_path / "c.json"
    coefficients.write_text(json.dumps({"order": 1, "coefficients": [[1.0, 1.0, 1.0]]}))
    result = run_cli("preview", coefficients, "-o", tmp_path / "p.html")
    assert result.code == 2 and "give the image, not coefficients" in result.stderr
    assert not (tmp_path / "p.html").exists()


def test_the_reference_is_every_texel_and_gathers_blocks_of_a_large_map() -> None:
    """Below the texel budget the page's reference is the brute-force irradiance itself; above
    it, blocks keep their flux and flux-weighted direction, which stays close on a map with a
    small, bright source."""
    from shgen.commands.preview import gathered_texels, reference_values
    from shgen.layouts import Equirect

    d = reference.equirect_directions(64, 128)
    pixels = (0.3 + 0.5 * np.clip(d, 0, None)).astype(np.float32)
    pixels[10:12, 40:42] += 500.0
    normals = sphere_normals(24)
    inside = normals[..., 3] > 0.5
    truth = reference.brute_force_irradiance(pixels, normals[inside][:, :3].astype(float)) / np.pi
    exact = reference_values(gathered_texels(Equirect(pixels)), normals, None)
    assert np.abs(exact[inside] - truth).max() <= 1e-6 * np.abs(truth).max()  # float32 products, float64 sums
    directions, flux = gathered_texels(Equirect(pixels), budget=64 * 128 // 16)  # 4 x 4 blocks
    assert len(directions) == 16 * 32
    assert np.allclose(
        flux.sum(axis=0), (pixels.reshape(-1, 3) * reference.equirect_solid_angles(64, 128).reshape(-1, 1)).sum(axis=0)
    )
    gathered = np.maximum(normals[inside][:, :3] @ directions.T, 0.0) @ flux / np.pi
    assert np.abs(gathered - truth).max() <= 5e-3 * np.abs(truth).max()


@pytest.mark.parametrize("layout", ["equirect", "hcross", "vcross", "faces"])
def test_a_streamed_map_gives_the_page_of_the_map_in_memory(tmp_path, monkeypatch, layout: str) -> None:
    """The page reads the map a strip at a time and never holds it; the page is byte for byte
    the one made from the whole map in memory (the path --lights takes), for an
    equirect, crosses (the vertical one's -Z cell is turned, so its rows come bottom up) and
    six face files."""
    from shgen.commands import preview

    rng = np.random.default_rng(4)
    shapes = {"equirect": (96, 192), "hcross": (48, 64), "vcross": (64, 48), "faces": (16, 16)}
    height, width = shapes[layout]
    images = []
    for k in range(6 if layout == "faces" else 1):
        pixels = (0.2 + rng.random((height, width, 3))).astype(np.float32)
        pixels[5:7, 6:8] += 40.0
        images.append(str(write_exr(tmp_path / f"map{k}.exr", pixels)))
    texels = 96 * 192 if layout == "equirect" else 6 * 16 * 16
    monkeypatch.setattr(preview, "TRUTH_TEXELS", texels // 4)  # blocks of 2 x 2 texels
    monkeypatch.setattr(preview, "REFERENCE_TEXELS", texels // 16)  # and of 4 x 4
    monkeypatch.setattr(preview, "STREAM_BYTES", 12 * width * 10)  # strips of 10 rows: bands cross them
    options = preview.PreviewOptions(orders=(1, 3), forms=("folded",), precisions=("high",))
    streamed = preview.preview_text(images, options)
    monkeypatch.setattr(preview, "streamed_map", lambda *arguments: None)
    assert preview.preview_text(images, options) == streamed


def test_a_turned_map_streams_with_its_coefficients_turned_exactly(tmp_path, monkeypatch) -> None:
    """--rotate: the streamed page turns the projection by SH rotation, the in-memory one turns
    every texel before projecting; the two agree to rounding."""
    from shgen.commands import preview
    from shgen.frames import Rotation

    rng = np.random.default_rng(6)
    pixels = (0.2 + rng.random((32, 64, 3))).astype(np.float32)
    pixels[5:7, 6:8] += 40.0
    image = str(write_exr(tmp_path / "map.exr", pixels))
    image_options = preview.ImageOptions(rotate=Rotation(30.0, 10.0, -5.0))
    options = preview.PreviewOptions(orders=(2, 4), forms=("recurrence",), precisions=("high",), image=image_options)
    streamed = preview.preview_document([image], options)
    monkeypatch.setattr(preview, "streamed_map", lambda *arguments: None)
    held = preview.preview_document([image], options)
    assert streamed["reference"] == held["reference"]
    errors = [[v["max_error"] for v in page["variants"]] for page in (streamed, held)]
    assert np.allclose(errors[0], errors[1], rtol=1e-9, atol=0)


def test_the_page_opens_on_the_variant_the_options_ask_for(tmp_path) -> None:
    """Order 3, folded, high, as emit writes by default; with --lights, of those the most
    accurate light count (a sun the page's own measurement takes out), marked in the picker."""
    d = reference.equirect_directions(64, 128)
    sun = np.array([0.3, 0.8, 0.52]) / np.linalg.norm([0.3, 0.8, 0.52])
    pixels = 0.2 + 0.1 * np.clip(d[..., 1:2], 0, None) + 4000.0 * (d @ sun > np.cos(np.radians(3.0)))[..., None]
    image = write_exr(tmp_path / "sun.exr", pixels.astype(np.float32))
    for lights, output in (("0", tmp_path / "plain.html"), ("auto", tmp_path / "lit.html")):
        result = run_cli(
            "preview", image, "--orders", "2-4", "--forms", "folded,packed", "--lights", lights, "-o", output
        )
        assert result.code == 0, result.stderr
        text = output.read_text()
        data = json.loads(re.search(r"const SHGEN = (.*);\n", text).group(1))
        opened = data["variants"][data["initial"]]
        assert (opened["order"], opened["form"], opened["precision"]) == (3, "folded", "high")
        same = [v for v in data["variants"] if (v["order"], v["form"], v["precision"]) == (3, "folded", "high")]
        assert opened["max_error"] == min(v["max_error"] for v in same)
        assert (opened["lights"] > 0) == (lights == "auto")
        assert len(same) == 1 if lights == "0" else len(same) > 1  # auto: each light count measured
        selected = re.findall(r'<option value="(\d+)" selected>([^<]*)</option>', text)
        assert selected == [(str(data["initial"]), selected[0][1])] and selected[0][1].endswith("(asked for)")
    lit_error = opened["max_error"]
    plain = json.loads(re.search(r"const SHGEN = (.*);\n", (tmp_path / "plain.html").read_text()).group(1))
    assert lit_error < 0.5 * plain["variants"][plain["initial"]]["max_error"]  # the light helps, a lot
