"""`shgen bake`: the coefficient file is exact, reproducible and feeds `emit` unchanged."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from conftest import SAMPLES, run_cli

from shgen.inputs import ImageOptions, load_coefficients


def test_bake_writes_exact_coefficients_and_provenance(tmp_path) -> None:
    output = tmp_path / "studio.json"
    assert run_cli("bake", SAMPLES / "studio.exr", "--order", "4", "-o", output).code == 0
    document = json.loads(output.read_text())
    assert document["order"] == 4 and len(document["coefficients"]) == 16
    assert document["layout"] == "equirect" and document["size"] == [1024, 512]
    assert len(document["sources"][0]["sha256"]) == 64 and "CONVENTIONS" in document["conventions"]
    projected = load_coefficients([str(SAMPLES / "studio.exr")], 4, ImageOptions()).values
    assert np.array_equal(np.array(document["coefficients"]), projected)  # every double survives
    again = tmp_path / "again.json"
    assert run_cli("bake", SAMPLES / "studio.exr", "--order", "4", "-o", again).code == 0
    assert again.read_bytes() == output.read_bytes()


def test_emit_from_a_baked_file_keeps_its_order_and_function(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert run_cli("bake", SAMPLES / "courtyard.exr", "--order", "5", "-o", "c.json").code == 0
    assert run_cli("emit", "c.json", "--lang", "hlsl", "-o", "from_json.hlsl").code == 0
    assert (
        run_cli("emit", SAMPLES / "courtyard.exr", "--order", "5", "--lang", "hlsl", "-o", "from_image.hlsl").code == 0
    )

    def body(path: str) -> str:
        return "\n".join(line for line in Path(path).read_text().splitlines() if not line.startswith("//"))

    assert "--order 5" in Path("from_json.hlsl").read_text()
    assert body("from_json.hlsl") == body("from_image.hlsl")
    assert run_cli("emit", "c.json", "--order", "3", "--lang", "hlsl", "-o", "lower.hlsl").code == 0
    assert "SH order 3" in Path("lower.hlsl").read_text()


def test_a_map_whose_strip_is_a_whole_number_of_alignments_bakes_exactly(tmp_path) -> None:
    """254 x 127: the rows a strip holds (2^25 bytes over 12 x 254) are exactly 43 alignments of
    256 rows, so the strip stays that size, and the bake is the brute-force projection."""
    import reference
    from conftest import write_exr

    rng = np.random.default_rng(11)
    pixels = rng.uniform(0.1, 2.0, (127, 254, 3)).astype(np.float32)
    image = write_exr(tmp_path / "odd.exr", pixels)
    output = tmp_path / "odd.json"
    result = run_cli("bake", image, "-o", output)
    assert result.code == 0, result.stderr
    values = np.array(json.loads(output.read_text())["coefficients"])
    expected = reference.project(pixels, 3)
    assert np.abs(values - expected).max() <= 1e-12 * np.abs(expected).max()
