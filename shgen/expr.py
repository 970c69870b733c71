"""The one expression representation every emitted function goes through.

Printers render it (one per language) and `interpret` evaluates it op by op in numpy, in the
order the printers emit, so what is measured is what is emitted. Values are scalars (width 1)
or vectors (width 3 or 4); a scalar combined with a vector is broadcast, as in every shading
language.

A function has a body, evaluated at its precision (high, or medium: mediump / min16float /
half), and around it whatever must stay at full precision: normalizing the normal, the
fallback for a normal with no direction, a power-of-two output scale and the band-0 offset.
Those are nodes too (Convert marks each crossing between the two precisions), so the
interpreter and the printers walk the same tree.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, fields, replace

import numpy as np


@dataclass(frozen=True)
class Input:
    """A component of the normal the body reads: 0, 1, 2 for x, y, z."""

    component: int


@dataclass(frozen=True)
class Normal:
    """The normal the body reads, as a vector (what Input takes components of)."""


@dataclass(frozen=True)
class Parameter:
    """The function's argument n, a full-precision vec3."""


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
class Sum:
    """terms[0] + terms[1] + ..., left to right: a function's result, printed a term a line."""

    terms: tuple[Node, ...]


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


@dataclass(frozen=True)
class Max:
    """max(value, floor), componentwise (a scalar floor applies to every component)."""

    value: Node
    floor: Node


@dataclass(frozen=True)
class Rsqrt:
    """1 / sqrt(value)."""

    value: Node


@dataclass(frozen=True)
class Exp2:
    """2^value, componentwise."""

    value: Node


@dataclass(frozen=True)
class Pow:
    """base^exponent, componentwise, for a base that is never negative (every target leaves a
    negative base undefined)."""

    base: Node
    exponent: Node


@dataclass(frozen=True)
class Greater:
    """left > right, a scalar truth value (NaN compares false)."""

    left: Node
    right: Node


@dataclass(frozen=True)
class Select:
    """value where condition holds, else fallback (componentwise on a vector)."""

    condition: Greater
    value: Node
    fallback: Node


@dataclass(frozen=True)
class Convert:
    """value taken to the body's precision (to_full False) or back to full precision."""

    value: Node
    to_full: bool


Node = (
    (Input | Normal | Parameter | Const | Uniform | Ref | Add | Sub | Mul | Sum | Dot | Construct | Swizzle | Max)
    | Rsqrt
    | Exp2
    | Pow
    | Greater
    | Select
    | Convert
)


@dataclass(frozen=True)
class Let:
    """A named temporary; `full` ones are evaluated at full precision whatever the body's."""

    name: str
    value: Node
    full: bool = False


@dataclass(frozen=True)
class Function:
    """Temporaries in order, then the RGB result; `uniforms` vec4 run-time constants.

    The body reads the normal through Input nodes, from `source` (the parameter, or the
    normalized or converted normal bound by a Let)."""

    lets: tuple[Let, ...]
    result: Node
    uniforms: tuple[tuple[float, float, float, float], ...] = ()
    uniform_labels: tuple[str, ...] = ()  # what each vec4's components multiply, e.g. "r: x y z 1"
    notes: tuple[str, ...] = ()  # what the arrangement relies on, for the banner
    precision: str = "high"  # of the body
    source: Node = Parameter()

    @property
    def medium(self) -> bool:
        return self.precision == "medium"


# The smallest squared length --normalize accepts; shorter normals (and NaN) get the fallback.
SHORTEST_SQUARED = 1e-30
LEAF_TYPES = (Input, Normal, Parameter, Const, Uniform, Ref)


def children(node: Node) -> Iterator[Node]:
    """The operands of a node, in evaluation order."""
    if isinstance(node, LEAF_TYPES):
        return
    for item in fields(node):
        value = getattr(node, item.name)
        if isinstance(value, tuple):
            yield from value
        elif not isinstance(value, str | bool):
            yield value


