"""From radiance coefficients to the expression a snippet evaluates, and how close it is.

prepare (band factors, window, pruning, chroma) -> one form's body -> the medium-precision
range -> the full-precision parts around the body -> the error against the float64 SH sum.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from shgen import ranges
from shgen.basis import Y00, order_of
from shgen.errors import ShgenError, VariantRefused
from shgen.expr import Function, interpret, with_full_precision_parts
from shgen.fitting import DEFAULT_FIT_GRID, FIT_GRIDS
from shgen.forms import (
    DEFAULT_FIT,
    DEFAULT_FORM,
    FORM_ORDERS,
    FORM_RECORDS,
    NEVER_NEGATIVE_FORMS,
    UNEXPANDED_FORM,
    FitChoice,
    Prepared,
    build_function,
    form_coefficients,
    prepare,
)
from shgen.forms.prepare import LightTerm, scaled
from shgen.frames import in_frame, lights_in_frame
from shgen.gaussians import DEFAULT_LOBES, LOBES
from shgen.lights import Light, clamped_cosines
from shgen.projection import evaluate
from shgen.sphere import check_normals
from shgen.windows import Extreme, per_coefficient

EVALUATION_TYPES = {"high": np.float32, "medium": np.float16}
# A full-precision snippet matches the float64 SH sum this closely, of the maximum: what
# `validate` checks and what emit refuses or warns about when an arrangement cannot reach it.
HIGH_PRECISION_TOLERANCE = 1e-5


@dataclass(frozen=True)
class Variant:
    """How a snippet turns coefficients into a function: everything but the language."""

    quantity: str = "radiance"
    form: str = DEFAULT_FORM
    precision: str = "high"
    prune: float = 0.0
    window: str = "none"
    normalize: bool = False
    frame: str = "gl"  # the world the function's normals are in (shgen.frames)
    lobes: int = DEFAULT_LOBES  # of the sg form
    fit_over: str = DEFAULT_FIT_GRID  # where a fitted form is fitted (shgen.fitting.FIT_GRIDS)
    clamp: bool = False  # the function returns max(value, 0)

    @property
    def fit(self) -> FitChoice:
        return FitChoice(self.lobes, self.fit_over, self.frame)


@dataclass(frozen=True)
class Shaped:
    """A form's function with its full-precision parts, and what they do."""

    function: Function
    scale: float  # the body evaluates 1/scale times the result (a power of two)
    offset: tuple[float, float, float]  # the band-0 term added at full precision


@dataclass(frozen=True)
class Built:
    variant: Variant
    prepared: Prepared
    shaped: Shaped
    target: np.ndarray  # the SH coefficients the snippet stands for: windowed and pruned
    max_error: float  # of the emitted evaluation against the float64 SH sum of `target`, fraction of max
    float32_error: float  # the same with the body in float32: what a float32 backend must reach
    fit_error: float | None = None  # a fitted form's fit against the SH sum of `target`, fraction of max

    @property
    def function(self) -> Function:
        return self.shaped.function


# Beyond these orders the expanded polynomial of the folded and packed forms cancels away more
# than float32 keeps (on the sample maps it already misses HIGH_PRECISION_TOLERANCE at order
# 20), and expanding it takes minutes: they are refused at once.
EXPANDED_ORDER_LIMIT = 20
FLOAT32_LIMIT = float(np.finfo(np.float32).max) / 4.0
# The powers of two a body may be scaled by: 2^k a float32 (the scale is a literal; below
# 2^-126 a subnormal one, which a map that dim needs).
SCALE_EXPONENTS = (-149, 127)


def variant_problem(order: int, variant: Variant) -> str | None:
    """Why a variant cannot be built at this order (before any projection), or None."""
    wanted = FORM_ORDERS.get(variant.form)
    if wanted is not None and order != wanted:
        return f"the {variant.form} form is built from SH order {wanted}: use --order {wanted}"
    if wanted is not None and variant.prune > 0.0:
        return f"--prune is not for the {variant.form} form: it keeps one zonal term for band 2 already"
    fitted = FORM_RECORDS[variant.form].fitted
    if fitted and variant.prune > 0.0:
        return f"--prune is not for the {variant.form} form: it is fitted to the whole function, not a sum of SH terms"
    if variant.lobes not in LOBES:
        return f"--lobes takes {LOBES[0]} to {LOBES[-1]}, not {variant.lobes}"
    if variant.clamp and FORM_RECORDS[variant.form].never_negative:
        return f"--clamp is not for the {variant.form} form: it never goes negative"
    if variant.fit_over not in FIT_GRIDS:
        return f"--fit-over takes {', '.join(FIT_GRIDS)}, not {variant.fit_over!r}"
    if FORM_RECORDS[variant.form].expands and order > EXPANDED_ORDER_LIMIT:
        return (
            f"the {variant.form} form expands the SH sum into monomials, which cancel beyond float32 above"
            f" order {EXPANDED_ORDER_LIMIT}: use --form {UNEXPANDED_FORM} at order {order}"
        )
    return None


