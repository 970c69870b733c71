"""The printer shared by all languages: dispatch on the node type of one expression tree."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from shgen.expr import (
    SHORTEST_SQUARED,
    Add,
    Const,
    Construct,
    Dot,
    Function,
    Input,
    Mul,
    Node,
    Ref,
    Sub,
    Swizzle,
    Uniform,
    width,
)
from shgen.literals import float_literal

_PRECEDENCE = {Add: 1, Sub: 1, Mul: 2}
_SYMBOL = {Add: "+", Sub: "-", Mul: "*"}
_POSTFIX = 9  # calls, constructors, names: never need parentheses


@dataclass(frozen=True)
class PrintedFunction:
    """What a snippet template needs: declarations and statements as text, no arithmetic left."""

    return_type: str
    parameters: str  # e.g. "vec3 n"
    declarations: tuple[str, ...]  # before the function: run-time constants
    prelude: tuple[str, ...]  # statements that set up the evaluation (precision conversion)
    locals: tuple[str, ...]  # "type name = expression;" statements
    result_terms: tuple[tuple[str, str], ...]  # (operator, term) of the returned sum; first op ""
    result_open: str  # wraps the returned sum, e.g. "float3(" for a half body in Metal
    result_close: str
    wrapper: tuple[str, ...]  # a second function with the plain signature, where one is needed
    result_declaration: str  # "vec3 result" when the sum is finished at full precision below
    final_result: str  # what is returned then, e.g. "result * 256.0"


class Printer:
    """Subclasses name their types and constructors; everything else is shared."""

    language = ""
    literal_suffix = ""

    def __init__(self, name: str, precision: str = "high") -> None:
        self.name = name
        self.precision = precision
        self._input = "n"
        self._dispatch: dict[type, Callable[..., str]] = {
            Input: self._print_input,
            Const: self._print_const,
            Uniform: self._print_uniform,
            Ref: self._print_ref,
            Add: self._print_binary,
            Sub: self._print_binary,
            Mul: self._print_binary,
            Dot: self._print_dot,
            Construct: self._print_construct,
            Swizzle: self._print_swizzle,
        }

    @property
    def medium(self) -> bool:
        return self.precision == "medium"

    # Types and names: languages override these.
    def type_name(self, node_width: int) -> str:
        """The type of a local of this width in the function body."""
        return "float" if node_width == 1 else f"vec{node_width}"

    def constructor(self, node_width: int) -> str:
        return "float" if node_width == 1 else f"vec{node_width}"

    def signature(self, function: Function) -> tuple[str, str]:
        """(return type, parameter list)."""
        return "vec3", "vec3 n"

    def uniform_array(self) -> str:
        return f"{self.name}_packed"

    def uniform_element(self, index: int) -> str:
        return f"{self.uniform_array()}[{index}]"

    def uniform_declarations(self, count: int) -> tuple[str, ...]:
        return (f"uniform vec4 {self.uniform_array()}[{count}];",)

    # Full precision, for the normalization and the output scale around a medium body.
    def full_type(self, node_width: int) -> str:
        return "float" if node_width == 1 else f"vec{node_width}"

    def full_literal(self, value: float) -> str:
        return float_literal(value)

    def full_vector(self, values: tuple[float, ...]) -> str:
        return f"{self.full_type(len(values))}({', '.join(self.full_literal(v) for v in values)})"

    def rsqrt(self, argument: str) -> str:
        return f"inversesqrt({argument})"

    def select(self, fallback: str, value: str, condition: str) -> str:
        return f"mix({fallback}, {value}, bvec3({condition}))"

    def medium_entry(self, source: str) -> str:
        """The statement that converts the full-precision normal to the medium body's `m`."""
        return f"{self.type_name(3)} m = {source};"

    def result_wrap(self) -> tuple[str, str]:
        """Converts a medium body's sum back to full precision, where a language needs that."""
        return "", ""

    def prelude(self, function: Function) -> tuple[str, ...]:
        lines: list[str] = []
        source = "n"
        if function.normalize:
            lines.append(f"{self.full_type(1)} len2 = dot(n, n);")
            lines.append(f"{self.full_type(3)} u = n * {self.rsqrt('len2')};")
            source = "u"
        if self.medium:
            lines.append(self.medium_entry(source))
        return tuple(lines)

    def input_name(self, function: Function) -> str:
        return "m" if self.medium else ("u" if function.normalize else "n")

    def finish(self, function: Function) -> tuple[str, str]:
        """(declaration of the full-precision result, the returned expression), or ("", "")."""
        offset = any(function.output_offset)
        if not function.normalize and function.output_scale == 1.0 and not offset:
            return "", ""
        value = "result" if function.output_scale == 1.0 else f"result * {self.full_literal(function.output_scale)}"
        if offset:
            value = f"{value} + {self.full_vector(function.output_offset)}"
        if function.normalize:
            condition = f"len2 > {self.full_literal(SHORTEST_SQUARED)}"
            value = self.select(self.full_vector(function.fallback), value, condition)
        return f"{self.full_type(3)} result", value

    def wrapper(self, function: Function) -> tuple[str, ...]:
        return ()

    # Printing.
    def literal(self, value: float) -> str:
        return float_literal(value) + self.literal_suffix

    def scalar_literal(self, value: float) -> str:
        return self.literal(value)

    def expression(self, node: Node, context: int = 0) -> str:
        return self._dispatch[type(node)](node, context)

    def _print_input(self, node: Input, context: int = 0) -> str:
        return f"{self._input}.{'xyz'[node.component]}"

    def _print_const(self, node: Const, context: int = 0) -> str:
        if len(node.values) == 1:
            return self.scalar_literal(node.values[0])
        items = ", ".join(self.literal(v) for v in node.values)
        return f"{self.constructor(len(node.values))}({items})"

    def _print_uniform(self, node: Uniform, context: int = 0) -> str:
        return self.uniform_element(node.index)

    def _print_ref(self, node: Ref, context: int = 0) -> str:
        return node.name

    def _print_dot(self, node: Dot, context: int = 0) -> str:
        return f"dot({self.expression(node.left)}, {self.expression(node.right)})"

    def _print_construct(self, node: Construct, context: int = 0) -> str:
        items = ", ".join(self.expression(item) for item in node.items)
        return f"{self.constructor(len(node.items))}({items})"

    def _print_swizzle(self, node: Swizzle, context: int = 0) -> str:
        return f"{self.expression(node.vector, _POSTFIX)}.{node.components}"

    def _print_binary(self, node: Add | Sub | Mul, context: int = 0) -> str:
        precedence = _PRECEDENCE[type(node)]
        # Left-associative: the right operand binds one level tighter, so the printed
        # grouping is exactly the tree's, and so is the order of evaluation.
        left = self.expression(node.left, precedence)
        right = self.expression(node.right, precedence + 1)
        text = f"{left} {_SYMBOL[type(node)]} {right}"
        return f"({text})" if precedence < context else text

    def print_function(self, function: Function) -> PrintedFunction:
        self._input = self.input_name(function)
        return_type, parameters = self.signature(function)
        locals_ = tuple(
            f"{self.type_name(width(let.value))} {let.name} = {self.expression(let.value)};" for let in function.lets
        )
        terms: list[Node] = []
        node = function.result
        while isinstance(node, Add):
            terms.append(node.right)
            node = node.left
        terms.append(node)
        terms.reverse()
        printed = tuple(("+" if k else "", self.expression(t, 1 if k == 0 else 2)) for k, t in enumerate(terms))
        declarations = self.uniform_declarations(len(function.uniforms)) if function.uniforms else ()
        result_open, result_close = self.result_wrap()
        result_declaration, final_result = self.finish(function)
        return PrintedFunction(
            return_type,
            parameters,
            declarations,
            self.prelude(function),
            locals_,
            printed,
            result_open,
            result_close,
            self.wrapper(function),
            result_declaration,
            final_result,
        )
