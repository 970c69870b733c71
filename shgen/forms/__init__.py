"""The forms an emitted function can take, all built on the shared expression representation."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from shgen.expr import Function, live_lets
from shgen.forms.folded import folded_function
from shgen.forms.light_terms import with_light_terms
from shgen.forms.packed import packed_function
from shgen.forms.prepare import Prepared, prepare
from shgen.forms.recurrence import recurrence_function
from shgen.forms.runtime import with_runtime_constants
from shgen.forms.zh3 import zh3_function
from shgen.zh3 import hallucinated, zonal_projection

BUILDERS: dict[str, Callable[[Prepared], Function]] = {
    "folded": folded_function,
    "folded-uniform": folded_function,  # then its literals lifted into uniforms (forms/runtime.py)
    "packed": packed_function,
    "recurrence": recurrence_function,
    "zh3": zh3_function,  # of shgen.zh3.zonal_projection's coefficients
    "zh3-hallucinated": zh3_function,  # of shgen.zh3.hallucinated's
}
ALL_FORMS = tuple(BUILDERS)
FORMS = ("folded", "folded-uniform", "packed", "recurrence")  # the forms of a whole SH sum, at any order
# The forms whose function reads run-time constants, which emit writes to a constants file.
UNIFORM_FORMS = ("folded-uniform", "packed")
# The order a form takes, where it takes only one: ZH3 reads bands 0-2, its estimate 0-1.
FORM_ORDERS = {"zh3": 3, "zh3-hallucinated": 2}
COEFFICIENTS_FOR: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "zh3": zonal_projection,
    "zh3-hallucinated": hallucinated,
}


def form_coefficients(coefficients: np.ndarray, form: str) -> np.ndarray:
    """The SH coefficients a form's function stands for: the input's, or ZH3's order-3 set."""
    transform = COEFFICIENTS_FOR.get(form)
    return coefficients if transform is None else transform(coefficients)


PRECISIONS = ("high", "medium")


def build_function(prepared: Prepared, form: str) -> Function:
    """The form's function, keeping only the temporaries its result reads."""
    body = BUILDERS[form](prepared)
    if form == "folded-uniform":
        body = with_runtime_constants(body)
    function = with_light_terms(body, prepared.lights, packed=form in UNIFORM_FORMS)
    return replace(function, lets=live_lets(list(function.lets), function.result))


__all__ = [
    "ALL_FORMS",
    "FORMS",
    "FORM_ORDERS",
    "PRECISIONS",
    "UNIFORM_FORMS",
    "Prepared",
    "build_function",
    "form_coefficients",
    "prepare",
]
