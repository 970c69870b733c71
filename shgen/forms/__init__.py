"""The forms an emitted function can take, all built on the shared expression representation.

Each form is one record (`Form`), as each language is: what builds its body, how the banner
describes it, its marker in `tradeoff --plot`, the one order it takes (if it takes only one)
and the coefficients it stands for, whether it expands the SH sum into monomials (and so
cancels in float32 at high orders), and whether it reads run-time constants. Everything that
knows a form reads its record; a new form is its module and one line in FORM_TABLE.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from shgen.ambient_cube import evaluate as cube_values
from shgen.expr import Function, live_lets
from shgen.forms import fits
from shgen.forms.ambient_cube import ambient_cube_function
from shgen.forms.fits import DEFAULT_FIT, FitChoice
from shgen.forms.folded import folded_function
from shgen.forms.gaussians import gaussians_function
from shgen.forms.geomerics import geomerics_function
from shgen.forms.light_terms import with_light_terms
from shgen.forms.packed import packed_function
from shgen.forms.prepare import Prepared, prepare
from shgen.forms.recurrence import recurrence_function
from shgen.forms.runtime import with_runtime_constants
from shgen.forms.zh3 import zh3_function
from shgen.zh3 import hallucinated, zonal_projection

# A fitted form's float64 values at (K, 3) normals, of the band-scaled SH values it is fitted
# to, fitted as chosen: (K, channels), the reference its snippets are checked against.
Reference = Callable[[np.ndarray, np.ndarray, FitChoice], np.ndarray]


@dataclass(frozen=True)
class Form:
    name: str
    builder: Callable[..., Function]  # (prepared), and the FitChoice for a fitted form
    description: str  # the banner's "Form:" line
    marker: str  # its matplotlib marker in tradeoff --plot
    order: int | None = None  # the one SH order it is built from, where it takes only one
    coefficients: Callable[[np.ndarray], np.ndarray] | None = None  # what it stands for, if not the input's
    expands: bool = True  # into monomials of x, y, z: float32 cancels them at high orders
    runtime_constants: bool = False  # reads vec4 run-time constants, written to a constants file
    lifts_literals: bool = False  # its body's vector literals become run-time constants (forms/runtime.py)
    medium_band_zero: bool = False  # a medium body keeps band 0 (in the packed layout's constants)
    # A fitted form is not the SH sum: it is fitted to the function the sum stands for (by
    # shgen.fitting), its builder takes how it is fitted, and this is its float64 value.
    reference: Reference | None = None
    summary: Callable[[np.ndarray, FitChoice], str] | None = None  # the banner's account of a fit's numbers
    lobed: bool = False  # takes --lobes
    never_negative: bool = False  # its function is never negative, whatever the map

    @property
    def fitted(self) -> bool:
        return self.reference is not None

    def clamps(self, asked: bool) -> bool:
        """Whether --clamp, if `asked`, applies: a form that never goes negative takes none."""
        return asked and not self.never_negative


FORM_TABLE = (
    Form("folded", folded_function, "folded (Horner's rule, every constant multiplied in)", "o"),
    Form(
        "folded-uniform",
        folded_function,
        "folded-uniform (Horner's rule, its vector constants read from run-time vec4 constants)",
        "P",
        runtime_constants=True,
        lifts_literals=True,
    ),
    Form(
        "packed",
        packed_function,
        "packed (run-time vec4 constants, dot products)",
        "s",
        runtime_constants=True,
        medium_band_zero=True,
    ),
    Form(
        "recurrence",
        recurrence_function,
        "recurrence (Legendre recurrence in z, complex powers of x + iy)",
        "^",
        expands=False,
    ),
    Form(
        "zh3",
        zh3_function,
        "zh3 (bands 0-1 and one zonal band-2 term per channel about the luminance's band-1 axis; Roughton et al. 2024)",
        "D",
        order=3,
        coefficients=zonal_projection,
    ),
    Form(
        "zh3-hallucinated",
        zh3_function,
        "zh3-hallucinated (bands 0-1, and a zonal band-2 term estimated from them alone; Roughton et al. 2024)",
        "d",
        order=2,
        coefficients=hallucinated,
    ),
    Form(
        "ambient-cube",
        ambient_cube_function,
        "ambient-cube (Valve's six colours blended by the normal's squared components, McTaggart 2004; least squares)",
        "X",
        expands=False,
        medium_band_zero=True,
        reference=lambda values, normals, fit: cube_values(fits.cube_colours(values, fit), normals),
        summary=fits.cube_summary,
        never_negative=True,
    ),
    Form(
        "l1-geomerics",
        geomerics_function,
        "l1-geomerics (SH L1 through Geomerics' non-linear reconstruction, Enlighten 2013; least squares)",
        "v",
        expands=False,
        medium_band_zero=True,
        reference=lambda values, normals, fit: fits.reconstruction(values, fit).values(normals),
        summary=fits.reconstruction_summary,
        never_negative=True,
    ),
    Form(
        "sg",
        gaussians_function,
        "sg (spherical Gaussians on fixed spiral axes, one sharpness; Pettineo 2016; least squares)",
        "*",
        expands=False,
        medium_band_zero=True,
        reference=lambda values, normals, fit: fits.lobes_of(values, fit).values(normals),
        summary=fits.lobes_summary,
        lobed=True,
    ),
)
FORM_RECORDS = {form.name: form for form in FORM_TABLE}
DEFAULT_FORM = FORM_TABLE[0].name  # emit's, and the variant the preview opens on
ALL_FORMS = tuple(FORM_RECORDS)
FORMS = tuple(
    f.name for f in FORM_TABLE if f.order is None and not f.fitted
)  # the forms of a whole SH sum, at any order
FITTED_FORMS = tuple(f.name for f in FORM_TABLE if f.fitted)
LOBED_FORMS = tuple(f.name for f in FORM_TABLE if f.lobed)  # the forms --lobes is for
NEVER_NEGATIVE_FORMS = tuple(f.name for f in FORM_TABLE if f.never_negative)
# The forms whose function reads run-time constants, which emit writes to a constants file.
UNIFORM_FORMS = tuple(f.name for f in FORM_TABLE if f.runtime_constants)
# The order a form takes, where it takes only one: ZH3 reads bands 0-2, its estimate 0-1.
FORM_ORDERS = {f.name: f.order for f in FORM_TABLE if f.order is not None}
# The form that stays accurate where expanded polynomials cancel: what emit suggests instead.
UNEXPANDED_FORM = next(f.name for f in FORM_TABLE if not f.expands)


def form_coefficients(coefficients: np.ndarray, form: str) -> np.ndarray:
    """The SH coefficients a form's function stands for: the input's, or ZH3's order-3 set."""
    transform = FORM_RECORDS[form].coefficients
    return coefficients if transform is None else transform(coefficients)


PRECISIONS = ("high", "medium")


def build_function(prepared: Prepared, form: str, fit: FitChoice = DEFAULT_FIT) -> Function:
    """The form's function, keeping only the temporaries its result reads."""
    record = FORM_RECORDS[form]
    body = record.builder(prepared, fit) if record.fitted else record.builder(prepared)
    if record.lifts_literals:
        body = with_runtime_constants(body)
    function = with_light_terms(body, prepared.lights, packed=record.runtime_constants)
    return replace(function, lets=live_lets(list(function.lets), function.result))


__all__ = [
    "ALL_FORMS",
    "DEFAULT_FIT",
    "DEFAULT_FORM",
    "FITTED_FORMS",
    "FORMS",
    "FORM_ORDERS",
    "FORM_RECORDS",
    "FORM_TABLE",
    "LOBED_FORMS",
    "NEVER_NEGATIVE_FORMS",
    "PRECISIONS",
    "UNEXPANDED_FORM",
    "UNIFORM_FORMS",
    "FitChoice",
    "Form",
    "Prepared",
    "build_function",
    "form_coefficients",
    "prepare",
]
