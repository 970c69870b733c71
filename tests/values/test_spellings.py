"""The spelling helpers the printers' class bodies call: one spelling per kind of code (a high
body, a medium body, the full-precision parts around it)."""

from __future__ import annotations

import pytest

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


def test_json_numbers_are_the_float32_the_shader_reads() -> None:
    import math
    import warnings

    from shgen.literals import float32_number

    assert float32_number(0.1) == 0.1 and float32_number(1 / 3) == 0.33333334  # shortest float32 text
    assert float32_number(-0.0) == 0.0 and math.copysign(1.0, float32_number(-0.0)) == 1.0  # no -0.0
    assert math.copysign(1.0, float32_number(1e-50)) == 1.0  # below float32's range: 0, not -0 or 1e-50
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # one clear error, not numpy's overflow warning first
        with pytest.raises(ValueError, match=r"^1e\+39 does not fit a 32-bit float$"):
            float32_number(1e39)
