"""The forms an emitted function can take, all built on the shared expression representation."""

from __future__ import annotations

from collections.abc import Callable

from shgen.expr import Function
from shgen.forms.folded import folded_function
from shgen.forms.packed import packed_function
from shgen.forms.prepare import Prepared, prepare
from shgen.forms.recurrence import recurrence_function

BUILDERS: dict[str, Callable[[Prepared], Function]] = {
    "folded": folded_function,
    "packed": packed_function,
    "recurrence": recurrence_function,
}
FORMS = tuple(BUILDERS)
PRECISIONS = ("high", "medium")


def build_function(prepared: Prepared, form: str) -> Function:
    return BUILDERS[form](prepared)


__all__ = ["FORMS", "PRECISIONS", "Prepared", "build_function", "prepare"]
