"""The forms an emitted function can take, all built on the shared expression representation."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from shgen.expr import Function, live_lets
from shgen.forms.folded import folded_function
from shgen.forms.light_terms import with_light_terms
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
    """The form's function, keeping only the temporaries its result reads."""
    function = with_light_terms(BUILDERS[form](prepared), prepared.lights, packed=form == "packed")
    return replace(function, lets=live_lets(list(function.lets), function.result))


__all__ = ["FORMS", "PRECISIONS", "Prepared", "build_function", "prepare"]