def check_variant(order: int, variant: Variant) -> None:
    """Refuse at once what cannot pass."""
    problem = variant_problem(order, variant)
    if problem is not None:
        raise ShgenError(problem)


def build(coefficients: np.ndarray, variant: Variant, lights: tuple[Light, ...] = ()) -> Built:
    """The variant's function of the SH coefficients (of what is left after `lights`, if any)
    plus the lights' analytic terms."""
    check_variant(order_of(len(coefficients)), variant)
    coefficients = form_coefficients(in_frame(coefficients, variant.frame), variant.form)
    lights = lights_in_frame(lights, variant.frame)
    prepared = prepare(coefficients, variant.quantity, variant.prune, variant.window, lights)
    shaped = make_function(prepared, variant.form, variant.precision, variant.normalize, variant.fit, variant.clamp)
    target = coefficients
    if prepared.window is not None:
        target = coefficients * per_coefficient(prepared.window.factors)[:, None]
    if prepared.dropped:  # what the snippet is meant to be: the pruned sum
        target = target.copy()
        target[list(prepared.dropped)] = 0.0
    normals = check_normals()
    unclamped = variant_values(prepared, variant, normals, target)
    reference = clamped(unclamped, variant.clamp)
    scale = max(float(np.abs(reference).max()), np.finfo(float).tiny)

    def error(dtype: type) -> float:
        return float(np.abs(interpret(shaped.function, normals, dtype) - reference).max() / scale)

    measured = error(EVALUATION_TYPES[variant.precision])
    float32 = measured if variant.precision == "high" else error(np.float32)
    fit_error = None
    if FORM_RECORDS[variant.form].fitted:
        sh_sum = evaluate(target, normals, variant.quantity) + light_values(prepared.lights, normals)
        fit_error = float(np.abs(unclamped - sh_sum).max() / max(float(np.abs(sh_sum).max()), np.finfo(float).tiny))
        prepared = replace(prepared, lowest=fit_minimum(prepared, variant.form, variant.fit))
    if variant.clamp and prepared.lowest is not None:  # what is emitted stops at 0
        prepared = replace(prepared, lowest=replace(prepared.lowest, value=max(prepared.lowest.value, 0.0)))
    return Built(variant, prepared, shaped, target, measured, float32, fit_error)


# Where a fitted form's least value is looked for: the fit has no SH sum for windows.minimum.
FIT_MINIMUM_NORMALS = 20000


def fit_minimum(prepared: Prepared, form: str, fit: FitChoice) -> Extreme:
    """The least value of a fitted form's function (without the lights, which add only light),
    over dense normals: what its negativity warning reports, instead of the SH sum's."""
    normals = check_normals(FIT_MINIMUM_NORMALS)
    values = fitted_values(prepared, form, normals, fit)
    index = np.unravel_index(int(np.argmin(values)), values.shape)
    direction = tuple(float(v) for v in normals[index[0]])
    channel = int(index[1]) if prepared.colour is None else 0
    return Extreme(float(values[index]), direction, channel)  # type: ignore[arg-type]


@lru_cache(maxsize=32)
def _build_from_bytes(data: bytes, shape: tuple[int, int], variant: Variant, lights: tuple[Light, ...]) -> Built:
    return build(np.frombuffer(data, dtype=np.float64).reshape(shape), variant, lights)


def build_cached(coefficients: np.ndarray, variant: Variant, lights: tuple[Light, ...] = ()) -> Built:
    """build(), remembered: several outputs of one probe share one model."""
    values = np.ascontiguousarray(coefficients, dtype=np.float64)
    return _build_from_bytes(values.tobytes(), values.shape, variant, lights)


def variant_values(prepared: Prepared, variant: Variant, normals: np.ndarray, coefficients: np.ndarray) -> np.ndarray:
    """What a variant's function stands for at (K, 3) normals before any clamp, in float64: the
    form's values of `coefficients`, plus the lights."""
    return form_values(prepared, variant.form, normals, variant.fit, coefficients) + light_values(
        prepared.lights, normals
    )


def clamped(values: np.ndarray, clamp: bool) -> np.ndarray:
    """What --clamp makes of a function's values: max(value, 0) in every channel."""
    return np.maximum(values, 0.0) if clamp else values


def form_values(
    prepared: Prepared, form: str, normals: np.ndarray, fit: FitChoice, coefficients: np.ndarray
) -> np.ndarray:
    """What a form's function stands for at (K, 3) normals, without the lights, in float64: the
    SH sum of `coefficients` (windowed and pruned as the function is), or a fitted form's fit."""
    if not FORM_RECORDS[form].fitted:
        return evaluate(coefficients, normals, prepared.quantity)
    return fitted_values(prepared, form, normals, fit)


