"""Every walker of the expression tree (the printers, the interpreter, `width`) dispatches by
expr.rule, and a node type none of them has a rule for is an UnhandledNode in each, never some
other node's meaning (the interpreter once evaluated any unknown binary node as a product)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from shgen import expr
from shgen.expr import Add, Const, Function, Input, Mul, UnhandledNode, interpret, width
from shgen.languages import LANGUAGES


@dataclass(frozen=True)
class Min:
    """A binary node that no walker knows."""

    left: expr.Node
    right: expr.Node


UNKNOWN = Min(Input(0), Const((0.5,)))
FUNCTION = Function((), Add(Const((0.1, 0.2, 0.3)), Mul(UNKNOWN, Const((1.0, 1.0, 1.0)))))


def test_width_refuses_an_unknown_node() -> None:
    with pytest.raises(UnhandledNode, match="Min"):
        width(UNKNOWN)


def test_the_interpreter_refuses_an_unknown_node() -> None:
    with pytest.raises(UnhandledNode, match="Min"):
        interpret(FUNCTION, np.array([[0.0, 0.0, 1.0]]))


@pytest.mark.parametrize("lang", sorted(LANGUAGES))
def test_every_printer_refuses_an_unknown_node(lang: str) -> None:
    printer = LANGUAGES[lang].printer("shRadiance")
    with pytest.raises(UnhandledNode, match="Min"):
        printer.print_function(FUNCTION)


def test_every_node_type_has_a_rule_in_every_walker() -> None:
    """The union Node lists the types; each walker has a rule for each."""
    from typing import get_args

    walkers = [(expr._WIDTHS, "width"), (expr._Interpreter, "value")]
    walkers += [(LANGUAGES[lang].printer("f"), "print") for lang in LANGUAGES]
    for node_type in get_args(expr.Node):
        for walker, verb in walkers:
            assert hasattr(walker, f"_{verb}_{node_type.__name__}"), (walker, node_type)
