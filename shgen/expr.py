"""The one expression representation every emitted function goes through.

Printers render it (one per language) and `interpret` evaluates it op by op in numpy, in the
order the printers emit, so what is measured is what is emitted. Values are scalars (width 1)
or vectors (width 3 or 4); a scalar combined with a vector is broadcast, as in every shading
language.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Input:
    """A component of the normal: 0, 1, 2 for n.x, n.y, n.z."""

    component: int


@dataclass(frozen=True)
class Const:
    """A literal: one value, or a vector of them."""

    values: tuple[float, ...]


@dataclass(frozen=True)
class Uniform:
    """Element `index` of the function's array of vec4 run-time constants."""

    index: int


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


@dataclass(frozen=True)
class Dot:
    """dot(left, right) of two vectors of the same width."""

    left: Node
    right: Node


@dataclass(frozen=True)
class Construct:
    """A vector from scalars: vec3(a, b, c) or vec4(a, b, c, d)."""

    items: tuple[Node, ...]


@dataclass(frozen=True)
class Swizzle:
    """Components of a vector, e.g. v.xyz."""

    vector: Node
    components: str


Node = Input | Const | Uniform | Ref | Add | Sub | Mul | Dot | Construct | Swizzle


@dataclass(frozen=True)
class Let:
    name: str
    value: Node


@dataclass(frozen=True)
class Function:
    """Temporaries in order, then the RGB result; `uniforms` vec4 run-time constants."""

    lets: tuple[Let, ...]
    result: Node
    uniforms: tuple[tuple[float, float, float, float], ...] = ()
    uniform_labels: tuple[str, ...] = ()  # what each vec4's components multiply, e.g. "r: x y z 1"
    notes: tuple[str, ...] = ()  # what the arrangement relies on, for the banner
    # Done at full precision around the body: the normal is normalized on entry (a zero or NaN
    # normal then returns `fallback`, the band-0 value), and the result is multiplied by a
    # power of two that keeps a half-precision body inside its range.
    normalize: bool = False
    fallback: tuple[float, float, float] = (0.0, 0.0, 0.0)
    output_scale: float = 1.0
    output_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)  # added at full precision last


# The smallest squared length --normalize accepts; shorter normals (and NaN) get the fallback.
SHORTEST_SQUARED = 1e-30


def width(node: Node) -> int:
    if isinstance(node, Input | Dot):
        return 1
    if isinstance(node, Const):
        return len(node.values)
    if isinstance(node, Uniform):
        return 4
    if isinstance(node, Ref):
        return node.width
    if isinstance(node, Construct):
        return len(node.items)
    if isinstance(node, Swizzle):
        return len(node.components)
    return max(width(node.left), width(node.right))


def sum_of(terms: list[Node]) -> Node:
    """Left-to-right sum, which is also the order of evaluation."""
    total = terms[0]
    for term in terms[1:]:
        total = Add(total, term)
    return total


def literal_value(value: float, dtype: type) -> np.ndarray:
    """A literal as the shader reads it: rounded to float32 text, then to the evaluation type."""
    return np.asarray(np.float32(value)).astype(dtype)


def interpret(
    function: Function,
    normals: np.ndarray,
    dtype: type = np.float64,
    uniforms: np.ndarray | None = None,
    observe: Callable[[Node, np.ndarray], None] | None = None,
) -> np.ndarray:
    """Evaluate at (K, 3) normals, rounding to dtype after every operation: (K, 3).

    The normal is converted to dtype first and the result is returned as float64, which is
    what a medium-precision body inside a full-precision signature does.
    """
    n = np.asarray(normals, dtype=np.float64)
    valid = np.ones(len(n), dtype=bool)
    if function.normalize:  # at full precision (float32), as the printers emit it
        full = n.astype(np.float32)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            squared = (full[:, 0] * full[:, 0] + full[:, 1] * full[:, 1]).astype(np.float32) + full[:, 2] * full[:, 2]
            full = full * (np.float32(1.0) / np.sqrt(squared.astype(np.float32)))[:, None]
        valid = squared > SHORTEST_SQUARED
        n = full.astype(np.float64)
    n = n.astype(dtype)
    constants = np.asarray(function.uniforms if uniforms is None else uniforms, dtype=np.float32).astype(dtype)
    env: dict[str, np.ndarray] = {}
    swizzle_index = {"x": 0, "y": 1, "z": 2, "w": 3}

    def value(node: Node) -> np.ndarray:
        computed = compute(node)
        if observe is not None:
            observe(node, computed)
        return computed

    def compute(node: Node) -> np.ndarray:
        if isinstance(node, Input):
            return n[:, node.component : node.component + 1]
        if isinstance(node, Const):
            return np.array([literal_value(v, dtype) for v in node.values], dtype=dtype)[None, :]
        if isinstance(node, Uniform):
            return constants[node.index][None, :]
        if isinstance(node, Ref):
            return env[node.name]
        if isinstance(node, Construct):
            return np.concatenate([np.broadcast_to(value(item), (len(n), 1)) for item in node.items], axis=1)
        if isinstance(node, Swizzle):
            vector = value(node.vector)
            return vector[:, [swizzle_index[c] for c in node.components]]
        left, right = value(node.left), value(node.right)
        if isinstance(node, Dot):
            products = (left * right).astype(dtype)
            total = products[:, :1]
            for k in range(1, products.shape[1]):
                total = (total + products[:, k : k + 1]).astype(dtype)
            return total
        if isinstance(node, Add):
            return (left + right).astype(dtype)
        if isinstance(node, Sub):
            return (left - right).astype(dtype)
        return (left * right).astype(dtype)

    with np.errstate(over="ignore", invalid="ignore", under="ignore"):
        for let in function.lets:
            env[let.name] = value(let.value)
        result = value(function.result)
    result = np.broadcast_to(result, (len(n), 3)).astype(np.float64) * function.output_scale
    result = result + np.float32(function.output_offset)
    return np.where(valid[:, None], result, np.array(function.fallback)[None, :])