def fitted_values(prepared: Prepared, form: str, normals: np.ndarray, fit: FitChoice) -> np.ndarray:
    """A fitted form's fit at (K, 3) normals, in RGB, without the lights, in float64."""
    reference = FORM_RECORDS[form].reference
    assert reference is not None
    values = reference(prepared.values, normals, fit)
    return (
        values * np.array(prepared.colour)[None, :]
        if prepared.colour is not None
        else np.broadcast_to(values, (len(normals), 3))
    )


def make_function(
    prepared: Prepared,
    form: str,
    precision: str,
    normalize: bool = False,
    fit: FitChoice = DEFAULT_FIT,
    clamp: bool = False,
) -> Shaped:
    """The form's expression, with what surrounds the body at full precision; refused where
    its values are beyond what float32 holds (before any fit is made of them).

    A medium body leaves out the band-0 term (the average, usually the largest part of the
    result) and it is added at full precision after the body: half precision then only has to
    carry the variation, which roughly halves its error. The packed form keeps it, as a
    run-time constant must stay in the constants."""
    if not np.isfinite(prepared.peak) or prepared.peak > FLOAT32_LIMIT:
        raise ShgenError(
            f"the {prepared.quantity} reaches {prepared.peak:.3g}, beyond what a float32 shader can hold"
            f" ({FLOAT32_LIMIT:.3g}); scale the map down"
        )
    offset = (0.0, 0.0, 0.0)
    body = prepared
    if precision == "medium" and not FORM_RECORDS[form].medium_band_zero and np.any(prepared.values[0]):
        offset = band_zero_value(prepared)
        values = prepared.values.copy()
        values[0] = 0.0
        body = replace(prepared, values=values)
    function = build_function(body, form, fit)
    exponent = ranges.scale_exponent(function, precision, body.values)
    if not SCALE_EXPONENTS[0] <= exponent <= SCALE_EXPONENTS[1]:
        beyond = f"the {form} form at order {prepared.order} needs values of 2^{exponent}, beyond float32"
        if form != UNEXPANDED_FORM:
            beyond += f" even scaled by a power of two; use --form {UNEXPANDED_FORM}"
        raise VariantRefused(beyond)
    if exponent:  # evaluate 2^-k times the function, multiply by 2^k at full precision
        function = build_function(scaled(body, 2.0**-exponent), form, fit)
        ranges.check_range(function, precision)
    fallback = average_value(prepared) if normalize else (0.0, 0.0, 0.0)
    scale = 2.0**exponent
    whole = with_full_precision_parts(
        function, precision, normalize=normalize, fallback=fallback, scale=scale, offset=offset, clamp=clamp
    )
    return Shaped(whole, scale, offset)


def band_zero_value(prepared: Prepared) -> tuple[float, float, float]:
    """What the function returns for a normal with no direction: its average over the sphere."""
    value = prepared.values[0] * Y00
    rgb = value * np.array(prepared.colour) if prepared.colour is not None else value
    return tuple(float(v) for v in np.broadcast_to(rgb, (3,)))  # type: ignore[return-value]


def average_value(prepared: Prepared) -> tuple[float, float, float]:
    """The function's average over the sphere: the band-0 value, plus a quarter of each
    light's colour (the mean of max(0, n . d) over all n)."""
    total = np.array(band_zero_value(prepared)) + sum((np.array(t.colour) / 4.0 for t in prepared.lights), np.zeros(3))
    return tuple(float(v) for v in total)  # type: ignore[return-value]


def light_values(lights: tuple[LightTerm, ...], normals: np.ndarray) -> np.ndarray:
    """sum_k colour_k max(0, n . d_k) at (K, 3) normals, in float64."""
    return clamped_cosines([t.direction for t in lights], [t.colour for t in lights], normals)


def negativity_warning(prepared: Prepared, quantity: str, form: str = DEFAULT_FORM) -> str | None:
    if not prepared.goes_negative or prepared.lowest is None:
        return None
    low = prepared.lowest
    direction = ", ".join(f"{v:.4f}" for v in low.direction)
    channel = f"channel {'rgb'[low.channel]}" if prepared.channels == 3 else "in every channel"
    hint = ""
    if FORM_RECORDS[form].fitted:
        hint = f"; {' and '.join(NEVER_NEGATIVE_FORMS)} never go negative, --clamp stops it at 0"
    elif prepared.requested_window != "auto":
        hint = "; --window auto removes the ringing, --clamp stops it at 0"
    elif prepared.dropped:  # auto windows the whole function; pruning comes after it
        hint = "; the terms --prune drops make it so (auto windows the sum before pruning)"
    return (
        f"the emitted {quantity} goes negative: minimum {low.value:.4g} ({low.value / prepared.peak:.3g} of the"
        f" peak {prepared.peak:.4g}) at n = ({direction}), {channel}{hint}"
    )