def rewritten(node: Node, rewrite: Callable[[Node], Node | None]) -> Node:
    """The node with every sub-node for which `rewrite` gives a replacement replaced, bottom-up
    otherwise (operands first, then the node rebuilt around them)."""
    replacement = rewrite(node)
    if replacement is not None:
        return replacement
    if isinstance(node, LEAF_TYPES):
        return node
    changes: dict[str, object] = {}
    for item in fields(node):
        value = getattr(node, item.name)
        if isinstance(value, tuple):
            changes[item.name] = tuple(rewritten(v, rewrite) for v in value)
        elif not isinstance(value, str | bool):
            changes[item.name] = rewritten(value, rewrite)
    return replace(node, **changes)  # type: ignore[arg-type]


class UnhandledNode(TypeError):
    """A walker met a node type it has no rule for: a new node type needs a rule in every
    walker (the printers, `interpret`, `width`), and until it has one, using it is this error
    rather than some other node's meaning."""


def rule(walker: object, verb: str, node: Node) -> Callable[..., object]:
    """The walker's rule for this node: its method `_{verb}_{type name}`. The one way shgen's
    walkers dispatch (as SymPy's printers do)."""
    method = getattr(walker, f"_{verb}_{type(node).__name__}", None)
    if method is None:
        raise UnhandledNode(f"{type(walker).__name__} has no rule for a {type(node).__name__} node")
    return method  # type: ignore[no-any-return]


class _Widths:
    """The width of each node type's value: 1 for a scalar, 3 or 4 for a vector."""

    def _width_Input(self, node: Input) -> int:
        return 1

    _width_Dot = _width_Greater = _width_Input

    def _width_Parameter(self, node: Parameter) -> int:
        return 3

    _width_Normal = _width_Parameter

    def _width_Const(self, node: Const) -> int:
        return len(node.values)

    def _width_Uniform(self, node: Uniform) -> int:
        return 4

    def _width_Ref(self, node: Ref) -> int:
        return node.width

    def _width_Construct(self, node: Construct) -> int:
        return len(node.items)

    def _width_Swizzle(self, node: Swizzle) -> int:
        return len(node.components)

    def _width_Select(self, node: Select) -> int:
        return width(node.value)

    def _widest_operand(self, node: Node) -> int:
        """Componentwise operations broadcast a scalar: the widest operand's width."""
        return max(width(child) for child in children(node))

    _width_Add = _width_Sub = _width_Mul = _width_Sum = _width_Max = _widest_operand
    _width_Rsqrt = _width_Convert = _width_Exp2 = _width_Pow = _widest_operand


_WIDTHS = _Widths()


def width(node: Node) -> int:
    return int(rule(_WIDTHS, "width", node)(node))  # type: ignore[arg-type]


def referenced(node: Node) -> Iterator[str]:
    """The names of the temporaries a node reads."""
    if isinstance(node, Ref):
        yield node.name
    for child in children(node):
        yield from referenced(child)


def live_lets(lets: list[Let], result: Node) -> tuple[Let, ...]:
    """The temporaries the result needs, directly or through others, in their order: a form may
    bind a value that pruning later left unread (an unused variable is a warning, or an error
    under -Werror, in every target's compiler)."""
    needed = set(referenced(result))
    kept: list[Let] = []
    for let in reversed(lets):
        if let.name in needed:
            kept.append(let)
            needed.update(referenced(let.value))
    return tuple(reversed(kept))


def constant(values: object) -> Const:
    """A literal from a number or an array of them."""
    return Const(tuple(float(v) for v in np.atleast_1d(np.asarray(values, dtype=np.float64))))


def sum_of(terms: list[Node]) -> Node:
    """Left-to-right sum of binary additions, which is also the order of evaluation."""
    total = terms[0]
    for term in terms[1:]:
        total = Add(total, term)
    return total


def as_sum(node: Node) -> Sum:
    """The left spine of additions of `node` as one Sum, in the same order."""
    terms: list[Node] = []
    while isinstance(node, Add):
        terms.append(node.right)
        node = node.left
    terms.append(node)
    return Sum(tuple(reversed(terms)))


