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
