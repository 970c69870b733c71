"""A coefficient file's "light_search" record, read as written or refused in its own words:
exactly its four keys; "requested" "auto" or a whole number from 0; kept <= found and kept the
file's lights; found + 1 errors, each from 0 (included) up to 1e300 (excluded)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli, write_exr

KEYS = "must hold exactly 'requested', 'found', 'kept' and 'max_irradiance_error_by_count'"
ERRORS = "'max_irradiance_error_by_count' must be found + 1 finite numbers from 0 up"


@pytest.fixture(scope="module")
def baked(tmp_path_factory: pytest.TempPathFactory) -> dict:
    folder = tmp_path_factory.mktemp("search")
    pixels = np.zeros((64, 128, 3), dtype=np.float32)
    pixels[:32] = [0.3, 0.5, 1.0]
    pixels[14:16, 40:42] = 3e4  # one sun
    write_exr(folder / "sun.exr", pixels)
    assert run_cli("bake", folder / "sun.exr", "--lights", "auto", "-o", folder / "sun.json").code == 0
    document = json.loads((folder / "sun.json").read_text())
    assert document["light_search"]["found"] == document["light_search"]["kept"] == 1
    return document


def _emit(tmp_path: Path, document: dict, **search: object):
    changed = dict(document, light_search=dict(document["light_search"], **search))
    (tmp_path / "c.json").write_text(json.dumps(changed))
    return run_cli("emit", tmp_path / "c.json", "--lang", "glsl", "-o", tmp_path / "c.glsl")


@pytest.mark.parametrize(
    ("search", "message"),
    [
        ({"extra": 1}, KEYS),
        ({"max_irradiance_error_by_count": [0.1]}, ERRORS),
        ({"max_irradiance_error_by_count": [0.1, -0.01]}, ERRORS),
        ({"max_irradiance_error_by_count": [0.1, 1e300]}, ERRORS),
        ({"max_irradiance_error_by_count": "0.1, 0.2"}, ERRORS),
        ({"requested": "all"}, "'requested' must be \"auto\" or a whole number from 0 to 8"),
        ({"found": 0, "kept": 0}, "'found' and 'kept' must be whole numbers, kept <= found <= 8, kept = the lights"),
    ],
    ids=["a key more", "one error short", "a negative error", "an error of 1e300", "not a list", "requested", "kept"],
)
def test_a_record_that_breaks_a_rule_is_refused_saying_which(tmp_path, baked, search, message) -> None:
    result = _emit(tmp_path, baked, **search)
    assert (result.code, result.stderr) == (2, f"shgen: error: {tmp_path / 'c.json'}: 'light_search' {message}\n")
    assert not (tmp_path / "c.glsl").exists()


@pytest.mark.parametrize(
    "search",
    [{"requested": 0}, {"max_irradiance_error_by_count": [0.0, 0.0]}, {"max_irradiance_error_by_count": [0.5, 9e299]}],
    ids=["requested 0", "errors of 0", "an error just under 1e300"],
)
def test_a_record_at_the_edge_of_a_rule_is_read(tmp_path, baked, search) -> None:
    result = _emit(tmp_path, baked, **search)
    assert result.code == 0, result.stderr