def with_full_precision_parts(
    body: Function,
    precision: str,
    *,
    normalize: bool = False,
    fallback: tuple[float, float, float] = (0.0, 0.0, 0.0),
    scale: float = 1.0,
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0),
    clamp: bool = False,
) -> Function:
    """A form's body with what runs at full precision around it.

    The normal is normalized on entry (a zero or NaN normal then returns `fallback`), a medium
    body gets its own copy of the normal, and its result is multiplied by `scale` and offset
    by `offset` after it is taken back to full precision; with `clamp`, what is returned is
    at least 0 in every channel.
    """
    medium = precision == "medium"
    entry: list[Let] = []
    source: Node = Parameter()
    if normalize:
        entry.append(Let("len2", Dot(Parameter(), Parameter()), full=True))
        entry.append(Let("u", Mul(Parameter(), Rsqrt(Ref("len2", 1))), full=True))
        source = Ref("u", 3)
    if medium:
        entry.append(Let("m", Convert(source, to_full=False)))
        source = Ref("m", 3)
    value: Node = as_sum(body.result)
    if medium:
        value = Convert(value, to_full=True)
    lets = [*entry, *body.lets]
    if normalize or scale != 1.0 or any(offset):
        lets.append(Let("result", value, full=True))
        value = Ref("result", 3)
        if scale != 1.0:
            value = Mul(value, Const((scale,)))
        if any(offset):
            value = Add(value, Const(offset))
        if normalize:
            value = Select(Greater(Ref("len2", 1), Const((SHORTEST_SQUARED,))), value, Const(fallback))
    if clamp:
        value = Max(value, Const((0.0, 0.0, 0.0)))
    return replace(body, lets=tuple(lets), result=value, precision=precision, source=source)


def literal_value(value: float, dtype: type) -> np.ndarray:
    """A literal as the shader reads it: rounded to float32 text, then to the evaluation type."""
    return np.asarray(np.float32(value)).astype(dtype)


_SWIZZLE_INDEX = {"x": 0, "y": 1, "z": 2, "w": 3}


def interpret(
    function: Function,
    normals: np.ndarray,
    dtype: type = np.float64,
    uniforms: np.ndarray | None = None,
    observe: Callable[[Node, np.ndarray], None] | None = None,
) -> np.ndarray:
    """Evaluate at (K, 3) normals, rounding the body to dtype after every operation: (K, 3).

    What runs at full precision rounds to float32 (float64 when the body does), as a medium
    body inside a full-precision signature does; the result is returned as float64.
    """
    return _Interpreter(function, normals, dtype, uniforms, observe).run()


