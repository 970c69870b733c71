"""The one expression representation every emitted function goes through.

Printers render it (one per language) and `interpret` evaluates it op by op in numpy, in the
order the printers emit, so what is measured is what is emitted. Values are scalars (width 1)
or RGB vectors (width 3); a scalar combined with a vector is broadcast, as in every shading
language.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Input:
    """A component of the normal: 0, 1, 2 for n.x, n.y, n.z."""

    component: int


@dataclass(frozen=True)
class Const:
    """A literal: one value, or an RGB triple."""

    values: tuple[float, ...]


@dataclass(frozen=True)
class Ref:
    """A named temporary, bound by a Let earlier in the function."""

    name: str
    width: int


@dataclass(frozen=True)
class Add:
    left: Node
    right: Node


@dataclass(frozen=True)
class Sub:
    left: Node
    right: Node


@dataclass(frozen=True)
class Mul:
    left: Node
    right: Node


Node = Input | Const | Ref | Add | Sub | Mul
BINARY = (Add, Sub, Mul)


@dataclass(frozen=True)
class Let:
    name: str
    value: Node


@dataclass(frozen=True)
class Function:
    """Temporaries in order, then the RGB result."""

    lets: tuple[Let, ...]
    result: Node


def width(node: Node) -> int:
    if isinstance(node, Input):
        return 1
    if isinstance(node, Const):
        return len(node.values)
    if isinstance(node, Ref):
        return node.width
    return max(width(node.left), width(node.right))


def sum_of(terms: list[Node]) -> Node:
    """Left-to-right sum, which is also the order of evaluation."""
    total = terms[0]
    for term in terms[1:]:
        total = Add(total, term)
    return total


def literal_value(value: float, dtype: np.dtype) -> np.ndarray:
    """A literal as the shader reads it: rounded to float32 text, then to the evaluation type."""
    return np.asarray(np.float32(value)).astype(dtype)


def interpret(function: Function, normals: np.ndarray, dtype: type = np.float64) -> np.ndarray:
    """Evaluate at (K, 3) normals, rounding to dtype after every operation: (K, 3)."""
    n = np.asarray(normals).astype(dtype)
    env: dict[str, np.ndarray] = {}

    def value(node: Node) -> np.ndarray:
        if isinstance(node, Input):
            return n[:, node.component : node.component + 1]
        if isinstance(node, Const):
            return np.array([literal_value(v, dtype) for v in node.values], dtype=dtype)[None, :]
        if isinstance(node, Ref):
            return env[node.name]
        left, right = value(node.left), value(node.right)
        if isinstance(node, Add):
            return (left + right).astype(dtype)
        if isinstance(node, Sub):
            return (left - right).astype(dtype)
        return (left * right).astype(dtype)

    with np.errstate(over="ignore", invalid="ignore"):
        for let in function.lets:
            env[let.name] = value(let.value)
        result = value(function.result)
    return np.broadcast_to(result, (len(n), 3)).astype(dtype)
