"""The printer every language shares: it dispatches on the node type of one expression tree
(as SymPy's printers do) and returns the finished function. A language differs only in its
spellings, which are data on its subclass, and in a few declarations it overrides."""

from __future__ import annotations

from dataclasses import dataclass

from shgen.expr import (
    Add,
    Const,
    Construct,
    Convert,
    Dot,
    Exp2,
    Function,
    Greater,
    Input,
    Let,
    Max,
    Mul,
    Node,
    Normal,
    Parameter,
    Pow,
    Ref,
    Rsqrt,
    Select,
    Sub,
    Sum,
    Swizzle,
    Uniform,
    rule,
    width,
)
from shgen.literals import float_literal
from shgen.polynomial import AXES

_PRECEDENCE = {Add: 1, Sub: 1, Mul: 2}
_SYMBOL = {Add: "+", Sub: "-", Mul: "*"}
_POSTFIX = 9  # calls, constructors, names: never need parentheses
_PREFIX = 8  # a C cast, "(type)value": binds tighter than any operator but postfix ones
_CONDITIONAL = 0  # "c ? a : b": looser than every operator
INDENT = "    "
CONTINUATION = "\n" + 2 * INDENT  # where each further term of a Sum starts
FULL = "full"  # the kind of what runs at full precision; a body's kind is its precision


@dataclass(frozen=True)
class ByKind:
    """One spelling for each kind of code: a high or a medium body, and the full-precision
    parts around a body."""

    high: str
    medium: str
    full: str

    @classmethod
    def same(cls, spelling: str) -> ByKind:
        return cls(spelling, spelling, spelling)

    @classmethod
    def with_medium(cls, spelling: str, medium: str) -> ByKind:
        """Full precision spelled as high precision is, medium otherwise."""
        return cls(spelling, medium, spelling)

    def __getitem__(self, kind: str) -> str:
        return str(getattr(self, kind))


def float_n_types(medium: str) -> tuple[ByKind, ByKind]:
    """Scalar and vector types of the float, float3 family (HLSL, Metal) with a medium type."""
    return ByKind.with_medium("float", medium), ByKind.with_medium("float{}", medium + "{}")


