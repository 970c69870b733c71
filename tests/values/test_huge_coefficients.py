"""Coefficients as large as a file may hold (up to 1e300) are refused in one line by every
command that builds functions of them, before any fit or sum squares them past float64: the
power iteration that finds a uniform chroma, the fits and the measurement alike. Just inside
float32 they build: Geomerics' fit steps past a channel its residual does not move."""

from __future__ import annotations

import json

import pytest
from conftest import run_cli


def _file(tmp_path, value: float) -> str:
    rows = [[value, 0.5, 0.5], [0.1, value, 0.3], [0.0, 0.0, 0.0], [0.0, 0.1, 0.0]] + [[0.0, 0.0, 0.0]] * 5
    rows[5] = [0.0, 0.0, value]
    path = tmp_path / "huge.json"
    path.write_text(json.dumps({"order": 3, "layout": "equirect", "coefficients": rows}))
    return str(path)


COMMANDS = [
    ["emit", "--lang", "glsl", "-o", "x.glsl"],
    ["emit", "--lang", "glsl", "--form", "sg", "-o", "x.glsl"],
    ["emit", "--lang", "glsl", "--form", "l1-geomerics", "-o", "x.glsl"],
    ["emit", "--lang", "glsl", "--max-error", "0.1", "-o", "x.glsl"],
    ["tradeoff", "--orders", "3", "--gpu", "spirv", "--precisions", "high", "--forms", "folded,l1-geomerics"],
]


@pytest.mark.parametrize("value", [1.4040623631150214e154, -1e300])
@pytest.mark.parametrize("words", COMMANDS, ids=[" ".join(w[:3]) for w in COMMANDS])
def test_beyond_float32_is_one_line(tmp_path, monkeypatch, value: float, words: list[str]) -> None:
    monkeypatch.chdir(tmp_path)
    result = run_cli(words[0], _file(tmp_path, value), *words[1:])
    assert result.code == 2 and result.stderr.count("\n") == 1, result.stderr
    assert "beyond what a float32 shader can hold" in result.stderr, result.stderr
    assert not (tmp_path / "x.glsl").exists()


def test_just_inside_float32_geomerics_is_fitted(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = run_cli("emit", _file(tmp_path, 3e37), "--lang", "glsl", "--form", "l1-geomerics", "-o", "x.glsl")
    assert result.code == 0, result.stderr
    assert "pow(" in (tmp_path / "x.glsl").read_text()


def _ringing(tmp_path) -> str:
    """Order 9 with band 8 at 8e37: the folded polynomial's terms reach 2^128, past float32
    however it is scaled (the scale is itself a float32 literal), while the recurrence holds."""
    rows = [[0.0, 0.0, 0.0] for _ in range(81)]
    rows[0] = [1e37] * 3
    rows[64:] = [[8e37] * 3 for _ in range(17)]
    path = tmp_path / "ring.json"
    path.write_text(json.dumps({"order": 9, "coefficients": rows}))
    return str(path)


def test_a_variant_beyond_float32_is_left_out_of_a_measurement_and_refused_alone(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    ring = _ringing(tmp_path)
    refusal = "the folded form at order 9 needs values of 2^128, beyond float32 even scaled by a power of two"
    measured = run_cli("tradeoff", ring, "--orders", "9", "--forms", "folded,recurrence", "--gpu", "spirv")
    assert measured.code == 0, measured.stderr
    assert f"shgen: warning: left out of the measurement: {refusal}; use --form recurrence\n" in measured.stderr
    assert "recurrence" in measured.stdout and "internal error" not in measured.stderr
    assert run_cli("emit", ring, "--lang", "glsl", "--max-error", "0.5", "-o", "chosen.glsl").code == 0
    alone = run_cli("emit", ring, "--lang", "glsl", "--order", "9", "-o", "x.glsl")
    assert (alone.code, alone.stderr) == (2, f"shgen: error: {refusal}; use --form recurrence\n")
    assert not (tmp_path / "x.glsl").exists()
