"""shgen.import_coefficients refuses, before it reads the engine's file, what it cannot do,
each in one line that names the argument: a path that is not one, options of another kind,
an output that is the input or does not end in .json."""

from __future__ import annotations

import pytest

import shgen


@pytest.fixture
def engine_file(tmp_path):
    path = tmp_path / "three.json"
    path.write_text("{}")  # never read: every refusal comes first
    return path


def _refusal(*arguments: object, **keywords: object) -> str:
    with pytest.raises(shgen.ShgenError) as raised:
        shgen.import_coefficients(*arguments, **keywords)
    return str(raised.value)


def test_a_path_that_is_not_one(engine_file) -> None:
    assert _refusal(123, profile="three") == "path must be a path (str or os.PathLike), got int"


def test_options_of_another_kind(engine_file) -> None:
    assert _refusal(engine_file, options=3) == "shgen.import_coefficients: options must be a ImportOptions, got int"


def test_an_output_that_is_the_input(engine_file) -> None:
    assert _refusal(engine_file, profile="three", output=engine_file) == (
        f"-o {str(engine_file)!r} is the input {str(engine_file)!r}: it would be overwritten"
    )


def test_an_output_that_is_not_json(engine_file, tmp_path) -> None:
    target = tmp_path / "x.txt"
    expected = f"-o {str(target)!r}: expected a file ending in .json"
    assert _refusal(engine_file, profile="three", output=target) == expected
