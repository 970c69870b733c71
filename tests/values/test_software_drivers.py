"""The settings the software drivers get before they load (llvmpipe, lavapipe): no LLVM
optimising passes and 4-wide vectors, unless the user chose otherwise."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from shgen.toolchain.tools import quick_software_compiles

NAMES = ("GALLIVM_PERF", "LP_NATIVE_VECTOR_WIDTH", "MESA_SHADER_CACHE_DIR", "MESA_GLSL_CACHE_DIR")


def _settings_after(monkeypatch: pytest.MonkeyPatch, given: dict[str, str]) -> dict[str, str | None]:
    for name in NAMES:  # set, then removed: monkeypatch puts back whatever was there before
        monkeypatch.setenv(name, "")
        monkeypatch.delenv(name)
    for name, value in given.items():
        monkeypatch.setenv(name, value)
    quick_software_compiles()
    return {name: os.environ.get(name) for name in NAMES}


def test_quick_compiles_are_asked_for_where_the_user_asked_nothing(monkeypatch, tmp_path: Path) -> None:
    # Mesa keys its cache by the flags but not by the width: the 4-wide programs get a folder
    # of their own, in the user's cache, this user's alone
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    folder = tmp_path / "shgen" / "mesa-shaders-4-wide"
    assert _settings_after(monkeypatch, {}) == {
        "GALLIVM_PERF": "nopt",
        "LP_NATIVE_VECTOR_WIDTH": "128",
        "MESA_SHADER_CACHE_DIR": str(folder),
        "MESA_GLSL_CACHE_DIR": None,
    }
    assert stat.S_IMODE(folder.stat().st_mode) == 0o700


@pytest.mark.parametrize(
    "given",
    [
        {"GALLIVM_PERF": "no_filter_hacks", "LP_NATIVE_VECTOR_WIDTH": "256"},
        {"LP_NATIVE_VECTOR_WIDTH": "256"},  # their width, with Mesa's own cache folder
        {"MESA_SHADER_CACHE_DIR": "/somewhere/theirs"},  # their folder: Mesa's width in it
        {"MESA_GLSL_CACHE_DIR": "/somewhere/older"},  # the name Mesa read before, which it still reads
    ],
)
def test_a_setting_the_user_made_stays_and_keeps_the_width_and_folder_together(monkeypatch, given) -> None:
    expected = {name: given.get(name) for name in NAMES}
    expected["GALLIVM_PERF"] = given.get("GALLIVM_PERF", "nopt")
    assert _settings_after(monkeypatch, given) == expected
