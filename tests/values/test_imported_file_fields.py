"""What `shgen import` writes besides the numbers: the engine's file as the one source, with no
sha256 (an engine's file is not a map shgen read), the layout "coefficients" and the texture
kind the profile recorded; and an engine file that is not JSON refused in one line that says
where."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import run_cli

FOREST = Path(__file__).resolve().parents[2] / "samples" / "forest.exr"


def test_an_imported_three_probe_names_its_file_and_its_texture(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert run_cli("export", FOREST, "--profile", "three", "-o", "three.json").code == 0
    result = run_cli("import", "three.json", "--profile", "three", "-o", "imported.json")
    assert result.code == 0, result.stderr
    document = json.loads(Path("imported.json").read_text())
    assert document["sources"] == [{"path": "three.json", "sha256": ""}]
    assert (document["layout"], document["texture"], document["order"]) == ("coefficients", "equirect", 3)


def test_an_engine_file_that_is_not_json(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("bad.json").write_text('{"a": }\n')
    result = run_cli("import", "bad.json", "--profile", "three", "-o", "x.json")
    assert (result.code, result.stderr) == (2, "shgen: error: bad.json: not valid JSON: Expecting value at line 1\n")
    assert not Path("x.json").exists()


def test_a_bare_coefficient_file_cannot_say_which_texture_the_engine_gets(tmp_path, monkeypatch) -> None:
    """Only the order and the numbers: no layout, so no texture kind, and the frames of an
    engine's texture differ by kind."""
    monkeypatch.chdir(tmp_path)
    rows = [[0.5, 0.4, 0.3]] + [[0.0, 0.0, 0.0]] * 8
    Path("bare.json").write_text(json.dumps({"order": 3, "coefficients": rows}))
    result = run_cli("export", "bare.json", "--profile", "three", "-o", "three.json")
    assert (result.code, result.stderr) == (
        2,
        "shgen: error: the coefficients do not say whether the engine gets an equirect or a cube texture;"
        " export from the image itself\n",
    )


def test_the_specular_size_is_refused_with_what_it_takes(tmp_path) -> None:
    for given, reason in (
        ("abc", "the specular size must be an integer, got 'abc'"),
        ("48", "the specular size must be a power of two from 32 to 1024, got 48"),
    ):
        result = run_cli("export", FOREST, "--profile", "gltf", "--specular-size", given, "-o", tmp_path / "g.gltf")
        assert (result.code, result.stderr) == (2, f"shgen: error: shgen export: argument --specular-size: {reason}\n")


def test_an_order_5_file_exports_its_first_three_bands(tmp_path, monkeypatch) -> None:
    """three.js stores order 3: a file of order 5 gives its bands 0-2, the numbers an order-3
    file of the same map gives (to the last bits, which the longer projection sums otherwise)."""
    monkeypatch.chdir(tmp_path)
    for order in ("5", "3"):
        assert run_cli("bake", FOREST, "--order", order, "-o", f"forest{order}.json").code == 0
        result = run_cli("export", f"forest{order}.json", "--profile", "three", "-o", f"three{order}.json")
        assert result.code == 0, result.stderr
    probes = [json.loads(Path(f"three{order}.json").read_text())["object"]["sh"] for order in ("5", "3")]
    assert len(probes[0]) == 27 and probes[0] == pytest.approx(probes[1], rel=1e-12, abs=1e-15)


def test_a_value_of_exactly_the_largest_magnitude_is_kept(tmp_path, monkeypatch) -> None:
    """Engine files and coefficient files hold numbers of magnitude up to 1e300 (VALUE_MOST),
    1e300 itself included, before and after the engine's frame is undone."""
    monkeypatch.chdir(tmp_path)
    assert run_cli("export", FOREST, "--profile", "three", "-o", "three.json").code == 0
    document = json.loads(Path("three.json").read_text())
    document["object"]["sh"][3] = 1e300
    Path("edge.json").write_text(json.dumps(document))
    result = run_cli("import", "edge.json", "--profile", "three", "-o", "imported.json")
    assert result.code == 0, result.stderr
    rows = json.loads(Path("imported.json").read_text())["coefficients"]
    assert max(abs(v) for row in rows for v in row) == 1e300


def test_a_three_probe_for_an_equirect_is_imported_to_the_last_bit(tmp_path, monkeypatch) -> None:
    """three.js's world for an equirect is shgen's own: the numbers come back as written, not
    through a rotation by the identity (which moves their last bits)."""
    monkeypatch.chdir(tmp_path)
    numbers = [0.1 * k + 1.0 / 3.0 for k in range(27)]
    probe = {"metadata": {"version": 4.7, "type": "Object"}, "object": {"type": "LightProbe", "sh": numbers}}
    Path("three.json").write_text(json.dumps(probe))
    result = run_cli("import", "three.json", "--profile", "three", "--texture", "equirect", "-o", "imported.json")
    assert result.code == 0, result.stderr
    rows = json.loads(Path("imported.json").read_text())["coefficients"]
    assert [v for row in rows for v in row] == numbers


def test_an_engine_file_whose_numbers_leave_float64_once_converted_is_named(tmp_path, monkeypatch) -> None:
    """Babylon's harmonics are the irradiance's: divided by the Lambert factors, a harmonic of
    1e300 goes past the bound of what shgen reads (1e300), and is refused naming the file."""
    monkeypatch.chdir(tmp_path)
    assert run_cli("export", FOREST, "--profile", "babylon", "-o", "babylon.json").code == 0
    document = json.loads(Path("babylon.json").read_text())
    document["harmonics"][8] = [1e300, 1e300, 1e300]
    Path("big.json").write_text(json.dumps(document))
    result = run_cli("import", "big.json", "--profile", "babylon", "-o", "x.json")
    assert (result.code, result.stderr) == (
        2,
        "shgen: error: big.json: the coefficients leave float64's range once converted; they are too large\n",
    )
