"""The spelling helpers the printers' class bodies call: one spelling per kind of code (a high
body, a medium body, the full-precision parts around it)."""

from __future__ import annotations

from shgen.printers import HLSLPrinter, MetalPrinter
from shgen.printers.base import ByKind, float_n_types


def test_one_spelling_for_every_kind() -> None:
    assert ByKind.same("vec{}") == ByKind("vec{}", "vec{}", "vec{}")
    # full precision is spelled as high precision is; only a medium body differs
    assert ByKind.with_medium("f", "h") == ByKind("f", "h", "f")
    spelled = ByKind("a", "b", "c")
    assert (spelled["high"], spelled["medium"], spelled["full"]) == ("a", "b", "c")


def test_the_float_n_family() -> None:
    scalar, vector = float_n_types(medium="half")
    assert scalar == ByKind("float", "half", "float")
    assert vector == ByKind("float{}", "half{}", "float{}")
    assert (MetalPrinter.scalar_types, MetalPrinter.vector_types) == (scalar, vector)
    assert HLSLPrinter.vector_types == ByKind("float{}", "min16float{}", "float{}")
