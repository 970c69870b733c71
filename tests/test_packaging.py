"""A built wheel must carry every subpackage and every template."""

from __future__ import annotations

import tomllib

from conftest import ROOT


def test_every_subpackage_and_template_folder_is_packaged() -> None:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    packaged = set(config["packages"])
    code = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "shgen").rglob("__init__.py")}
    templates = {
        "shgen.templates." + folder.name
        for folder in (ROOT / "templates").iterdir()
        if folder.is_dir() and folder.name.isidentifier()
    }
    assert code | templates | {"shgen.templates"} <= packaged
    data = config["package-data"]
    for folder in (ROOT / "templates").iterdir():
        if folder.is_dir():
            assert any(folder.name in key or key == "shgen.templates" for key in data), folder.name


def test_the_pre_commit_hook_runs_for_every_file_a_build_reads_or_writes() -> None:
    """.pre-commit-hooks.yaml's `files` pattern: every snippet ending of every language, the
    image kinds, the coefficient and constants files, and the configs."""
    import re

    from shgen.languages import LANGUAGES

    text = (ROOT / ".pre-commit-hooks.yaml").read_text(encoding="utf-8")
    (pattern,) = re.findall(r"^\s*files: (.+)$", text, flags=re.MULTILINE)
    endings = {e for language in LANGUAGES.values() for e in language.extensions}
    names = [f"out/probe{e}" for e in endings] + [f"maps/sky.{e}" for e in ("exr", "hdr", "png", "jpg", "tif")]
    names += ["shgen.toml", "pyproject.toml", "out/probe.json"]
    for name in names:
        assert re.search(pattern, name), name
    assert not re.search(pattern, "README.md")
