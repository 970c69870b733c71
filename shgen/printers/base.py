"""The printer shared by all languages: dispatch on the node type of one expression tree."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from shgen.expr import Add, Const, Function, Input, Mul, Node, Ref, Sub, width
from shgen.literals import float_literal

_PRECEDENCE = {Add: 1, Sub: 1, Mul: 2}
_SYMBOL = {Add: "+", Sub: "-", Mul: "*"}


@dataclass(frozen=True)
class PrintedFunction:
    """What a snippet template needs: declarations and statements as text, no arithmetic left."""

    return_type: str
    parameter: str  # e.g. "vec3 n"
    prelude: tuple[str, ...]  # statements that set up the evaluation (precision conversion)
    locals: tuple[str, ...]  # "type name = expression;" statements
    result_terms: tuple[tuple[str, str], ...]  # (operator, term) of the returned sum; first op ""


class Printer:
    """Subclasses name their types and constructors; everything else is shared."""

    language = ""
    scalar_type = "float"
    vector_type = "vec3"
    literal_suffix = ""

    def __init__(self) -> None:
        self._dispatch: dict[type, Callable[[Node, int], str]] = {
            Input: self._print_input,
            Const: self._print_const,
            Ref: self._print_ref,
            Add: self._print_binary,
            Sub: self._print_binary,
            Mul: self._print_binary,
        }

    # Types and names: languages override these.
    def local_type(self, node_width: int) -> str:
        return self.scalar_type if node_width == 1 else self.vector_type

    def signature_types(self) -> tuple[str, str]:
        """(return type, parameter type)."""
        return self.vector_type, self.vector_type

    def prelude(self) -> tuple[str, ...]:
        return ()

    def input_name(self) -> str:
        return "n"

    # Printing.
    def literal(self, value: float) -> str:
        return float_literal(value) + self.literal_suffix

    def expression(self, node: Node, context: int = 0) -> str:
        return self._dispatch[type(node)](node, context)

    def _print_input(self, node: Node, context: int = 0) -> str:
        assert isinstance(node, Input)
        return f"{self.input_name()}.{'xyz'[node.component]}"

    def _print_const(self, node: Node, context: int = 0) -> str:
        assert isinstance(node, Const)
        items = ", ".join(self.literal(v) for v in node.values)
        return items if len(node.values) == 1 else f"{self.vector_type}({items})"

    def _print_ref(self, node: Node, context: int = 0) -> str:
        assert isinstance(node, Ref)
        return node.name

    def _print_binary(self, node: Node, context: int = 0) -> str:
        assert isinstance(node, Add | Sub | Mul)
        precedence = _PRECEDENCE[type(node)]
        # Left-associative: the right operand binds one level tighter, so the printed
        # grouping is exactly the tree's, and so is the order of evaluation.
        left = self.expression(node.left, precedence)
        right = self.expression(node.right, precedence + 1)
        text = f"{left} {_SYMBOL[type(node)]} {right}"
        return f"({text})" if precedence < context else text

    def print_function(self, function: Function) -> PrintedFunction:
        return_type, parameter_type = self.signature_types()
        locals_ = tuple(
            f"{self.local_type(width(let.value))} {let.name} = {self.expression(let.value)};"
            for let in function.lets
        )
        terms: list[Node] = []
        node = function.result
        while isinstance(node, Add):
            terms.append(node.right)
            node = node.left
        terms.append(node)
        terms.reverse()
        printed = tuple(
            ("+" if k else "", self.expression(t, 1 if k == 0 else 2)) for k, t in enumerate(terms)
        )
        return PrintedFunction(return_type, f"{parameter_type} n", self.prelude(), locals_, printed)