class _Interpreter:
    """`interpret`'s walk: a rule per node type, each operation rounded to the kind it runs in."""

    def __init__(
        self,
        function: Function,
        normals: np.ndarray,
        dtype: type,
        uniforms: np.ndarray | None,
        observe: Callable[[Node, np.ndarray], None] | None,
    ) -> None:
        self.function = function
        self.count = len(normals)
        self.dtype = dtype
        self.full_dtype = np.float64 if dtype == np.float64 else np.float32
        self.parameter = np.asarray(normals, dtype=np.float64).astype(self.full_dtype)
        self.constants = np.asarray(function.uniforms if uniforms is None else uniforms, dtype=np.float32)
        self.observe = observe
        self.env: dict[str, np.ndarray] = {}
        self.source: list[np.ndarray] = []

    def run(self) -> np.ndarray:
        function = self.function
        with np.errstate(over="ignore", invalid="ignore", under="ignore", divide="ignore"):
            if not isinstance(function.source, Ref):
                self.source.append(self.parameter.astype(self.dtype))
            for let in function.lets:
                self.env[let.name] = self.value(let.value, self.full_dtype if let.full else self.dtype)
                if isinstance(function.source, Ref) and let.name == function.source.name:
                    self.source.append(self.env[let.name])
            # A medium function's result is its full-precision part; any other's is the body's.
            result = self.value(function.result, self.full_dtype if function.medium else self.dtype)
        return np.broadcast_to(result, (self.count, 3)).astype(np.float64)

    def value(self, node: Node, kind: type) -> np.ndarray:
        computed: np.ndarray = rule(self, "value", node)(node, kind)  # type: ignore[assignment]
        if self.observe is not None:
            self.observe(node, computed)
        return computed

    def _value_Input(self, node: Input, kind: type) -> np.ndarray:
        return self.source[0][:, node.component : node.component + 1]

    def _value_Normal(self, node: Normal, kind: type) -> np.ndarray:
        return self.source[0]

    def _value_Parameter(self, node: Parameter, kind: type) -> np.ndarray:
        return self.parameter

    def _value_Const(self, node: Const, kind: type) -> np.ndarray:
        return np.array([literal_value(v, kind) for v in node.values], dtype=kind)[None, :]

    def _value_Uniform(self, node: Uniform, kind: type) -> np.ndarray:
        return self.constants[node.index].astype(kind)[None, :]

    def _value_Ref(self, node: Ref, kind: type) -> np.ndarray:
        return self.env[node.name]

    def _value_Convert(self, node: Convert, kind: type) -> np.ndarray:
        inner = self.dtype if node.to_full else self.full_dtype
        return self.value(node.value, inner).astype(self.full_dtype if node.to_full else self.dtype)

    def _value_Construct(self, node: Construct, kind: type) -> np.ndarray:
        return np.concatenate([np.broadcast_to(self.value(item, kind), (self.count, 1)) for item in node.items], axis=1)

    def _value_Swizzle(self, node: Swizzle, kind: type) -> np.ndarray:
        return self.value(node.vector, kind)[:, [_SWIZZLE_INDEX[c] for c in node.components]]

    def _value_Rsqrt(self, node: Rsqrt, kind: type) -> np.ndarray:
        return (kind(1.0) / np.sqrt(self.value(node.value, kind))).astype(kind)

    def _value_Exp2(self, node: Exp2, kind: type) -> np.ndarray:
        return np.exp2(self.value(node.value, kind)).astype(kind)

    def _value_Pow(self, node: Pow, kind: type) -> np.ndarray:
        base = self.value(node.base, kind)
        return np.power(base, self.value(node.exponent, kind)).astype(kind)

    def _value_Select(self, node: Select, kind: type) -> np.ndarray:
        condition = self.value(node.condition, kind)
        return np.where(condition, self.value(node.value, kind), self.value(node.fallback, kind))

    def _value_Sum(self, node: Sum, kind: type) -> np.ndarray:
        total = self.value(node.terms[0], kind)
        for term in node.terms[1:]:
            total = (total + self.value(term, kind)).astype(kind)
        return total

    def _value_Greater(self, node: Greater, kind: type) -> np.ndarray:
        left = self.value(node.left, kind)
        return left > self.value(node.right, kind)

    def _value_Dot(self, node: Dot, kind: type) -> np.ndarray:
        left = self.value(node.left, kind)
        products = (left * self.value(node.right, kind)).astype(kind)
        total = products[:, :1]
        for k in range(1, products.shape[1]):
            total = (total + products[:, k : k + 1]).astype(kind)
        return total

    def _value_Add(self, node: Add, kind: type) -> np.ndarray:
        left = self.value(node.left, kind)
        return (left + self.value(node.right, kind)).astype(kind)

    def _value_Sub(self, node: Sub, kind: type) -> np.ndarray:
        left = self.value(node.left, kind)
        return (left - self.value(node.right, kind)).astype(kind)

    def _value_Mul(self, node: Mul, kind: type) -> np.ndarray:
        left = self.value(node.left, kind)
        return (left * self.value(node.right, kind)).astype(kind)

    def _value_Max(self, node: Max, kind: type) -> np.ndarray:
        value = self.value(node.value, kind)
        return np.maximum(value, self.value(node.floor, kind)).astype(kind)
