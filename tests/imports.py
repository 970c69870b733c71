"""The import graph of a package, read from its source with ast (nothing is imported), and the
two rules the code is held to: no cycle, and no import that points up the layers."""

from __future__ import annotations

import ast
import re
from pathlib import Path


def module_name(root: Path, path: Path) -> str:
    """'pkg.sub.mod' for root/sub/mod.py; 'pkg.sub' for root/sub/__init__.py."""
    parts = [root.name, *path.relative_to(root).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph(root: Path) -> dict[str, set[str]]:
    """module -> the package modules it imports anywhere in its text (function bodies too)."""
    modules = {module_name(root, path): path for path in root.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        found: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                found.update(alias.name for alias in node.names)
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join([*anchor, *([base] if base else [])])
                for alias in node.names:
                    submodule = f"{base}.{alias.name}"
                    found.add(submodule if submodule in modules else base)
        graph[name] = {target for target in found if target in modules and target != name}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for target in sorted(graph[node]):
            if target not in index:
                visit(target)
                low[node] = min(low[node], low[target])
            elif target in stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def layers_from_design(text: str) -> dict[str, int]:
    """unit -> layer number, from the '## Layers' table: '| 3. name | ... | `a`, `b` |'."""
    section = text.split("## Layers", 1)[1].split("\n## ", 1)[0]
    layers: dict[str, int] = {}
    for row in re.findall(r"^\|\s*(\d+)\.[^|]*\|[^|]*\|([^|]*)\|", section, flags=re.MULTILINE):
        for unit in re.findall(r"`([^`]+)`", row[1]):
            layers[unit] = int(row[0])
    return layers


def unit_of(module: str) -> str:
    """The name the layer table uses: the first part below the package ('forms' for
    pkg.forms.folded), '__init__' for the package itself."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def layering_violations(graph: dict[str, set[str]], layers: dict[str, int]) -> list[str]:
    problems = [f"{module} is in no layer" for module in sorted(graph) if unit_of(module) not in layers]
    for module in sorted(graph):
        for target in sorted(graph[module]):
            here, there = layers.get(unit_of(module)), layers.get(unit_of(target))
            if here is not None and there is not None and there > here:
                problems.append(f"{module} (layer {here}) imports {target} (layer {there})")
    return problems
