"""The code keeps the shape docs/design.md draws: no import cycle, and every import points down
the layers (function-level imports included). The checker is shown to catch both on a fixture."""

from __future__ import annotations

from pathlib import Path

from conftest import ROOT
from imports import cycles, import_graph, layering_violations, layers_from_design

DESIGN = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")


def test_no_import_cycle_in_shgen() -> None:
    assert cycles(import_graph(ROOT / "shgen")) == []


def test_every_import_points_down_the_layers_of_the_design() -> None:
    layers = layers_from_design(DESIGN)
    assert len(set(layers.values())) == 10
    assert layering_violations(import_graph(ROOT / "shgen"), layers) == []


def test_every_layer_unit_exists() -> None:
    units = {path.stem if path.is_file() else path.name for path in (ROOT / "shgen").iterdir()}
    assert set(layers_from_design(DESIGN)) <= units


def _package(root: Path, files: dict[str, str]) -> Path:
    package = root / "pkg"
    for name, text in {"__init__.py": "", **files}.items():
        (package / name).parent.mkdir(parents=True, exist_ok=True)
        (package / name).write_text(text)
    return package


def test_a_cycle_through_a_function_level_import_is_found(tmp_path) -> None:
    package = _package(
        tmp_path,
        {
            "a.py": "from pkg.b import helper\n",
            "b.py": "def helper():\n    from pkg import a\n    return a\n",
            "c.py": "import pkg.a\n",
        },
    )
    assert cycles(import_graph(package)) == [["pkg.a", "pkg.b"]]


def test_a_relative_import_cycle_in_a_subpackage_is_found(tmp_path) -> None:
    package = _package(
        tmp_path, {"sub/__init__.py": "", "sub/x.py": "from . import y\n", "sub/y.py": "from .x import z\n"}
    )
    assert cycles(import_graph(package)) == [["pkg.sub.x", "pkg.sub.y"]]


def test_an_upward_import_is_found(tmp_path) -> None:
    package = _package(tmp_path, {"low.py": "def f():\n    import pkg.high\n", "high.py": "import pkg.low\n"})
    rows = [
        "| layer | what | modules |",
        "|---|---|---|",
        "| 1. low | x | `low` |",
        "| 2. high | y | `high`, `__init__` |",
    ]
    table = "## Layers\n\n" + "\n".join(rows) + "\n"
    graph = import_graph(package)
    assert cycles(graph) == [["pkg.high", "pkg.low"]]
    assert layering_violations(graph, layers_from_design(table)) == ["pkg.low (layer 1) imports pkg.high (layer 2)"]
    graph["pkg.low"].clear()
    assert layering_violations(graph, layers_from_design(table)) == []


def test_what_shgen_knows_of_a_form_is_in_its_record() -> None:
    """No module names a form in a string literal but the one that holds the Form records: a
    new form is its module and one line there (its plot marker, banner words, order ...)."""
    import ast

    from shgen.forms import ALL_FORMS, FORM_TABLE

    records = ROOT / "shgen" / "forms" / "__init__.py"
    found = []
    for path in (ROOT / "shgen").rglob("*.py"):
        if path == records:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Constant) and node.value in ALL_FORMS:
                found.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.value!r}")
    assert found == []
    assert len({form.marker for form in FORM_TABLE}) == len(FORM_TABLE)
    assert all(form.description.startswith(form.name + " (") for form in FORM_TABLE)
