"""Engine files of every shape a user (or someone hostile) may hand `shgen import`: what is read
and what is refused, each refusal in the profile's own words, never an internal error; and the
numbers of a file of whole numbers read as the same numbers written with a point."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import shgen

SH = [0.5 + 0.01 * k for k in range(27)]
THREE_REFUSAL = "a three.js probe is 27 finite numbers (SphericalHarmonics3.toArray())"
FILAMENT_REFUSAL = "Filament's sh.txt is nine lines (r, g, b); L00 .. L22"


def _imported(tmp_path: Path, name: str, text: str, profile: str) -> shgen.Coefficients:
    path = tmp_path / name
    path.write_text(text)
    return shgen.import_coefficients(path, profile=profile)


@pytest.mark.parametrize(
    "document",
    [
        {"object": {"sh": SH}},
        {"sh": SH},  # the LightProbe object alone
        SH,  # the bare toArray()
        {"object": {"sh": SH, "userData": {}}},
        {"object": {"sh": SH, "userData": [1, 2]}},
        {"object": {"sh": SH, "userData": {"shgen": 5}}},
        {"object": {"sh": SH, "userData": {"shgen": {"texture": "sphere"}}}},
        {"object": {"sh": SH, "userData": {"other": {"texture": "cube"}}}},
    ],
)
def test_a_three_probe_in_any_wrapping_reads_as_the_same_equirect_numbers(tmp_path: Path, document: object) -> None:
    reference = _imported(tmp_path, "plain.json", json.dumps({"object": {"sh": SH}}), "three")
    read = _imported(tmp_path, "probe.json", json.dumps(document), "three")
    assert (read.coefficients == reference.coefficients).all()
    assert [source.path for source in read.sources] == [str(tmp_path / "probe.json")]


def test_the_texture_a_three_probe_records_is_the_one_taken_back(tmp_path: Path) -> None:
    equirect = _imported(tmp_path, "e.json", json.dumps({"object": {"sh": SH}}), "three")
    cube = _imported(
        tmp_path, "c.json", json.dumps({"object": {"sh": SH, "userData": {"shgen": {"texture": "cube"}}}}), "three"
    )
    assert not (cube.coefficients == equirect.coefficients).all()  # three's cube is another world


@pytest.mark.parametrize(
    "document",
    [{"object": 5}, {"object": [SH]}, {"object": {"sh": SH[:26]}}, {"object": {"sh": "SH"}}, 7, None],
)
def test_anything_else_is_refused_in_threes_words(tmp_path: Path, document: object) -> None:
    with pytest.raises(shgen.ShgenError) as raised:
        _imported(tmp_path, "bad probe.json", json.dumps(document), "three")
    assert str(raised.value) == f"{tmp_path / 'bad probe.json'}: {THREE_REFUSAL}"


def test_a_file_of_whole_numbers_reads_as_the_same_numbers(tmp_path: Path) -> None:
    whole = list(range(1, 28))
    for profile, text, dotted in (
        ("three", json.dumps({"object": {"sh": whole}}), json.dumps({"object": {"sh": [float(v) for v in whole]}})),
        ("unity", json.dumps(whole), json.dumps([float(v) for v in whole])),
    ):
        for name, content in (("whole.json", text), ("dotted.json", dotted)):
            (tmp_path / name).write_text(content)
            shgen.import_coefficients(tmp_path / name, profile=profile, output=tmp_path / f"{name}.out.json")
        written = [(tmp_path / f"{n}.out.json").read_text().replace(n, "X") for n in ("whole.json", "dotted.json")]
        assert written[0] == written[1], profile


def _sh_txt(rows: list[str]) -> str:
    return "\n".join(rows) + "\n"


ROWS = [f"({0.1 * k + 0.05:.6f}, {0.2:.6f}, {0.3:.6f}); // L{k}, irradiance, pre-scaled base" for k in range(9)]


@pytest.mark.parametrize(
    "rows",
    [
        ROWS,
        ["", *ROWS[:4], "   ", *ROWS[4:], ""],  # blank lines anywhere
        [row.replace("// L", "// (L") + " (base)" for row in ROWS],  # parentheses in the comment
    ],
)
def test_an_sh_txt_reads_its_nine_rows_whatever_surrounds_them(tmp_path: Path, rows: list[str]) -> None:
    reference = _imported(tmp_path, "plain.txt", _sh_txt(ROWS), "filament")
    read = _imported(tmp_path, "sh.txt", _sh_txt(rows), "filament")
    assert (read.coefficients == reference.coefficients).all()
    assert [source.path for source in read.sources] == [str(tmp_path / "sh.txt")]


@pytest.mark.parametrize(
    "rows",
    [
        ROWS[:8],
        [*ROWS, ROWS[0]],
        ["x" + ROWS[0][1:], *ROWS[1:]],  # no opening parenthesis, though the numbers end in one
        [ROWS[0].split(")")[0], *ROWS[1:]],  # no closing parenthesis
        ["// a comment line", *ROWS],
        [ROWS[0].replace("0.2", "zero point two"), *ROWS[1:]],
    ],
)
def test_an_sh_txt_that_is_not_nine_rows_is_refused_in_filaments_words(tmp_path: Path, rows: list[str]) -> None:
    with pytest.raises(shgen.ShgenError) as raised:
        _imported(tmp_path, "sh.txt", _sh_txt(rows), "filament")
    assert str(raised.value) == f"{tmp_path / 'sh.txt'}: {FILAMENT_REFUSAL}"


@pytest.mark.parametrize(
    ("profile", "name", "text"),
    [
        ("three", "p.json", json.dumps({"object": {"sh": SH}})),
        ("unity", "u.json", json.dumps({"SphericalHarmonicsL2": SH})),
        ("filament", "sh.txt", _sh_txt(ROWS)),
    ],
)
def test_the_texture_asked_for_wins_and_the_file_is_named(tmp_path: Path, profile: str, name: str, text: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    default = shgen.import_coefficients(path, profile=profile)
    cube = shgen.import_coefficients(path, profile=profile, texture="cube")
    equirect = shgen.import_coefficients(path, profile=profile, texture="equirect")
    assert not np.array_equal(cube.coefficients, equirect.coefficients)  # each engine's cube is another world
    assert np.array_equal(default.coefficients, equirect.coefficients)  # the default: an equirect texture
    assert [s.path for s in cube.sources] == [str(path)] == [s.path for s in default.sources]


def test_a_babylon_file_reads_from_its_document_or_its_bare_rows(tmp_path: Path) -> None:
    rows = [[0.5 + 0.01 * k, 0.4, 0.3] for k in range(9)]
    document = _imported(tmp_path, "b.json", json.dumps({"harmonics": rows}), "babylon")
    bare = _imported(tmp_path, "rows.json", json.dumps(rows), "babylon")
    assert np.array_equal(document.coefficients, bare.coefficients)
    assert [s.path for s in bare.sources] == [str(tmp_path / "rows.json")]
    cube = shgen.import_coefficients(tmp_path / "rows.json", profile="babylon", texture="cube")
    equirect = shgen.import_coefficients(tmp_path / "rows.json", profile="babylon", texture="equirect")
    assert not np.array_equal(cube.coefficients, equirect.coefficients)