class Printer:
    # Types by kind: the scalar's name and the vector's pattern; declarations also carry the
    # kind's qualifier.
    scalar_types = ByKind.same("float")
    vector_types = ByKind.same("vec{}")
    qualifiers = ByKind.same("")
    literal_suffixes = ByKind.same("")
    scalar_literals = ByKind.same("{}")  # how a lone literal is written
    # Crossings between precisions; {type} is the target type, {value} the converted value.
    to_body = "{value}"
    to_full = "{value}"
    rsqrt = "inversesqrt({})"
    # Calls every target spells alike (GLSL, HLSL, Metal and WGSL all name them so).
    power_of_two = "exp2({})"
    power = "pow({}, {})"
    select = "mix({fallback}, {value}, {truth}({condition}))"  # truth: bool, or bvecN for a vecN
    function_qualifier = ""
    # Declarations: the function, its parameter and each temporary.
    signature = "{qualifier}{type} {name}({parameters})"
    parameter_declaration = "{type} {name}"
    declaration = "{type} {name} = {value};"
    uniform_array = "{name}_packed"  # the name an engine uploads the packed vec4s to
    parameter = "n"  # the normal's name
    uniform_elements = ByKind.same("{name}_packed[{index}]")

    def __init__(self, name: str) -> None:
        self.name = name
        self._function = Function((), Const((0.0,)))
        self._kind = "high"

    # Types and names.
    def type_name(self, node_width: int, kind: str) -> str:
        """The type without qualifier, as in a constructor."""
        return self.scalar_types[kind] if node_width == 1 else self.vector_types[kind].format(node_width)

    def declared_type(self, node_width: int, kind: str) -> str:
        return self.qualifiers[kind] + self.type_name(node_width, kind)

    def uniform_name(self) -> str:
        return self.uniform_array.format(name=self.name)

    def parameters(self, function: Function) -> str:
        return self.parameter_declaration.format(type=self.declared_type(3, FULL), name=self.parameter)

    def uniform_declarations(self, count: int) -> list[str]:
        return [f"uniform {self.declared_type(4, self._function.precision)} {self.uniform_name()}[{count}];"]

    def wrapper(self, function: Function) -> list[str]:
        """A second function after the first, where a language needs one."""
        return []

    def literal(self, value: float, kind: str) -> str:
        return float_literal(value) + self.literal_suffixes[kind]

    # The finished function.
    def print_function(self, function: Function) -> str:
        """Declarations, the function and any wrapper, as the lines of a snippet."""
        self._function = function
        lines: list[str] = []
        if function.uniforms:
            lines += [*self.uniform_declarations(len(function.uniforms)), ""]
        signature = self.signature.format(
            qualifier=self.function_qualifier,
            type=self.declared_type(3, FULL),
            name=self.name,
            parameters=self.parameters(function),
        )
        lines += [signature, "{"]
        lines += [INDENT + self._statement(let) for let in function.lets]
        result_kind = FULL if function.medium else function.precision
        lines.append(f"{INDENT}return {self._in_kind(function.result, result_kind)};")
        lines.append("}")
        wrapper = self.wrapper(function)
        if wrapper:
            lines += ["", *wrapper]
        return "\n".join(lines) + "\n"

    def _statement(self, let: Let) -> str:
        kind = FULL if let.full else self._function.precision
        value = self._in_kind(let.value, kind)
        return self.declaration.format(type=self.declared_type(width(let.value), kind), name=let.name, value=value)

    def _in_kind(self, node: Node, kind: str, context: int = 0) -> str:
        outer, self._kind = self._kind, kind
        try:
            return self.expression(node, context)
        finally:
            self._kind = outer

    # Dispatch on the node's type name (expr.rule: a node without a rule is an UnhandledNode).
    def expression(self, node: Node, context: int = 0) -> str:
        return str(rule(self, "print", node)(node, context))

    def _print_Input(self, node: Input, context: int) -> str:
        return f"{self.expression(self._function.source, _POSTFIX)}.{AXES[node.component]}"

    def _print_Normal(self, node: Normal, context: int) -> str:
        return self.expression(self._function.source, context)

    def _print_Max(self, node: Max, context: int) -> str:
        return f"max({self.expression(node.value)}, {self.expression(node.floor)})"

    def _print_Parameter(self, node: Parameter, context: int) -> str:
        return self.parameter

    def _print_Const(self, node: Const, context: int) -> str:
        if len(node.values) == 1:
            return self.scalar_literals[self._kind].format(self.literal(node.values[0], self._kind))
        items = ", ".join(self.literal(v, self._kind) for v in node.values)
        return f"{self.type_name(len(node.values), self._kind)}({items})"

    def _print_Uniform(self, node: Uniform, context: int) -> str:
        spelling = self.uniform_elements[self._kind]
        return _grouped(spelling.format(name=self.name, index=node.index), _binding(spelling), context)

    def _print_Ref(self, node: Ref, context: int) -> str:
        return node.name

    def _print_Dot(self, node: Dot, context: int) -> str:
        return f"dot({self.expression(node.left)}, {self.expression(node.right)})"

    def _print_Construct(self, node: Construct, context: int) -> str:
        items = ", ".join(self.expression(item) for item in node.items)
        return f"{self.type_name(len(node.items), self._kind)}({items})"

    def _print_Swizzle(self, node: Swizzle, context: int) -> str:
        return f"{self.expression(node.vector, _POSTFIX)}.{node.components}"

    def _print_Rsqrt(self, node: Rsqrt, context: int) -> str:
        return self.rsqrt.format(self.expression(node.value))

    def _print_Exp2(self, node: Exp2, context: int) -> str:
        return self.power_of_two.format(self.expression(node.value))

    def _print_Pow(self, node: Pow, context: int) -> str:
        return self.power.format(self.expression(node.base), self.expression(node.exponent))

    def _print_Greater(self, node: Greater, context: int) -> str:
        return f"{self.expression(node.left, 2)} > {self.expression(node.right, 2)}"

    def _print_Select(self, node: Select, context: int) -> str:
        text = self.select.format(
            condition=self.expression(node.condition),
            value=self.expression(node.value),
            fallback=self.expression(node.fallback),
            truth="bool" if width(node.value) == 1 else f"bvec{width(node.value)}",
        )
        return _grouped(text, _binding(self.select), context)

    def _print_Convert(self, node: Convert, context: int) -> str:
        pattern = self.to_full if node.to_full else self.to_body
        inner = self._function.precision if node.to_full else FULL
        target = FULL if node.to_full else self._function.precision
        if pattern == "{value}":  # an implicit conversion: the value stands as it is
            return self._in_kind(node.value, inner, context)
        inner_context = 0 if "({value})" in pattern else _POSTFIX
        value = self._in_kind(node.value, inner, inner_context)
        return _grouped(
            pattern.format(type=self.type_name(width(node.value), target), value=value), _binding(pattern), context
        )

    def _print_Sum(self, node: Sum, context: int) -> str:
        # The first term stands alone; a later one is parenthesized if it is a sum itself.
        terms = [self.expression(term, 1 if k == 0 else 2) for k, term in enumerate(node.terms)]
        return _grouped((CONTINUATION + "+ ").join(terms), _PRECEDENCE[Add], context)

    def _print_Add(self, node: Add, context: int) -> str:
        return self._binary(node, context)

    _print_Sub = _print_Add
    _print_Mul = _print_Add

    def _binary(self, node: Add | Sub | Mul, context: int) -> str:
        precedence = _PRECEDENCE[type(node)]
        # Left-associative: the right operand binds one level tighter, so the printed
        # grouping is exactly the tree's, and so is the order of evaluation.
        left = self.expression(node.left, precedence)
        right = self.expression(node.right, precedence + 1)
        return _grouped(f"{left} {_SYMBOL[type(node)]} {right}", precedence, context)


def _binding(spelling: str) -> int:
    """How tightly a spelled construct binds: a conditional, a C cast, or a call."""
    if "?" in spelling:
        return _CONDITIONAL
    return _PREFIX if spelling.startswith("(") else _POSTFIX


def _grouped(text: str, precedence: int, context: int) -> str:
    """Parenthesized exactly when the context binds tighter than the text."""
    return f"({text})" if precedence < context else text
